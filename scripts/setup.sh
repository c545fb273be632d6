#!/usr/bin/env bash
# scripts/setup.sh -- bring a fresh Debian 12 machine to a built stickslip.
#
# Idempotent: installs only what is missing, so a second run costs seconds.
#   1. Debian packages (apt-get; needs root or sudo):
#        meson ninja-build pkg-config cmake gcc    build (cmake: Meson finds
#                                                   SUNDIALS through its CMake config)
#        libsundials-dev libgsl-dev libhdf5-dev     the libraries
#   2. a Python virtual environment .venv from the pinned requirements.txt
#      (rebuilt when requirements.txt changes)
#   3. meson setup + compile in build/ (BUILD_DIR overrides; extra meson
#      options in MESON_OPTIONS)
# STICKSLIP_MPI=1 also installs Open MPI (openmpi-bin: mpirun; libopenmpi-dev)
# and builds the MPI variants of the sweeps (-Dmpi=enabled; README, "Lyapunov
# maps, and sweeps on a cluster"); without it nothing of MPI is needed.
set -euo pipefail
cd "$(dirname "$0")/.."
top=$PWD
build=${BUILD_DIR:-build}

log() { printf '[setup] %s\n' "$*" >&2; }

pkgs=(meson ninja-build pkg-config cmake gcc libc6-dev libsundials-dev libgsl-dev libhdf5-dev)
mpi_opt=""
if [ "${STICKSLIP_MPI:-0}" = 1 ]; then
	pkgs+=(openmpi-bin libopenmpi-dev)
	mpi_opt="-Dmpi=enabled"
fi
missing=()
for p in "${pkgs[@]}"; do
	dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
	log "installing Debian packages: ${missing[*]}"
	sudo=""
	[ "$(id -u)" -eq 0 ] || sudo=sudo
	export DEBIAN_FRONTEND=noninteractive
	$sudo apt-get update -qq
	$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

venv=$top/.venv
stamp=$venv/.requirements.sha256
want=$(sha256sum requirements.txt | cut -d' ' -f1)
if [ ! -x "$venv/bin/python" ] || [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
	log "creating the Python environment .venv from requirements.txt"
	rm -rf "$venv"
	py=$(command -v python3 || true)
	if [ -z "$py" ] || ! "$py" -m venv "$venv" >/dev/null 2>&1; then
		log "python3 cannot make a venv here: installing Debian's python3-venv"
		rm -rf "$venv"
		sudo=""
		[ "$(id -u)" -eq 0 ] || sudo=sudo
		$sudo apt-get update -qq
		DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq python3-venv >/dev/null
		/usr/bin/python3 -m venv "$venv"
	fi
	"$venv/bin/python" -m pip install -q --disable-pip-version-check -r requirements.txt
	echo "$want" > "$stamp"
fi

# Quiet when all is well; the whole output when a step fails.
quiet() {
	local out
	if ! out=$("$@" 2>&1); then
		printf '%s\n' "$out" >&2
		log "failed: $*"
		exit 1
	fi
}
if [ ! -f "$build/meson-private/build.dat" ]; then
	log "configuring $build/"
	[ -d "$build/meson-private" ] && rm -rf "$build"   # a half-made meson dir only
	# shellcheck disable=SC2086
	quiet meson setup "$build" -Dpython="$venv/bin/python" $mpi_opt ${MESON_OPTIONS:-}
elif [ -n "$mpi_opt" ]; then
	quiet meson configure "$build" $mpi_opt   # an existing build/ gains MPI
fi
log "building $build/"
quiet meson compile -C "$build"
