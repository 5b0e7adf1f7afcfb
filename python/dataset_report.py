"""The report's dataset page: a sweep of `stictionvalve sweep` (the native engine on a
LocalCluster), its S-J scatter by oscillation, the share of oscillating loops against
J / sigma_load, and two of its loops. Writes the sweep to target/dataset/report-sweep."""

import shutil

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from stictionvalve.dataset import Settings, read, run  # noqa: E402

LOOPS = 2000
SEED = 2026
BINS = [0.0, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, np.inf]


def scatter(labels, path):
    fig, ax = plt.subplots(figsize=(6.5, 5))
    sticky = labels[labels["S"] > 0]
    for oscillates, colour, name in ((False, "tab:gray", "no oscillation"),
                                     (True, "tab:red", "oscillates")):
        part = sticky[sticky["oscillates"] == oscillates]
        ax.scatter(part["J"], part["S"], s=9, c=colour, alpha=0.6,
                   label=f"{name} ({len(part)})")
    ax.set_xscale("symlog", linthresh=0.05)
    ax.set_yscale("log")
    ax.set_xlabel("J = fs - fd (% of travel)")
    ax.set_ylabel("S = fs + fd (% of travel)")
    ax.set_title(f"{len(sticky)} sticky loops of the sweep (seed {SEED})")
    ax.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def shares(labels):
    """[(low, high, loops, oscillating)] over the J / sigma_load bins, sticky loops only."""
    sticky = labels[labels["S"] > 0]
    ratio = sticky["J_over_sigma_load"].to_numpy()
    rows = []
    for low, high in zip(BINS[:-1], BINS[1:]):
        inside = (ratio >= low) & (ratio < high)
        rows.append((low, high, int(inside.sum()), int(sticky["oscillates"].to_numpy()[inside].sum())))
    return rows


def half_way(rows):
    """The lowest J / sigma_load from which more than half the loops of every bin oscillate."""
    edge = float("inf")
    for low, _, n, osc in reversed(rows):
        if not (n and osc / n > 0.5):
            break
        edge = low
    return edge


def share_figure(rows, free_share, path):
    fig, ax = plt.subplots(figsize=(7, 4))
    names = [f"{low:g}-{high:g}" if np.isfinite(high) else f">{low:g}" for low, high, _, _ in rows]
    values = [100 * osc / n if n else 0 for _, _, n, osc in rows]
    ax.bar(names, values, color="tab:red", alpha=0.8)
    for x, (value, (_, _, n, _)) in enumerate(zip(values, rows)):
        ax.text(x, value + 1, f"n={n}", ha="center", fontsize=8)
    ax.axhline(100 * free_share, color="k", linestyle="--", linewidth=1,
               label=f"stiction-free loops: {100 * free_share:.1f} %")
    ax.set_ylim(0, 105)
    ax.set_xlabel("J / sigma_load")
    ax.set_ylabel("oscillating loops (%)")
    ax.legend(loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def examples(labels, traces, path):
    """The oscillating loop of the largest J / sigma_load, and a sticky loop without a cycle
    whose J is about its load's standard deviation."""
    sticky = labels[labels["S"] > 0]
    quiet = sticky[~sticky["oscillates"]]
    picks = [sticky[sticky["oscillates"]].sort_values("J_over_sigma_load").iloc[-1],
             quiet.iloc[int(np.argmin(np.abs(np.log(quiet["J_over_sigma_load"] + 1e-9))))]]
    fig, axes = plt.subplots(2, 2, figsize=(12, 6), gridspec_kw={"width_ratios": [3, 1]})
    for row, (axis_t, axis_p) in zip(picks, axes):
        loop = traces[traces["loop"] == row["loop"]]
        tail = loop[loop["k"] >= loop["k"].max() - 1500]
        axis_t.plot(tail["time"], tail["op"], label="OP", linewidth=0.8)
        axis_t.plot(tail["time"], tail["mv"], label="MV", linewidth=0.8)
        axis_t.plot(tail["time"], tail["pv"], label="PV", linewidth=0.8)
        axis_t.plot(tail["time"], tail["sp"], "k--", label="SP", linewidth=0.8)
        verdict = (f"oscillates, period {row['period']:.0f} s, amplitude {row['amplitude']:.2f}"
                   if row["oscillates"] else "no oscillation found")
        axis_t.set_title(f"loop {row['loop']}: {row['model']}, {row['process']}, S = "
                         f"{row['S']:.2f}, J = {row['J']:.2f}, J/sigma_load = "
                         f"{row['J_over_sigma_load']:.2f}: {verdict}", fontsize=9)
        axis_t.legend(loc="upper right", fontsize=7)
        axis_t.set_xlabel("time (s)")
        axis_p.plot(tail["op"], tail["mv"], linewidth=0.6)
        axis_p.set_xlabel("OP (%)")
        axis_p.set_ylabel("MV (%)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def section(out_dir, dataset_dir):
    """Markdown of the page; writes its pictures into out_dir."""
    settings = Settings(loops=LOOPS, seed=SEED)
    shutil.rmtree(dataset_dir, ignore_errors=True)  # made anew: never resumed from old code
    outcome = run(settings, dataset_dir, workers=2, progress=False)
    labels, traces = read(dataset_dir)
    scatter(labels, out_dir / "dataset_sj.png")
    rows = shares(labels)
    free = labels[labels["S"] == 0]
    free_share = float(free["oscillates"].mean()) if len(free) else 0.0
    share_figure(rows, free_share, out_dir / "dataset_share.png")
    examples(labels, traces, out_dir / "dataset_examples.png")
    sticky = labels[labels["S"] > 0]
    ratio = sticky["J_over_sigma_load"]
    below_1 = sticky[ratio < 1]["oscillates"].mean()
    above_2 = sticky[ratio > 2]["oscillates"].mean()
    above_8 = sticky[ratio > 8]["oscillates"].mean()
    table = ["| J / sigma_load | loops | oscillating | share |", "|---|---|---|---|"]
    for low, high, n, osc in rows:
        name = f"{low:g} - {high:g}" if np.isfinite(high) else f"> {low:g}"
        table.append(f"| {name} | {n} | {osc} | {100 * osc / n if n else 0:.0f} % |")
    text = (
        f"`stictionvalve sweep --loops {LOOPS} --seed {SEED}` (8,000 samples a loop at Ts = "
        f"1 s; the distribution is documented in `stictionvalve.dataset.distribution`): "
        f"{outcome.loops} loops, {outcome.failed} failed, {len(free)} without stiction. The "
        "labels read the second half of each record (constant set point); a loop oscillates "
        "when PV's autocorrelation has regular zero crossings (Thornhill et al. 2003, r > 1) "
        "and is still at least 0.3 one period on.")
    low, high, n, osc = rows[BINS.index(2.0)]
    check = (
        f"Checked on these loops, the claim that none oscillates below J / sigma_load = 1 and "
        f"most do above 2: below 1, {100 * below_1:.1f} % oscillate (stiction-free loops "
        f"labelled oscillating, the detector's false positives: {100 * free_share:.1f} %); "
        f"above 2, {100 * above_2:.0f} % in all, but only {100 * osc / max(n, 1):.0f} % "
        f"between {low:g} and {high:g}; more than half oscillate in every bin from "
        f"{half_way(rows):g} on, and {100 * above_8:.0f} % above 8. So the first half holds "
        "and the second only for J well above 2 sigma_load: measurement noise on PV, slow "
        "loads (time constants up to 100 s) and wide bands whose cycles outlast the 4,000-s "
        "window make a J of a few load standard deviations too little for a clear cycle here.")
    return "\n\n".join([text, "\n".join(table), check,
                        "![S-J scatter by oscillation](dataset_sj.png)",
                        "![share oscillating against J / sigma_load](dataset_share.png)",
                        "![two loops of the sweep](dataset_examples.png)"])
