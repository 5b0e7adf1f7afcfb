#!/usr/bin/env bash
# Every test, from a fresh machine: formatting, lints, Rust tests, the packaged FMU in fmpy.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --for-tests
cargo fmt --all -- --check
cargo clippy --workspace --all-targets -- -D warnings
# The C API tests load the cdylib, which `cargo test` alone does not build.
cargo build --workspace
cargo test --workspace
cargo run --release -p packaging
.venv/bin/python -m pytest -q tests/python
bash scripts/leak-check.sh
