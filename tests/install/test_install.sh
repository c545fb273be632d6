#!/bin/sh
# test_install.sh BUILD_DIR API_C -- stickslip as an outside program sees it.
#
# 1. meson install -C BUILD_DIR --destdir D (a temporary directory): the
#    library, the headers and stickslip.pc, nothing outside D;
# 2. D's stickslip.pc found through PKG_CONFIG_PATH alone, with
#    PKG_CONFIG_SYSROOT_DIR=D so that its -I and -L point into D: the
#    flags must name only D (catches a .pc that leaks the source or build
#    tree, or paths of SUNDIALS' shared objects in place of -l flags);
# 3. API_C (examples/api.c) compiled with `$CC API_C $(pkg-config --cflags
#    --libs stickslip)` and nothing else (catches a missing header, a
#    header that includes one not installed, a missing -l), then run with
#    D's library: exit 0 and its line "tau = 2000: ..." (the check in
#    api.c: steady sliding at V0 = 0.05);
# 4. pkg-config --static --libs: GSL through Requires.private (gsl.pc),
#    SUNDIALS by -l (it has no .pc on Debian).
set -eu
build=$1
src=$2
CC=${CC:-cc}
PKG_CONFIG=${PKG_CONFIG:-pkg-config}
D=$(mktemp -d "${TMPDIR:-/tmp}/stickslip-install.XXXXXX")
trap 'rm -rf "$D"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

meson install -C "$build" --destdir "$D" --no-rebuild --quiet >"$D.log" 2>&1 \
	|| { cat "$D.log" >&2; rm -f "$D.log"; fail "meson install"; }
rm -f "$D.log"
pc=$(find "$D" -name stickslip.pc)
[ -n "$pc" ] || fail "no stickslip.pc installed under $D"
libdir=$(dirname "$(dirname "$pc")")

PKG_CONFIG_PATH=$(dirname "$pc")
PKG_CONFIG_SYSROOT_DIR=$D
export PKG_CONFIG_PATH PKG_CONFIG_SYSROOT_DIR
flags=$(${PKG_CONFIG} --cflags --libs stickslip) || fail "pkg-config --cflags --libs stickslip"
echo "flags: $flags"
for f in $flags; do
	case $f in
	-I* | -L*) case ${f#-?} in "$D"/*) ;; *) fail "flag $f outside the install ($D)" ;; esac ;;
	-l*) ;;
	*) fail "unexpected flag $f (a shared link needs -I, -L, -l only)" ;;
	esac
done
# shellcheck disable=SC2086
"$CC" -o "$D/api" "$src" $flags || fail "compiling $src with the installed flags"
out=$(LD_LIBRARY_PATH=$libdir "$D/api") || fail "api exited $?: $out"
echo "api: $out"
case $out in "tau = 2000: X1 = "*) ;; *) fail "unexpected output: $out" ;; esac

static=$(${PKG_CONFIG} --static --libs stickslip) || fail "pkg-config --static --libs stickslip"
echo "static: $static"
for want in -lstickslip -lsundials_cvode -lsundials_arkode -lsundials_nvecserial \
	-lsundials_sunmatrixdense -lsundials_sunlinsoldense -lgsl -lm; do
	case " $static " in *" $want "*) ;; *) fail "--static lacks $want" ;; esac
done
case $static in *.so*) fail "--static names a shared object: $static" ;; esac
echo "install_pkgconfig: all checks passed"
