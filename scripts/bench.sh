#!/usr/bin/env bash
# Speed and memory, measured (not asserted): criterion benches of the C API against the floor
# (the same three C calls on a minimal model), callgrind instruction counts, hour-long steps,
# the instance harness (memory, 10,000 instantiate/free), and fmpy on the ISA suite beside a
# pythonfmu FMU, and the sweep's loops per second. Writes target/bench/summary.md.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
# The benches load the release cdylibs in target/release/ (the FMU's and the floor's, from
# benches/floor), which `cargo bench` does not rebuild.
cargo build --release --workspace
cargo run --release -p packaging
mkdir -p target/bench
cargo bench --bench c_api
# Instructions per sample (callgrind), the floor beside the FMU.
command -v valgrind >/dev/null || {
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq && apt-get install -y -qq valgrind >/dev/null
}
.venv/bin/python python/bench/instructions.py
# The same loops timed in turn, for a machine too noisy for criterion's one long run.
.venv/bin/python python/bench/interleaved.py
cargo bench --bench instances | tail -1 > target/bench/instances.json
.venv/bin/python python/bench/fmpy_isa.py
.venv/bin/python python/bench/simulate_speed.py
.venv/bin/python python/bench/sweep_speed.py
.venv/bin/python python/bench/detect_speed.py
.venv/bin/python python/bench/summary.py
# The report picks the table up (a section of its own).
.venv/bin/python python/report.py > /dev/null
