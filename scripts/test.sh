#!/usr/bin/env bash
# Every test: formatting, lints and docs, the Rust unit and C-ABI tests, then the packaged FMUs
# through fmpy (pytest). Does its own set-up on a fresh machine.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

step() { printf '\n=== %s\n' "$*"; }

if [[ "${CI:-}" == "true" ]]; then
    # A fresh machine builds everything once: incremental artifacts and full debug info only
    # cost time there (backtraces keep file and line).
    export CARGO_INCREMENTAL=0
    export CARGO_PROFILE_DEV_DEBUG=line-tables-only
fi

step "system packages"
scripts/setup-system.sh
# The venv (with cargo-zigbuild and zig, which fmu-build links with) is set up in the background
# while cargo compiles: on a fresh machine its downloads (ziglang alone is ~100 MB) cost no time.
mkdir -p target
scripts/setup-venv.sh > target/setup-venv.log 2>&1 &
venv_pid=$!
step "cargo fmt --check"
cargo fmt --all -- --check
step "cargo clippy --all-targets -- -D warnings"
cargo clippy --workspace --all-targets -q -- -D warnings
step "cargo doc"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps -q
step "cargo test (unit tests of the physics, C-ABI tests of the built .so; each binary named, ignored tests with their reason)"
cargo test --workspace
step "Python venv (scripts/setup-venv.sh, started in the background)"
if ! wait "$venv_pid"; then cat target/setup-venv.log; exit 1; fi
cat target/setup-venv.log
step "fmu-build (release cdylibs linked against glibc 2.17, modelDescription.xml check, .fmu archives)"
cargo run --release -q -p fmu-build
step "pytest: the packaged FMUs through fmpy (two workers, one test file each at a time; every test named)"
.venv/bin/python -m pytest -v -n 2 --dist loadfile -rxXs --durations=15 tests/python
