"""How close S and J come: `detect` on sticky records only, the detector benchmark's recipe
(`detect_benchmark.draw_case` with every record sticky: S log-uniform 0.5-10 %, J / S 0.2-1,
sampled every 1-60 s, one artefact each, half through a second lag since stop 36), scored
where PV cycles: how many `detect` calls sticky, and where it does, the median relative error
of S and J, overall, by valve model, by process and by the loop's order, and how often the
true S and J lie in `detect`'s S_range and J_range. The detector benchmark's own figures rest
on the thirty-odd sticky records of its mix that cycle; this gives a few hundred.
Development seeds 4040, 5050 and 6060 to choose anything; the report's section reads the
benchmark's held-out seed (2026), measured, never tuned on:
python python/bench/quantify_benchmark.py [RECORDS] [SEED]."""

from dataclasses import dataclass
import math
from pathlib import Path
import sys

import numpy as np
import detect_benchmark
from detect_benchmark import BENCH_SEED, ORDERS, against_truth, legible, readable
from stictionvalve.detection import MIN_PERIOD_SAMPLES

# The report's sample: about one sticky draw in six cycles and one in eight is called sticky
# (3000 held-out draws: 548 and 393 at stop 40), so a thousand give over a hundred (115).
REPORT_RECORDS = 1000


@dataclass(frozen=True)
class Quantified:
    """One sticky record called sticky: its valve and loop, and what `detect` found."""

    model: str
    process: str  # "fopdt" or "integrating"
    order: str  # ORDERS
    S: float  # noqa: N815 (the literature's names)
    J: float  # noqa: N815
    found_S: float  # noqa: N815
    found_J: float  # noqa: N815
    S_error: float  # noqa: N815 (relative, signed)
    J_error: float  # noqa: N815
    S_inside: bool  # noqa: N815 (the true S in S_range)
    J_inside: bool  # noqa: N815
    S_width: float  # noqa: N815 (S_range's high / low)


@dataclass(frozen=True)
class Study:
    """The sticky draws of one seed: the Quantified of those called sticky, and how many cycle,
    how many of those with a cycle of MIN_PERIOD_SAMPLES or more (`detect_benchmark.legible`),
    and how many of each `detect` calls sticky (the detection target's share, on many more
    sticky records than the benchmark's mix holds)."""

    rows: list
    cycling: int
    readable: int
    called_cycling: int
    called_readable: int


def study(count, seed, samples=751):
    """The Study of the first `count` sticky draws of `seed`: `detect` where PV cycles, without
    the set point."""
    cases = detect_benchmark.study(count, seed, samples, kind="sticky", cycling_only=True,
                                   with_sp=False)
    called = [c for c in cases if c.detection.stiction is True]
    rows = [Quantified(c.model, c.process, c.order, c.S, c.J, c.detection.S, c.detection.J,
                       *against_truth(c.detection, c.S, c.J),
                       c.detection.S_range[1] / c.detection.S_range[0])
            for c in called if math.isfinite(c.detection.S)]
    return Study(rows, len(cases), len(readable(cases)), len(called),
                 sum(1 for c in called if legible(c.detection)))


def found_share(result):
    """A sentence: how many of the study's cycling sticky records `detect` calls sticky."""
    return (f"{result.cycling} cycle, {result.readable} of them with a cycle of "
            f"{MIN_PERIOD_SAMPLES} samples or more; `detect` calls "
            f"{result.called_readable / max(result.readable, 1):.0%} of those sticky "
            f"({result.called_readable}) and {result.called_cycling / max(result.cycling, 1):.0%}"
            " of all that cycle (target 95 %)")


def table(rows):
    lines = ["| records | n | S median abs | S median | J median abs | J median | S in range | "
             "J in range | S range high / low |", "|---|---|---|---|---|---|---|---|---|"]
    groups = [("all", rows)]
    for key in sorted({r.model for r in rows}) + ["fopdt", "integrating", *ORDERS]:
        groups.append((key, [r for r in rows if key in (r.model, r.process, r.order)]))
    for name, part in groups:
        if not part:
            continue
        s, j = np.array([r.S_error for r in part]), np.array([r.J_error for r in part])
        inside_s = np.mean([r.S_inside for r in part])
        inside_j = np.mean([r.J_inside for r in part])
        width = np.median([r.S_width for r in part])
        lines.append(f"| {name} | {len(part)} | {np.median(abs(s)):.2f} | {np.median(s):+.2f} | "
                     f"{np.median(abs(j)):.2f} | {np.median(j):+.2f} | {inside_s:.0%} | "
                     f"{inside_j:.0%} | {width:.2f} |")
    return "\n".join(lines)


def figure(rows, path):
    """S and J found against the valve's own, log scales, the targets' bands shaded."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import FixedLocator, FormatStrFormatter, NullFormatter

    fig, axes = plt.subplots(1, 2, figsize=(10, 4.6))
    for ax, name, band in ((axes[0], "S", 0.10), (axes[1], "J", 0.25)):
        truth = np.array([getattr(r, name) for r in rows])
        found = np.array([getattr(r, f"found_{name}") for r in rows])
        low, high = 0.8 * truth.min(), 1.25 * truth.max()
        line = np.geomspace(low, high, 50)
        ax.fill_between(line, line * (1 - band), line * (1 + band), color="0.85")
        ax.set_title(f"{name}: grey within {band:.0%} of the truth (the target for the median)",
                     fontsize=9)
        ax.plot(line, line, color="k", lw=0.8)
        for process, colour in (("fopdt", "tab:blue"), ("integrating", "tab:orange")):
            for order, marker in zip(ORDERS, ("o", "^")):
                mine = [i for i, r in enumerate(rows) if r.process == process and r.order == order]
                if mine:
                    ax.scatter(truth[mine], np.maximum(found[mine], low), s=14, marker=marker,
                               color=colour, alpha=0.7, label=f"{process}, {order} ({len(mine)})")
        ax.set_xscale("log")
        ax.set_yscale("log")
        for axis in (ax.xaxis, ax.yaxis):
            axis.set_major_locator(FixedLocator([0.2, 0.5, 1, 2, 5, 10]))
            axis.set_major_formatter(FormatStrFormatter("%g"))
            axis.set_minor_formatter(NullFormatter())
        ax.set_xlim(low, high)
        ax.set_ylim(low, high)
        ax.set_xlabel(f"the valve's {name} (% of travel)")
        ax.set_ylabel(f"{name} found by detect (% of travel; 0 drawn at the axis)")
    axes[0].legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def section(out_dir, count=REPORT_RECORDS, seed=BENCH_SEED):
    """The report's Markdown section; the figure into out_dir."""
    result = study(count, seed)
    figure(result.rows, Path(out_dir) / "quantify_scatter.png")
    return "\n\n".join([
        f"How close S and J come, on more records than the mix above holds: {count} sticky "
        f"records of the same recipe (seed {seed}, held out; "
        f"`python/bench/quantify_benchmark.py`): {found_share(result)}. Where the verdict is "
        f"True ({len(result.rows)} records), the median relative error of S (target 0.10) "
        "and J (target 0.25), the signed median, and how often the truth lies in `S_range` "
        "and `J_range`:",
        table(result.rows), "![S and J found against the truth](quantify_scatter.png)"])


def main():
    count = int(sys.argv[1]) if len(sys.argv) > 1 else 2000
    seed = int(sys.argv[2]) if len(sys.argv) > 2 else 4040
    result = study(count, seed)
    print(f"seed {seed}, {count} sticky records drawn: {found_share(result)}")
    print(table(result.rows))


if __name__ == "__main__":
    main()
