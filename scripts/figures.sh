#!/usr/bin/env bash
# The figures: build the FMUs, then run every saccade of the seed's Figs. 5, 6, 7 and of the
# main sequence through them (generator FMU -> eye FMU) and write target/figures/*.png and
# figures.json. Arguments go to `oculomotor-fmu figures` (--out-dir DIR, --step SECONDS).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

scripts/prepare.sh
.venv/bin/oculomotor-fmu figures "$@"
