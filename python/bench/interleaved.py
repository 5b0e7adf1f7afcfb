"""Nanoseconds per sample of the floor and of the FMU's C API on a machine too noisy for one long
run: the harness's loops (`benches/instructions.rs`, timed by the loop itself) run in turn,
ROUNDS rounds of N samples each, pinned to one core, so that every loop meets the same quiet
and busy spells. The least, third least and median of each loop are kept, with their ratios to
the floor's. Writes target/bench/interleaved.json for summary.py.

    bash scripts/bench.sh                       # builds the harness and runs this
    .venv/bin/python python/bench/interleaved.py [ROUNDS] [N] [LOOP ...]   # default: all loops
"""

import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from instructions import LOOPS, OUT, harness  # noqa: E402

ROUNDS, N = 30, 3_000_000


def timed(binary, loop, n, core):
    result = subprocess.run([binary, loop, str(n), "timed"], capture_output=True, text=True,
                            check=True, preexec_fn=lambda: os.sched_setaffinity(0, {core}))
    return float(result.stdout.split()[-1])


def main():
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else ROUNDS
    n = int(sys.argv[2]) if len(sys.argv) > 2 else N
    loops = sys.argv[3:] or LOOPS
    if "floor" not in loops:
        loops = ["floor", *loops]
    binary = harness()
    core = max(os.sched_getaffinity(0))
    times = {loop: [] for loop in loops}
    for _ in range(rounds):
        for loop in loops:
            times[loop].append(timed(binary, loop, n, core))
    figures = {}
    for loop, ns in times.items():
        ns.sort()
        figures[loop] = {"least": ns[0], "third_least": ns[min(2, len(ns) - 1)],
                         "median": statistics.median(ns)}
    floor = figures["floor"]
    for loop, f in figures.items():
        f["ratio_least"] = f["least"] / floor["least"]
        f["ratio_third_least"] = f["third_least"] / floor["third_least"]
        f["ratio_median"] = f["median"] / floor["median"]
    result = {"rounds": rounds, "samples_per_run": n, "core": core, "loops": figures}
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / "interleaved.json").write_text(json.dumps(result, indent=1))
    for loop, f in figures.items():
        print(f"{loop:24} least {f['least']:6.2f} ns ({f['ratio_least']:.2f}x)  third "
              f"{f['third_least']:6.2f} ns ({f['ratio_third_least']:.2f}x)  median "
              f"{f['median']:6.2f} ns ({f['ratio_median']:.2f}x)")


if __name__ == "__main__":
    sys.exit(main())
