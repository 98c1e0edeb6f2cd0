#!/usr/bin/env bash
# The main job: build the FMUs and the coupled system target/fmu/saccade.ssp, then run a coupled
# saccade (saccade_generator.fmu driving eye.fmu) with fmpy's SSP runner, write
# target/saccade/saccade_<A>deg.{csv,png} and print peak velocity, duration, final angle.
#   scripts/demo.sh            10 deg
#   scripts/demo.sh -25        25 deg towards muscle 2; see `scripts/saccade_demo.py --help`
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

scripts/prepare.sh
.venv/bin/python scripts/saccade_demo.py "$@"
