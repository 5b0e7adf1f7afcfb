"""`detect` on loops behind a detuned controller: the detector benchmark's records
(`detect_benchmark`) drawn again with the PI's gain cut to 25-60 % of the rule's
(`detect_benchmark.detuning`, DETUNED_GAIN), against the same records as drawn. Most plant
loops are tuned slower than a tuning rule gives; the sweep's are all tuned by SIMC. Prints,
for each, the readable sticky cycles called sticky (the sticky draws whose PV cycles, in 4
samples or more, as `quantify_benchmark` draws them) and the stiction-free records called
sticky (outside loads and noise alone); the report's table (`section`) reads the held-out
seed's first draws. Development seeds to choose anything (4040, 5050); the held-out 2026 is
measured: python python/bench/detuned_benchmark.py [STICKY] [FREE] [SEED]
(STICKY sticky draws, FREE records of each stiction-free kind; 1500 and 200 by default)."""

import sys

from detect_benchmark import BENCH_SEED, found_sentence, readable, study

FREE_KINDS = ("external", "clean")
# The report's draws of the held-out seed: about one sticky draw in seven has a readable
# cycle, so 600 give some eighty of each, in about two minutes for both tunings.
REPORT_STICKY = 600
REPORT_FREE = 100


def called_sticky(cases):
    """The Cases `detect` calls sticky."""
    return [c for c in cases if c.detection.stiction is True]


def summary(sticky, free):
    """Readable sticky cycles called sticky, by process; stiction-free records called sticky,
    by kind, and of those that cycle."""
    alarms = called_sticky(free)
    cycling = [c for c in free if c.detection.cycle.get("oscillates")]
    kinds = [f"{kind} {sum(c.kind == kind for c in alarms)} of "
             f"{sum(c.kind == kind for c in free)}" for kind in FREE_KINDS]
    return (f"{found_sentence(readable(sticky))}; stiction-free called sticky {len(alarms)} "
            f"of {len(free)} ({len(alarms) / max(len(free), 1):.1%}: {', '.join(kinds)}; "
            f"{len(cycling)} of them cycle)")


def tunings(sticky_count, free_count, seed):
    """(name, sticky Cases, stiction-free Cases) as drawn and detuned."""
    for name, detuned in (("as drawn", False), ("detuned", True)):
        sticky = study(sticky_count, seed, kind="sticky", cycling_only=True, with_sp=False,
                       detuned=detuned)
        free = [case for kind in FREE_KINDS
                for case in study(free_count, seed, kind=kind, detuned=detuned)]
        yield name, sticky, free


def section(sticky_count=REPORT_STICKY, free_count=REPORT_FREE, seed=BENCH_SEED):
    """The report's table: the same loops as drawn and behind a detuned controller."""
    rows = ["| the controller | readable sticky cycles | called sticky | stiction-free "
            "records | called sticky |", "|---|---|---|---|---|"]
    for name, sticky, free in tunings(sticky_count, free_count, seed):
        found = readable(sticky)
        called = len(called_sticky(found))
        alarms = len(called_sticky(free))
        rows.append(f"| {name} | {len(found)} | {called} ({called / max(len(found), 1):.0%}) "
                    f"| {len(free)} | {alarms} ({alarms / max(len(free), 1):.1%}) |")
    return "\n\n".join([
        f"Behind a detuned controller (`python/bench/detuned_benchmark.py`, seed {seed}): the "
        f"first {sticky_count} sticky draws (read where they cycle) and {free_count} records "
        "each of outside loads and of noise alone, as drawn (the PI tuned by SIMC) and with "
        "the PI's gain at 25-60 % of the rule's, as many plant loops run. A third of the "
        "combined model's training loops are detuned so.", "\n".join(rows)])


def main():
    sticky_count = int(sys.argv[1]) if len(sys.argv) > 1 else 1500
    free_count = int(sys.argv[2]) if len(sys.argv) > 2 else 200
    seed = int(sys.argv[3]) if len(sys.argv) > 3 else 4040
    for name, sticky, free in tunings(sticky_count, free_count, seed):
        print(f"seed {seed}, {name}: {summary(sticky, free)}", flush=True)


if __name__ == "__main__":
    main()
