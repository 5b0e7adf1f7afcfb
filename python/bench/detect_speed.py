"""Time of `stictionvalve.detect` a 751-sample record (the issue's record length), one core:
sticky records that cycle (the verdict True, so S and J are fitted as well) and stiction-free
ones, from the detector benchmark's draw. Writes target/bench/detect_speed.json and prints
the medians and 90th percentiles.

    python python/bench/detect_speed.py [RECORDS]
"""

import json
from pathlib import Path
import sys
import time

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from detect_benchmark import draw_case  # noqa: E402
from stictionvalve import detect  # noqa: E402

OUT = Path(__file__).resolve().parents[2] / "target" / "bench"


def timed(count=80, seed=31):
    times = {"sticky": [], "free": []}
    for index in range(count):
        kind, _, record = draw_case(seed, index, 751)
        started = time.perf_counter()
        found = detect(record.op, record.pv, time=record.time)
        elapsed = time.perf_counter() - started
        if kind == "sticky" and found.stiction:
            times["sticky"].append(elapsed)
        elif kind != "sticky":
            times["free"].append(elapsed)
    return {name: {"records": len(values), "median_s": float(np.median(values)),
                   "p90_s": float(np.percentile(values, 90))}
            for name, values in times.items() if values}


def main():
    count = int(sys.argv[1]) if len(sys.argv) > 1 else 80
    result = timed(count)
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / "detect_speed.json").write_text(json.dumps(result, indent=2) + "\n")
    for name, figures in result.items():
        print(f"detect, {name} records ({figures['records']}): median {figures['median_s']:.3f} s,"
              f" 90th percentile {figures['p90_s']:.3f} s")


if __name__ == "__main__":
    main()
