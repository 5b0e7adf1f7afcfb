"""`detect` on loops of second order: the detector benchmark's records (`detect_benchmark`,
first-order or integrating processes) drawn again with a first-order lag between the process
and PV (`detect_benchmark.measurement_lag`: a transmitter's damping or a second tank, which
most plant loops have), against the same records without it. Prints, for each, the readable
sticky cycles called sticky (PV cycles, in 4 samples or more) and the stiction-free records
called sticky, by kind and by process. Development seeds only (4040, 5050), never the
benchmark's held-out 2026: python python/bench/lagged_benchmark.py [RECORDS] [SEED]."""

import sys

from detect_benchmark import draw_case
from stictionvalve.detection import MIN_PERIOD_SAMPLES, detect, oscillation


def verdicts(count, seed, lagged):
    """[(kind, process, readable sticky cycle, called sticky)] of `count` records."""
    rows = []
    for index in range(count):
        kind, _, record = draw_case(seed, index, 751, lagged=lagged)
        found = detect(record.op, record.pv, time=record.time, sp=record.sp,
                       quantify_friction=False)
        period = found.cycle.get("period_samples") or 0
        readable = (record.sticky and oscillation.find(record.pv_true).oscillates
                    and period >= MIN_PERIOD_SAMPLES)
        rows.append((kind, record.spec.process, readable, found.stiction is True))
    return rows


def summary(rows):
    readable = [r for r in rows if r[2]]
    free = [r for r in rows if r[0] != "sticky"]
    found, alarms = sum(r[3] for r in readable), sum(r[3] for r in free)
    processes = []
    for process, name in (("fopdt", "self-regulating"), ("integrating", "integrating")):
        part = [r[3] for r in readable if r[1] == process]
        processes.append(f"{name} {sum(part)} of {len(part)}")
    kinds = [f"{kind} {sum(r[3] for r in free if r[0] == kind)}"
             for kind in ("clean", "external", "tuning")]
    return (f"readable sticky cycles called sticky {found} of {len(readable)} "
            f"({found / max(len(readable), 1):.0%}: {', '.join(processes)}); stiction-free "
            f"called sticky {alarms} of {len(free)} ({alarms / len(free):.1%}: "
            f"{', '.join(kinds)})")


def main():
    count = int(sys.argv[1]) if len(sys.argv) > 1 else 600
    seed = int(sys.argv[2]) if len(sys.argv) > 2 else 4040
    for name, lagged in (("first order (as drawn)", False), ("with the lag", True)):
        print(f"seed {seed}, {count} records, {name}: {summary(verdicts(count, seed, lagged))}")


if __name__ == "__main__":
    main()
