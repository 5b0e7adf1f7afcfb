#!/usr/bin/env bash
# The main job, from a fresh machine: install what is needed, build and package the FMU,
# simulate the ISA suite with fmpy, and write the report to target/report/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cargo run --release -p packaging
.venv/bin/python python/report.py
echo "report: $(pwd)/target/report/index.html"
