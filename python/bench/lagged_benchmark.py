"""`detect` on loops of second order: the detector benchmark's records (`detect_benchmark`,
first-order or integrating processes) drawn again with a first-order lag between the process
and PV (`detect_benchmark.measurement_lag`: a transmitter's damping or a second tank, which
most plant loops have), against the same records without it. Prints, for each, the readable
sticky cycles called sticky (PV cycles, in 4 samples or more) and the stiction-free records
called sticky, by kind and by process. Development seeds only (4040, 5050), never the
benchmark's held-out 2026: python python/bench/lagged_benchmark.py [RECORDS] [SEED]."""

import sys

from detect_benchmark import readable, study


def summary(cases):
    """Readable sticky cycles called sticky, by process; stiction-free records called sticky,
    by kind."""
    found = readable(cases)
    free = [c for c in cases if not c.sticky]
    called = sum(c.detection.stiction is True for c in found)
    alarms = sum(c.detection.stiction is True for c in free)
    processes = []
    for process, name in (("fopdt", "self-regulating"), ("integrating", "integrating")):
        part = [c.detection.stiction is True for c in found if c.process == process]
        processes.append(f"{name} {sum(part)} of {len(part)}")
    kinds = [f"{kind} {sum(c.detection.stiction is True for c in free if c.kind == kind)}"
             for kind in ("clean", "external", "tuning")]
    return (f"readable sticky cycles called sticky {called} of {len(found)} "
            f"({called / max(len(found), 1):.0%}: {', '.join(processes)}); stiction-free "
            f"called sticky {alarms} of {len(free)} ({alarms / len(free):.1%}: "
            f"{', '.join(kinds)})")


def main():
    count = int(sys.argv[1]) if len(sys.argv) > 1 else 600
    seed = int(sys.argv[2]) if len(sys.argv) > 2 else 4040
    for name, lagged in (("first order (as drawn)", False), ("with the lag", True)):
        cases = study(count, seed, lagged=lagged)
        print(f"seed {seed}, {count} records, {name}: {summary(cases)}")


if __name__ == "__main__":
    main()
