#!/usr/bin/env bash
# Create/update the Python venv used by tests/python and scripts/saccade_demo.py.
#   scripts/setup-venv.sh            -> .venv at the repository root
#   PYTHON=python3.12 scripts/setup-venv.sh   to choose the interpreter
# Idempotent: when .venv exists and tests/python/requirements.txt has not
# changed since the last successful install (stamp file), it returns at once.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="$ROOT/.venv"
REQ="$ROOT/tests/python/requirements.txt"
STAMP="$VENV/.requirements.sha256"
PYTHON="${PYTHON:-python3}"

hash_req() { sha256sum "$REQ" | cut -d' ' -f1; }

if [ -x "$VENV/bin/python" ] && [ -f "$STAMP" ] && [ "$(cat "$STAMP")" = "$(hash_req)" ] \
   && "$VENV/bin/python" -c "import fmpy, numpy, scipy, matplotlib, pytest" 2>/dev/null; then
    echo "venv up to date: $VENV"
    exit 0
fi

if [ ! -x "$VENV/bin/python" ]; then
    echo "creating venv $VENV"
    "$PYTHON" -m venv "$VENV"
fi

"$VENV/bin/python" -m pip install --disable-pip-version-check -q -r "$REQ"
"$VENV/bin/python" -c "import fmpy, numpy, scipy, matplotlib, pytest; print('fmpy', fmpy.__version__)"
hash_req > "$STAMP"
echo "venv ready: $VENV  (run: $VENV/bin/python -m pytest tests/python)"
