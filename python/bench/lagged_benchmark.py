"""`detect` on loops of second order: the detector benchmark's records (`detect_benchmark`,
first-order or integrating processes) drawn again with a first-order lag between the process
and PV (`detect_benchmark.measurement_lag`: a transmitter's damping or a second tank, which
most plant loops have), against the same records without it. Prints, for each, the readable
sticky cycles called sticky (PV cycles, in 4 samples or more) and the stiction-free records
called sticky, by kind and by process. Development seeds only (4040, 5050), never the
benchmark's held-out 2026: python python/bench/lagged_benchmark.py [RECORDS] [SEED]."""

import sys

from detect_benchmark import found_sentence, readable, study


def summary(cases):
    """Readable sticky cycles called sticky, by process; stiction-free records called sticky,
    by kind."""
    free = [c for c in cases if not c.sticky]
    alarms = sum(c.detection.stiction is True for c in free)
    kinds = [f"{kind} {sum(c.detection.stiction is True for c in free if c.kind == kind)}"
             for kind in ("clean", "external", "tuning")]
    return (f"{found_sentence(readable(cases))}; stiction-free called sticky {alarms} of "
            f"{len(free)} ({alarms / len(free):.1%}: {', '.join(kinds)})")


def main():
    count = int(sys.argv[1]) if len(sys.argv) > 1 else 600
    seed = int(sys.argv[2]) if len(sys.argv) > 2 else 4040
    for name, lagged in (("first order (as drawn)", False), ("with the lag", True)):
        cases = study(count, seed, lagged=lagged)
        print(f"seed {seed}, {count} records, {name}: {summary(cases)}")


if __name__ == "__main__":
    main()
