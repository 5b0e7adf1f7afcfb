"""The closed loop users build the valve into: a PI flow controller, the StictionValve FMU (in
fmpy) and a first-order-plus-dead-time process, for the vendor, nominal, rough and an ideal
valve (fs = fd = 0). Writes target/report/closed_loop.png and prints the limit cycles.

    .venv/bin/python python/closed_loop.py
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))

from isa import loop, suite  # noqa: E402
from isa.simulate import ROOT  # noqa: E402

OUT = ROOT / "target" / "report"
VALVES = list(suite.VALVES) + [suite.Valve("ideal", 0.0, 0.0)]
COLOURS = {"vendor": "tab:green", "nominal": "tab:blue", "rough": "tab:red", "ideal": "tab:gray"}


def results(settings=loop.Loop()):
    """Per valve: the FMU's loop trace, its PV cycle (period, amplitude) and the estimate."""
    rows = []
    for valve in VALVES:
        trace = loop.run_fmu(valve.fs, valve.fd, settings)
        period, amplitude = loop.cycle(trace)
        estimate = loop.stick_slip_estimate(valve.fs, valve.fd, amplitude, settings) \
            if period else None
        rows.append({"valve": valve, "trace": trace, "period": period,
                     "amplitude": amplitude, "estimate": estimate})
    return rows


def figure(rows, path, settings=loop.Loop()):
    fig, axes = plt.subplots(len(rows), 2, figsize=(13, 2.6 * len(rows)),
                             gridspec_kw={"width_ratios": [3, 1]})
    for (trend, phase), row in zip(axes, rows):
        valve, trace = row["valve"], row["trace"]
        t = trace["time"]
        trend.plot(t, trace["setpoint"], "k--", lw=1, label="set point")
        trend.plot(t, trace["PV"], color=COLOURS[valve.name], lw=1.4, label="PV (flow)")
        trend.plot(t, trace["MV"], color="tab:orange", lw=1, label="MV (stem)")
        trend.plot(t, trace["OP"], color="tab:purple", lw=0.8, alpha=0.6, label="OP (controller)")
        cycle = (f"limit cycle: period {row['period']:.1f} s, PV amplitude "
                 f"{row['amplitude']:.2f} %" if row["period"] else "no limit cycle")
        trend.set_title(f"{valve.name} valve (fs = {valve.fs}, fd = {valve.fd} %): {cycle}",
                        fontsize=10)
        trend.set_ylabel("%")
        trend.set_xlim(0, settings.stop)
        trend.legend(loc="upper right", fontsize=7, ncol=4)
        trend.grid(alpha=0.3)
        late = t >= settings.stop / 2
        phase.plot(trace["OP"][late], trace["MV"][late], color=COLOURS[valve.name], lw=1,
                   marker="o", markersize=3, markevery=500)
        phase.set_xlabel("OP (%)")
        phase.set_ylabel("MV (%)")
        phase.set_title("OP-MV, second half", fontsize=9)
        phase.grid(alpha=0.3)
    axes[-1][0].set_xlabel("time (s)")
    fig.suptitle(f"PI flow loop (Kc = {settings.kc}, Ti = {settings.ti} s) with a FOPDT process "
                 f"(K = {settings.gain}, tau = {settings.time_constant} s, theta = "
                 f"{settings.dead_time} s), set point {settings.start} -> {settings.setpoint} % "
                 f"at {settings.t_step} s", fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)


def markdown(rows):
    lines = ["| valve | fs (%) | fd (%) | limit cycle | period (s) | stick-slip estimate (s) | "
             "PV amplitude (%) | J/2 (%) |", "|---|---|---|---|---|---|---|---|"]
    for row in rows:
        v = row["valve"]
        period = f"{row['period']:.1f}" if row["period"] else "-"
        estimate = f"{row['estimate']:.1f}" if row["estimate"] else "-"
        lines.append(f"| {v.name} | {v.fs} | {v.fd} | {'yes' if row['period'] else 'no'} | "
                     f"{period} | {estimate} | {row['amplitude']:.2f} | {(v.fs - v.fd) / 2:.2f} |")
    return "\n".join(lines)


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    rows = results()
    figure(rows, OUT / "closed_loop.png")
    table = markdown(rows)
    (OUT / "closed_loop.md").write_text(table + "\n")
    print(table)
    return rows


if __name__ == "__main__":
    main()
