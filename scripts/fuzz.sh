#!/usr/bin/env bash
# Coverage-guided fuzzing with cargo fuzz (libFuzzer + AddressSanitizer): the FMU-state
# deserialiser and random FMI call sequences through the library's C entry points.
# FUZZ_SECONDS per target (default 60). The machine's toolchain is stable; cargo fuzz needs
# the nightly -Z sanitizer flags, which RUSTC_BOOTSTRAP=1 allows on it.
set -euo pipefail
cd "$(dirname "$0")/.."
command -v cargo-fuzz >/dev/null || cargo install --locked cargo-fuzz --version 0.13.1
export RUSTC_BOOTSTRAP=1
for target in state_bytes call_sequence call_sequence3 differential; do
  echo "fuzz: $target for ${FUZZ_SECONDS:-60} s"
  cargo fuzz run -O "$target" -- -max_total_time="${FUZZ_SECONDS:-60}" -print_final_stats=1 2>&1 |
    grep -E 'DONE|Done|stat::number_of_executed_units|panicked|ERROR|SUMMARY'
done
