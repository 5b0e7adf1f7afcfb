"""`detect` on loops behind a detuned controller: the detector benchmark's records
(`detect_benchmark`) drawn again with the PI's gain cut to 25-60 % of the rule's
(`detect_benchmark.detuning`, DETUNED_GAIN), against the same records as drawn. Most plant
loops are tuned slower than a tuning rule gives; the sweep's are all tuned by SIMC. Prints,
for each, the readable sticky cycles called sticky (the sticky draws whose PV cycles, in 4
samples or more, as `quantify_benchmark` draws them) and the stiction-free records called
sticky (outside loads and noise alone). Development seeds to choose anything (4040, 5050);
the held-out 2026 is measured: python python/bench/detuned_benchmark.py [STICKY] [FREE] [SEED]
(STICKY sticky draws, FREE records of each stiction-free kind; 1500 and 200 by default)."""

import sys

from detect_benchmark import found_sentence, readable, study

FREE_KINDS = ("external", "clean")


def summary(sticky, free):
    """Readable sticky cycles called sticky, by process; stiction-free records called sticky,
    by kind, and of those that cycle."""
    alarms = [c for c in free if c.detection.stiction is True]
    cycling = [c for c in free if c.detection.cycle.get("oscillates")]
    kinds = [f"{kind} {sum(c.kind == kind for c in alarms)} of "
             f"{sum(c.kind == kind for c in free)}" for kind in FREE_KINDS]
    return (f"{found_sentence(readable(sticky))}; stiction-free called sticky {len(alarms)} "
            f"of {len(free)} ({len(alarms) / max(len(free), 1):.1%}: {', '.join(kinds)}; "
            f"{len(cycling)} of them cycle)")


def main():
    sticky_count = int(sys.argv[1]) if len(sys.argv) > 1 else 1500
    free_count = int(sys.argv[2]) if len(sys.argv) > 2 else 200
    seed = int(sys.argv[3]) if len(sys.argv) > 3 else 4040
    for name, detuned in (("as drawn", False), ("detuned", True)):
        sticky = study(sticky_count, seed, kind="sticky", cycling_only=True, with_sp=False,
                       detuned=detuned)
        free = [case for kind in FREE_KINDS
                for case in study(free_count, seed, kind=kind, detuned=detuned)]
        print(f"seed {seed}, {name}: {summary(sticky, free)}", flush=True)


if __name__ == "__main__":
    main()
