"""How close S and J come: `detect` on sticky records only, the detector benchmark's recipe
(`detect_benchmark.draw_case` with every record sticky: S log-uniform 0.5-10 %, J / S 0.2-1,
sampled every 1-60 s, one artefact each, half through a second lag since stop 36), scored
where PV cycles and the verdict is True: the median relative error of S and J, overall, by
valve model and by process, and how often the true S and J lie in `detect`'s S_range and
J_range. The detector benchmark's own S and J
figures rest on the 17-20 sticky records of its mix that cycle; this gives a few hundred.
Development seeds (4040, 5050, 6060), not the benchmark's held-out 2026:
python python/bench/quantify_benchmark.py [RECORDS] [SEED]."""

import math
import sys

import numpy as np
from detect_benchmark import against_truth, draw_case
from stictionvalve.detection import detect, oscillation


def errors(count, seed, samples=751):
    """[(model, process, relative S error, relative J error, true S in S_range, true J in
    J_range, S_range's high / low)] of the records called sticky."""
    rows = []
    for index in range(count):
        _, _, record = draw_case(seed, index, samples, kind="sticky")
        if not oscillation.find(record.pv_true).oscillates:
            continue
        found = detect(record.op, record.pv, time=record.time)
        if found.stiction is True and math.isfinite(found.S):
            spec = record.spec
            rows.append((spec.model, spec.process, *against_truth(found, spec.S, spec.J),
                         found.S_range[1] / found.S_range[0]))
    return rows


def table(rows):
    lines = ["| records | n | S median abs | S median | J median abs | J median | S in range | "
             "J in range | S range high / low |", "|---|---|---|---|---|---|---|---|---|"]
    groups = [("all", rows)]
    for key in sorted({r[0] for r in rows}) + ["fopdt", "integrating"]:
        groups.append((key, [r for r in rows if key in r[:2]]))
    for name, part in groups:
        if not part:
            continue
        s, j = np.array([r[2] for r in part]), np.array([r[3] for r in part])
        inside_s, inside_j = np.mean([r[4] for r in part]), np.mean([r[5] for r in part])
        width = np.median([r[6] for r in part])
        lines.append(f"| {name} | {len(part)} | {np.median(abs(s)):.2f} | {np.median(s):+.2f} | "
                     f"{np.median(abs(j)):.2f} | {np.median(j):+.2f} | {inside_s:.0%} | "
                     f"{inside_j:.0%} | {width:.2f} |")
    return "\n".join(lines)


def main():
    count = int(sys.argv[1]) if len(sys.argv) > 1 else 2000
    seed = int(sys.argv[2]) if len(sys.argv) > 2 else 4040
    print(f"seed {seed}, {count} sticky records drawn")
    print(table(errors(count, seed)))


if __name__ == "__main__":
    main()
