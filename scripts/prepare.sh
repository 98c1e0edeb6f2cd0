#!/usr/bin/env bash
# Everything the demo and the figures need on a fresh machine: system packages, the FMUs and
# target/fmu/saccade.ssp (fmu-build), and the Python venv. Idempotent and quick when done.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

scripts/setup-system.sh
cargo run --release -q -p fmu-build
scripts/setup-venv.sh >/dev/null
echo "console script: .venv/bin/oculomotor-fmu (or 'source .venv/bin/activate', then oculomotor-fmu --help)" >&2
