#!/usr/bin/env bash
# The main job, from a fresh machine: install what is needed, build and package the FMU,
# simulate the ISA suite with fmpy, write the report to target/report/ and the documentation
# site to target/docs/. Each stage says
# what it does and how long it took. `bash scripts/run.sh --full` adds the heavy studies.
set -euo pipefail
cd "$(dirname "$0")/.."
started=$SECONDS
echo "run: set-up (apt, Rust targets, the venv; quick when done before) ..."
bash scripts/setup.sh
echo "run: set-up: $((SECONDS - started)) s"
stage=$SECONDS
echo "run: building and packaging both FMUs for every platform ..."
cargo run --release -p packaging
echo "run: packaging: $((SECONDS - stage)) s"
.venv/bin/python python/report.py "$@"
stage=$SECONDS
echo "run: the documentation site ..."
.venv/bin/python python/docs_site.py
echo "run: documentation site: $((SECONDS - stage)) s"
echo "run: all done in $((SECONDS - started)) s"
echo "report: $(pwd)/target/report/index.html"
echo "documentation: $(pwd)/target/docs/index.html"
