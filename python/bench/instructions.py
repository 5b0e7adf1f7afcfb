"""Instructions per sample of the floor, the checked floor (the floor's valve with the FMU's
checks and nothing else) and the FMU's C API (Ts = 0 and the default Ts at h = Ts), counted by
callgrind: each loop runs twice, with N1 and N2 samples, and the count is
(I(N2) - I(N1)) / (N2 - N1), so that loading and set-up cancel out. Writes
target/bench/instructions.json for summary.py.

    bash scripts/bench.sh   # builds the harness and runs this
"""

import json
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "target" / "bench"
LOOPS = ("floor", "checked_floor_ts_0", "checked_floor_ts_default", "fmu_ts_0", "fmu_ts_default",
         "fmu3_ts_0", "fmu3_ts_default", "fmu_me_event")
N1, N2 = 20_000, 120_000


def harness():
    """The `instructions` bench binary cargo built (release, like the benches)."""
    out = subprocess.run(["cargo", "bench", "--bench", "instructions", "--no-run",
                          "--message-format=json"], cwd=ROOT, capture_output=True, text=True,
                         check=True).stdout
    executables = [json.loads(line).get("executable") for line in out.splitlines()
                   if line.startswith("{")]
    return next(e for e in reversed(executables) if e)


def collected(binary, loop, n):
    result = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null",
                             binary, loop, str(n)], capture_output=True, text=True, check=True)
    return int(re.search(r"Collected : (\d+)", result.stderr).group(1))


def main():
    binary = harness()
    per_sample = {loop: (collected(binary, loop, N2) - collected(binary, loop, N1)) / (N2 - N1)
                  for loop in LOOPS}
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / "instructions.json").write_text(json.dumps(per_sample, indent=1))
    print(json.dumps(per_sample))


if __name__ == "__main__":
    sys.exit(main())
