#!/usr/bin/env bash
# The test command: set up what is missing, build, run the C tests (meson)
# and the Python harness (pytest).  Arguments go to pytest.
set -euo pipefail
cd "$(dirname "$0")"
scripts/setup.sh
meson test -C build --no-suite python --print-errorlogs --num-processes 2
STICKSLIP_EXE=$PWD/build/src/cli/stickslip PYTHONPATH=$PWD/python \
	exec .venv/bin/python -m pytest tests/python -q "$@"
