#!/usr/bin/env bash
# Create/update the Python venv: the test requirements (tests/python/requirements.txt, from
# PyPI; with them cargo-zigbuild and ziglang, which fmu-build links the FMUs' libraries with, so
# run this before fmu-build) and the package oculomotor_fmu (python/, installed editable: the
# console script .venv/bin/oculomotor-fmu).
#   scripts/setup-venv.sh            -> .venv at the repository root
#   PYTHON=python3.12 scripts/setup-venv.sh   to choose the interpreter
# Idempotent: when .venv exists and neither the requirements nor python/pyproject.toml have
# changed since the last successful install (stamp file), it returns at once.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="$ROOT/.venv"
REQ="$ROOT/tests/python/requirements.txt"
PROJECT="$ROOT/python/pyproject.toml"
STAMP="$VENV/.requirements.sha256"
PYTHON="${PYTHON:-python3}"
CHECK="import fmpy, numpy, scipy, matplotlib, pytest, distributed, libcosimpy, pyarrow, ziglang, oculomotor_fmu"

hash_req() { cat "$REQ" "$PROJECT" | sha256sum | cut -d' ' -f1; }

if [ -x "$VENV/bin/python" ] && [ -f "$STAMP" ] && [ "$(cat "$STAMP")" = "$(hash_req)" ] \
   && "$VENV/bin/python" -c "$CHECK" 2>/dev/null && [ -x "$VENV/bin/cargo-zigbuild" ]; then
    echo "venv up to date: $VENV  (run: $VENV/bin/oculomotor-fmu --help, or source $VENV/bin/activate)"
    exit 0
fi

if [ ! -x "$VENV/bin/python" ]; then
    echo "creating venv $VENV"
    "$PYTHON" -m venv "$VENV"
fi

"$VENV/bin/python" -m pip install --disable-pip-version-check -q -r "$REQ"
"$VENV/bin/python" -m pip install --disable-pip-version-check -q -e "$ROOT/python"
"$VENV/bin/python" -c "$CHECK; print('fmpy', fmpy.__version__)"
hash_req > "$STAMP"
echo "venv ready: $VENV  (run: $VENV/bin/python -m pytest tests/python; $VENV/bin/oculomotor-fmu --help)"
