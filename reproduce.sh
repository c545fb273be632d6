#!/usr/bin/env bash
# The main job: set up what is missing, build, and regenerate the paper's
# scenes at the quick default scale into reproduce-out/ (report.md there).
# Arguments go to `stickslip reproduce`, e.g. ./reproduce.sh --scale paper
set -euo pipefail
cd "$(dirname "$0")"
scripts/setup.sh
exec build/src/cli/stickslip reproduce --python "$PWD/.venv/bin/python" "$@"
