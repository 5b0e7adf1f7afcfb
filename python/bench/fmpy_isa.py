"""fmpy end to end on the ISA suite (15 cases, revised model): the StictionValve FMU beside the
same model written in Python as a pythonfmu FMU, timed in one run. Writes target/bench/fmpy.json.

    .venv/bin/python python/bench/fmpy_isa.py
"""

import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from fmpy import simulate_fmu

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from isa import suite  # noqa: E402
from isa.simulate import FMU, ROOT  # noqa: E402

OUT = ROOT / "target" / "bench"
PYTHON_MODEL = Path(__file__).resolve().parent / "pythonfmu_valve.py"
REPEATS = 3


def build_pythonfmu():
    OUT.mkdir(parents=True, exist_ok=True)
    subprocess.run([str(Path(sys.executable).parent / "pythonfmu"), "build", "-f",
                    str(PYTHON_MODEL), "-d", str(OUT)], check=True, capture_output=True)
    return OUT / "PyStictionValve.fmu"


def run_suite(fmu):
    """All 15 cases; returns (seconds, MV traces)."""
    traces = []
    start = time.perf_counter()
    for test, valve in suite.cases():
        t, op = suite.TESTS[test]()
        signal = np.array(list(zip(t, op)), dtype=[("time", float), ("OP", float)])
        result = simulate_fmu(str(fmu), stop_time=float(t[-1]), output_interval=suite.STEP,
                              input=signal, start_values={"fs": valve.fs, "fd": valve.fd},
                              output=["MV"])
        traces.append(result["MV"])
    return time.perf_counter() - start, traces


def main():
    python_fmu = build_pythonfmu()
    samples = sum(len(suite.TESTS[test]()[0]) for test, _ in suite.cases())
    best = {}
    results = {}
    # Interleaved, so both see the same machine; the best of the repeats.
    for _ in range(REPEATS):
        for name, fmu in (("StictionValve (Rust)", FMU), ("pythonfmu (Python)", python_fmu)):
            seconds, results[name] = run_suite(fmu)
            best[name] = min(best.get(name, float("inf")), seconds)
    rust, python = best["StictionValve (Rust)"], best["pythonfmu (Python)"]
    same = all(np.array_equal(a, b) for a, b in zip(*results.values()))
    report = {"cases": 15, "samples": samples, "repeats": REPEATS,
              "rust_seconds": rust, "pythonfmu_seconds": python,
              "pythonfmu_over_rust": python / rust, "same_mv": same}
    (OUT / "fmpy.json").write_text(json.dumps(report, indent=1))
    print(json.dumps(report))
    if not same:
        raise SystemExit("the two FMUs disagree on MV")


if __name__ == "__main__":
    main()
