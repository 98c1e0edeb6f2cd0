#!/usr/bin/env bash
# The main job: build the FMU, then simulate a 10 deg saccade through the packaged eye.fmu with
# fmpy, write target/saccade/saccade_10deg.{csv,png} and print peak velocity, duration, final angle.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

scripts/setup-system.sh
cargo run --release -q -p fmu-build
scripts/setup-venv.sh >/dev/null
.venv/bin/python scripts/saccade_demo.py "$@"
