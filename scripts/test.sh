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
# The wheels, each with both FMUs (tests/python/test_wheels.py checks them and installs one).
bash scripts/wheels.sh
# The documentation site, which tests/python/test_docs_site.py opens in headless Chromium.
.venv/bin/python python/docs_site.py
# -rs lists what was skipped; STICTION_NO_SKIPS=1 makes any skip (an unpackaged platform) fail.
STICTION_NO_SKIPS=1 .venv/bin/python -m pytest -q -rs tests/python
bash scripts/leak-check.sh
