"""The report's "Stiction from data" section: `stictionvalve.fit_valve` on records made by the
plain-Python reference models (MV noise 0.1 % of travel) against the truth, beside the method of
the public valve_estimation code (read for the method only: a coarse grid, then differential
evolution, then Nelder-Mead on the squared MV error), reimplemented here with scipy; and the
loss map of one record."""

import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import stictionvalve  # noqa: E402
from scipy.optimize import differential_evolution, minimize  # noqa: E402
from stictionvalve import fit_loop  # noqa: E402
from stictionvalve.fit import _loss  # noqa: E402

from isa import reference, suite  # noqa: E402

NOISE = 0.1
VALVES = [("vendor", 0.835, 0.835), ("small", 4.0, 3.0), ("overshoot", 5.0, -1.0)]


def random_walk(seed, n=10_000):
    op = 50 + np.cumsum(np.random.default_rng(seed).normal(0.0, 1.5, n))
    return np.clip(op, 0.0, 100.0)


def grid_de_nelder_mead(op, mv, model):
    """The comparison: a 10 x 10 grid, differential evolution over S and J in [0, span], then
    Nelder-Mead from its best point."""
    span = float(np.ptp(op))
    loss = lambda x: _loss(op, mv, model, abs(x[0]), abs(x[1]))  # noqa: E731
    axis = np.linspace(0, span, 10)
    coarse = min(((s, j) for s in axis for j in axis), key=loss)
    de = differential_evolution(loss, [(0, span), (0, span)], x0=coarse, seed=1, tol=1e-10,
                                maxiter=200, polish=False)
    nm = minimize(loss, de.x, method="Nelder-Mead", options={"xatol": 1e-5, "fatol": 1e-14})
    s, j = abs(nm.x[0]), abs(nm.x[1])
    return (s + j) / 2, (s - j) / 2


def rows():
    out = []
    for name, fs, fd in VALVES:
        for code, model in sorted(suite.MODELS.items()):
            op = random_walk(seed=code)
            truth = np.array(reference.MODELS[code](op, fs, fd))
            mv = truth + np.random.default_rng(7).normal(0, NOISE, len(op))
            started = time.perf_counter()
            fit = stictionvalve.fit_valve(op, mv, model=model)
            ours = time.perf_counter() - started
            started = time.perf_counter()
            de_fs, de_fd = grid_de_nelder_mead(op, mv, model)
            theirs = time.perf_counter() - started
            out.append((name, model, fs, fd, fit.fs, fit.fd, ours, de_fs, de_fd, theirs))
    return out


def loss_map(path):
    _, op = suite.TESTS["rampPause"]()
    valve = suite.VALVE_BY_NAME["nominal"]
    mv = np.array(reference.MODELS[1](op, valve.fs, valve.fd))
    mv += np.random.default_rng(2).normal(0, NOISE, len(mv))
    fit = stictionvalve.fit_valve(op, mv)
    fig, ax = plt.subplots(figsize=(6.5, 5))
    shown = ax.contourf(fit.j_grid, fit.s_grid, np.log10(fit.loss_grid + 1e-12), levels=30,
                        cmap="viridis")
    fig.colorbar(shown, label="log10 loss (mean squared MV error, %²)")
    ax.plot([valve.fs - valve.fd], [valve.fs + valve.fd], "wo", label="truth")
    ax.plot([fit.J], [fit.S], "r+", markersize=14, label="fit")
    ax.set_xlabel("J = fs - fd (% of travel)")
    ax.set_ylabel("S = fs + fd (% of travel)")
    ax.set_title("ISA rampPause, nominal valve, revised model")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def loop_study(out_dir, count=50):
    """The 50-loop study of fit_loop: relative errors of S and J, and a scatter plot."""
    from isa import loops

    results = loops.study(count=count, seed=1)
    cycling = [(loop, fit) for loop, cycles, fit in results if cycles]
    s_err = np.array([abs(fit.S - loop.s) / loop.s for loop, fit in cycling])
    j_err = np.array([abs(fit.J - loop.j) / loop.j for loop, fit in cycling])
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.5))
    for ax, (label, truth, found) in zip(axes, (
            ("S", [lp.s for lp, _ in cycling], [f.S for _, f in cycling]),
            ("J", [lp.j for lp, _ in cycling], [f.J for _, f in cycling]))):
        ax.plot(truth, found, "o", alpha=0.7)
        top = max(max(truth), 1.0) * 1.1
        ax.plot([0, top], [0, top], "k--", linewidth=1)
        ax.set_xlim(0, top)
        ax.set_ylim(0, max(top, max(found) * 1.05))
        ax.set_xlabel(f"{label} true (% of travel)")
        ax.set_ylabel(f"{label} from OP and PV (% of travel)")
    fig.suptitle("fit_loop on 50 simulated sticky loops (SIMC PI, FOPDT, load noise)")
    fig.tight_layout()
    fig.savefig(out_dir / "fit_loop_study.png", dpi=100)
    plt.close(fig)
    quartiles = lambda e: " / ".join(f"{100 * q:.1f} %" for q in np.percentile(e, [25, 50, 75]))  # noqa: E731
    return "\n".join([
        f"fit_loop (`stictionvalve.fit_loop`: outer grid over S and J, inner prediction-error "
        f"fit of a physical process with dead time and of its noise model) on {count} loops "
        "drawn by `python/isa/loops.py` "
        "(S 1-10 %, J/S 0.2-1, K 0.5-2, tau 5-50 s, dead time 1-10 s, SIMC PI, load noise, a "
        f"set-point step; 3,000 samples at 1 s). {len(cycling)} of them cycle without their "
        "load noise. Relative errors over the cycling loops, quartiles 25 / 50 / 75 %:", "",
        "| | S | J |", "|---|---|---|",
        f"| relative error | {quartiles(s_err)} | {quartiles(j_err)} |", "",
        "The noise model is integrated, so an offset and the drifting load do not bias the "
        "fit (fitted on levels, a wrong J fitted the drift as well as the right one). A loop "
        "whose J is below the load noise has no stick-slip pattern to fit.", "",
        "![fit_loop study](fit_loop_study.png)"])


def dataset_study(out_dir, each=12, samples=4000, seed=99):
    """fit_loop on loops of the sweep's distribution (revised valve, first-order process,
    with measurement noise and an input load), the ones that oscillate and the ones that do
    not: what the method can and cannot see."""
    from stictionvalve.dataset import Settings, distribution, partition

    # The loops as a sweep would write them (drawn, simulated, labelled), one at a time.
    settings = Settings(loops=1, seed=seed, samples=samples)
    rows, index, found = [], 0, {True: 0, False: 0}
    while min(found.values()) < each:
        label, trace = partition.simulate_loop(settings, index)
        index += 1
        if (label["model"], label["process"]) != ("revised", "fopdt") or label["S"] == 0:
            continue
        if found[label["oscillates"]] == each:
            continue
        found[label["oscillates"]] += 1
        fit = fit_loop(trace["op"], trace["pv"], distribution.TS, grid=17, zooms=4)
        rows.append((label, label["oscillates"], fit))
    count = len(rows)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for oscillates, colour, name in ((True, "tab:red", "oscillates"),
                                     (False, "tab:gray", "no oscillation")):
        part = [(truth, fit) for truth, osc, fit in rows if osc == oscillates]
        ax.scatter([truth["J_over_sigma_load"] for truth, _ in part],
                   [100 * abs(fit.S - truth["S"]) / truth["S"] for truth, _ in part], marker="o",
                   c=colour, label=f"S, {name}")
        ax.scatter([truth["J_over_sigma_load"] for truth, _ in part],
                   [100 * abs(fit.J - truth["J"]) / max(truth["J"], 1e-9) for truth, _ in part],
                   marker="x", c=colour, label=f"J, {name}")
    ax.set_xscale("log")
    ax.set_yscale("symlog", linthresh=1)
    ax.set_xlabel("J / sigma_load")
    ax.set_ylabel("relative error of fit_loop (%)")
    ax.legend(fontsize=8)
    ax.set_title(f"fit_loop on {count} loops of the sweep's distribution (revised, FOPDT)")
    fig.tight_layout()
    fig.savefig(out_dir / "fit_loop_dataset.png", dpi=100)
    plt.close(fig)
    table = ["| loops | n | fit sees stiction | S error, median | J error, median |",
             "|---|---|---|---|---|"]
    for name, keep in (("oscillating", True), ("not oscillating", False)):
        part = [(truth, fit) for truth, osc, fit in rows if osc == keep]
        if not part:
            continue
        s_err = np.median([abs(f.S - truth["S"]) / truth["S"] for truth, f in part])
        j_err = np.median([abs(f.J - truth["J"]) / max(truth["J"], 1e-9) for truth, f in part])
        seen = sum(f.oscillates for _, f in part)
        table.append(f"| {name} | {len(part)} | {seen} | {100 * s_err:.1f} % | "
                     f"{100 * j_err:.0f} % |")
    return "\n".join([
        f"The same fit on the first {each} oscillating and {each} non-oscillating loops drawn "
        f"from the sweep's distribution "
        f"(`stictionvalve.dataset.distribution`: revised valve, first-order process; unlike "
        f"the study above, white measurement noise on PV and the load at the valve; "
        f"{samples:,} samples), split by the dataset's oscillation label:", "",
        *table, "",
        "A loop without a stick-slip cycle (J at or below the load's standard deviation) has "
        "little to fit, and the fit itself says so (a sticky valve explains PV no better than "
        "a linear one: `fit.oscillates` and `fit.determined` are False). Before issue 22 the "
        "process was an equation error in differences and its regressor held MV[k], which "
        "already answers PV[k] through the controller: measurement noise dragged the pole "
        "below 0 on 11 of these 24 loops and J came back a median 86 % low on the oscillating "
        "ones. The regressor now stops at MV[k - 1] and the noise has a model of its own (an "
        "integrated moving average, through the process or at PV), so white measurement "
        "noise is taken for what it is.", "",
        "![fit_loop on the dataset's loops](fit_loop_dataset.png)"])


def section(out_dir, full=False):
    """Markdown of the section; writes fit_loss_map.png into out_dir. `full` adds the two
    fit_loop studies (about five minutes of fits)."""
    loss_map(out_dir / "fit_loss_map.png")
    table = ["| valve | model | fs, fd true | fit_valve | error | s | grid + DE + NM | error | s |",
             "|---|---|---|---|---|---|---|---|---|"]
    for name, model, fs, fd, a_fs, a_fd, a_t, b_fs, b_fd, b_t in rows():
        a_err = max(abs(a_fs - fs), abs(a_fd - fd))
        b_err = max(abs(b_fs - fs), abs(b_fd - fd))
        table.append(f"| {name} | {model} | {fs:g}, {fd:g} | {a_fs:.3f}, {a_fd:.3f} | "
                     f"{a_err:.3f} | {a_t:.2f} | {b_fs:.3f}, {b_fd:.3f} | {b_err:.3f} | "
                     f"{b_t:.2f} |")
    text = ("fs and fd from OP-MV records made by the plain-Python reference (a bounded random "
            "walk of 10,000 samples, MV noise 0.1 % of travel): `stictionvalve.fit_valve` "
            "beside the grid + differential evolution + Nelder-Mead method of the public "
            "valve_estimation code, reimplemented with scipy on the same loss. Errors are the "
            "larger of |fs error| and |fd error|, in % of travel.")
    studies = ([loop_study(out_dir), "", dataset_study(out_dir)] if full else [
        "The two studies of `fit_loop` (S and J from OP and PV on 50 closed loops, and on loops "
        "of the dataset's distribution) take about five minutes of fits: `bash scripts/run.sh "
        "--full` adds them here."])
    return "\n".join([text, "", *table, "", "![loss map](fit_loss_map.png)", "", *studies])
