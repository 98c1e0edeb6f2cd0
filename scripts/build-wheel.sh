#!/usr/bin/env bash
# The wheel of the Python package with the FMUs as package data:
#   target/wheels/oculomotor_fmu-<version>-py3-none-manylinux_2_17_x86_64.whl
# It takes the FMUs fmu-build wrote into target/fmu (FMI 2.0, fmi3/ FMI 3.0, saccade.ssp) as
# they are; build them first (scripts/prepare.sh or `cargo run --release -p fmu-build`).
# Install it into any venv: pip install target/wheels/oculomotor_fmu-*.whl
#   scripts/build-wheel.sh [--fmu-dir DIR] [--out-dir DIR]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PY="$ROOT/.venv/bin/python"
[ -x "$PY" ] || PY="${PYTHON:-python3}"
exec "$PY" "$ROOT/scripts/build_wheel.py" "$@"
