"""The picture of a Detection: the analysed window's OP and PV against time, and PV against OP
with the ellipse fitted to them band-passed around the cycle (the apparent stiction is its
width along OP)."""

import math

import numpy as np

from . import bicoherence, oscillation


def draw(found, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    signals = found.signals
    fig, (traces, phase) = plt.subplots(1, 2, figsize=(12, 4.5),
                                        gridspec_kw={"width_ratios": [2, 1]})
    verdict = {True: "sticky", False: "not sticky", None: "cannot tell"}[found.stiction]
    fig.suptitle(f"{verdict} (score {found.score:.2f}): {found.reason}"[:150], fontsize=9)
    if not signals:
        traces.text(0.5, 0.5, found.reason, ha="center", wrap=True)
        phase.axis("off")
    else:
        t = signals["time"]
        traces.plot(t, signals["pv"], color="tab:blue", lw=0.9, label="PV")
        traces.set_xlabel("time (s)")
        traces.set_ylabel("PV")
        right = traces.twinx()
        right.plot(t, signals["op"], color="tab:red", lw=0.9, label="OP")
        right.set_ylabel("OP (%)")
        traces.legend(loc="upper left")
        right.legend(loc="upper right")
        op, y = signals["op"], signals["y"]
        phase.plot(op, y, ".", ms=2, color="0.6", label="record")
        if math.isfinite(found.period):
            period = found.period / found.ts
            op_f = oscillation.band_passed(op, period) + np.mean(op)
            y_f = oscillation.band_passed(y, period) + np.mean(y)
            phase.plot(op_f, y_f, color="tab:blue", lw=0.8, label="band-passed")
            ellipse = bicoherence.fit_ellipse(op_f, y_f)
            if ellipse is not None:
                centre, semi, axes, (mx, my, sx, sy) = ellipse
                angle = np.linspace(0, 2 * math.pi, 200)
                points = axes @ np.vstack((semi[0] * np.cos(angle), semi[1] * np.sin(angle)))
                phase.plot(mx + sx * (centre[0] + points[0]), my + sy * (centre[1] + points[1]),
                           color="tab:red", lw=1.5, label="fitted ellipse")
        phase.set_xlabel("OP (%)")
        phase.set_ylabel("PV (detrended)")
        phase.legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
