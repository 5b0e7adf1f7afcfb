"""Simulates the ISA suite with fmpy on the packaged FMU and writes target/report/:
CSV traces, time plots and OP-MV phase plots (PNG), and the pass table (index.html, report.md).

A case passes when MV stays within 0.5 % of travel of the physically expected trace
(SPEC section 3, isa.stem_force.revised) at every sample.
"""

import csv
import html
import sys
import time
from contextlib import contextmanager
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))

import closed_loop  # noqa: E402
sys.path.insert(0, str(Path(__file__).resolve().parent / "bench"))
import detect_benchmark  # noqa: E402
import detuned_benchmark  # noqa: E402
import detect_example  # noqa: E402
import dataset_report  # noqa: E402
import fit_report  # noqa: E402
import quantify_benchmark  # noqa: E402
from isa import platforms, stem_force, suite  # noqa: E402
from isa.simulate import FMU, FMU3, ROOT, after_events, run, run_me, sampled_inputs  # noqa: E402

OUT = ROOT / "target" / "report"
PASS_TOLERANCE = 0.5  # % of travel
COLOURS = {"vendor": "tab:green", "nominal": "tab:blue", "rough": "tab:red", "fig5": "tab:purple"}
MODEL_TITLES = {
    1: "revised (Li 2015)",
    2: "twoLayer (Chen 2008)",
    3: "he (He 2007)",
    4: "kano (Kano 2004)",
    5: "choudhury (Choudhury 2008)",
}
TEST_TITLES = {
    "dynamic": "dynamic: 0 -> 100 -> 0 % ramps",
    "rampPause": "rampPause: 20 % ramps with 1 s pauses",
    "baseline": "baseline: 2 % steps from 50 %",
    "smallStep": "smallStep: 0.1 % steps from 50 %",
    "responseTime": "responseTime: growing steps from 50 %",
    "reversal": "Li 2015 Fig. 5 reversal (fs = 30, fd = 15)",
}


def simulate_all(fmu=FMU, model_exchange=False):
    """{(test, model, valve name): (t, op, mv, physical)} for the 15 cases and the reversal.
    Model Exchange: MV after each time event n Ts, the answer to OP(n Ts)."""
    traces = {}
    signals = dict(suite.TESTS)
    signals["reversal"] = suite.reversal
    for test, make in signals.items():
        t, op = make()
        valves = [suite.REVERSAL_VALVE] if test == "reversal" else suite.VALVES
        for valve in valves:
            inputs = op if model_exchange else sampled_inputs(op)
            physical = np.array(stem_force.revised(inputs, valve.fs, valve.fd)[0])
            for model in suite.MODELS:
                if model_exchange:
                    result = run_me(t, op, valve, model, ts=suite.STEP, fmu=fmu)
                    mv = after_events(result, suite.STEP, len(op))
                    traces[(test, model, valve.name)] = (t, op, mv, physical)
                else:
                    result = run(t, op, valve.fs, valve.fd, model=model, fmu=fmu)
                    traces[(test, model, valve.name)] = (result["time"], op, result["MV"],
                                                         physical)
    return traces


def fmi3_section(fmi2_table):
    """The pass tables of the FMI 3.0 FMU: Co-Simulation (compared with the FMI 2.0 table) and
    Model Exchange (scored on MV after each time event n Ts, the answer to OP(n Ts))."""
    cs = pass_table(simulate_all(FMU3))
    me = pass_table(simulate_all(FMU3, model_exchange=True))
    same = "the same worst deviations as" if cs == fmi2_table else "DIFFERENT deviations from"
    return [(f"FMI 3.0 Co-Simulation (`target/fmu/fmi3/StictionValve.fmu`, fmpy's FMI 3.0 "
             f"master, the same steps): {same} the FMI 2.0 table above.", cs),
            ("FMI 3.0 Model Exchange (fmpy's FMI 3.0 solver loop, a time event every Ts = "
             "0.01 s), scored on MV after each event:", me)]


def write_csv(traces):
    folder = OUT / "traces"
    folder.mkdir(parents=True, exist_ok=True)
    for (test, model, valve), (t, op, mv, physical) in traces.items():
        path = folder / f"{test}_{suite.MODELS[model]}_{valve}.csv"
        with path.open("w", newline="") as f:
            writer = csv.writer(f)
            writer.writerow(["time_s", "OP_percent", "MV_percent", "MV_expected_percent"])
            for row in zip(t, op, mv, physical):
                writer.writerow([f"{v:.10g}" for v in row])


def pass_table(traces):
    """{model: {(test, valve): worst deviation}} over the 15 ISA cases and the Fig. 5 reversal."""
    table = {}
    for model in suite.MODELS:
        table[model] = {}
        for test, valve in suite.cases() + [("reversal", suite.REVERSAL_VALVE)]:
            _, _, mv, physical = traces[(test, model, valve.name)]
            table[model][(test, valve.name)] = float(np.max(np.abs(mv - physical)))
    return table


def reversal_mark(cases):
    return "✓" if cases[("reversal", suite.REVERSAL_VALVE.name)] <= PASS_TOLERANCE else "✗"


def valves_of(test):
    return [suite.REVERSAL_VALVE] if test == "reversal" else list(suite.VALVES)


def time_figure(traces, test):
    fig, axes = plt.subplots(len(suite.MODELS), 1, figsize=(10, 13), sharex=True)
    for ax, model in zip(axes, suite.MODELS):
        t, op, _, _ = traces[(test, model, valves_of(test)[0].name)]
        ax.plot(t, op, color="black", lw=1.2, label="OP (controller output)")
        for valve in valves_of(test):
            _, _, mv, _ = traces[(test, model, valve.name)]
            ax.step(t, mv, where="post", color=COLOURS[valve.name], lw=1.2,
                    label=f"MV, {valve.name} valve (fs {valve.fs}, fd {valve.fd})")
        ax.set_title(MODEL_TITLES[model], fontsize=10, loc="left")
        ax.set_ylabel("%  of travel")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, loc="best")
    axes[-1].set_xlabel("time (s)")
    fig.suptitle(f"{TEST_TITLES[test]}: OP and MV against time")
    fig.tight_layout()
    path = OUT / f"time_{test}.png"
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path.name


def phase_figure(traces, test):
    models = list(suite.MODELS)
    fig, axes = plt.subplots(1, len(models), figsize=(17, 4), sharex=True, sharey=True)
    for ax, model in zip(axes, models):
        for valve in valves_of(test):
            t, op, mv, _ = traces[(test, model, valve.name)]
            # MV at row k+1 answers OP at row k: pair each sample with the OP it took.
            ax.plot(np.clip(op[:-1], 0, 150), mv[1:], color=COLOURS[valve.name], lw=1.0,
                    label=f"{valve.name}")
        ax.plot([0, 100], [0, 100], color="grey", lw=0.6, ls="--", label="ideal valve")
        ax.set_title(MODEL_TITLES[model], fontsize=9)
        ax.set_xlabel("OP (%)")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("MV (%)")
    axes[0].legend(fontsize=8, loc="upper left")
    fig.suptitle(f"{TEST_TITLES[test]}: OP-MV phase plot (the stiction signature)")
    fig.tight_layout()
    path = OUT / f"phase_{test}.png"
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return path.name


def markdown_table(table):
    tests = list(suite.TESTS)
    head = "| model | " + " | ".join(f"{t} {v.name}" for t in tests for v in suite.VALVES) + " | passed |"
    rule = "|---|" + "---|" * (len(tests) * len(suite.VALVES)) + "---|"
    rows = [head, rule]
    for model, cases in table.items():
        cells = ["pass" if cases[(t, v.name)] <= PASS_TOLERANCE else f"FAIL ({cases[(t, v.name)]:.1f})"
                 for t in tests for v in suite.VALVES]
        passed = sum(c == "pass" for c in cells)
        rows.append(f"| {suite.MODELS[model]} | " + " | ".join(cells) + f" | {passed}/15 |")
    return "\n".join(rows)


def compact_markdown_table(table):
    """Models as rows, tests as columns, the three valves as v/n/r marks in each cell."""
    rows = ["| model | " + " | ".join(suite.TESTS) + " | ISA passed | Fig. 5 reversal |",
            "|---|" + "---|" * len(suite.TESTS) + "---|---|"]
    for model, cases in table.items():
        cells, passed = [], 0
        for test in suite.TESTS:
            marks = []
            for valve in suite.VALVES:
                ok = cases[(test, valve.name)] <= PASS_TOLERANCE
                passed += ok
                marks.append(f"{valve.name[0]} {'✓' if ok else '✗'}")
            cells.append(" ".join(marks))
        rows.append(f"| {suite.MODELS[model]} | " + " | ".join(cells)
                    + f" | {passed}/15 | {reversal_mark(cases)} |")
    return "\n".join(rows)


def html_table(table):
    tests = list(suite.TESTS)
    out = ["<table><tr><th rowspan=2>model</th>"]
    out += [f"<th colspan=3>{html.escape(t)}</th>" for t in tests]
    out.append("<th rowspan=2>ISA passed</th><th rowspan=2>Fig. 5 reversal</th></tr><tr>")
    out += [f"<th>{v.name}</th>" for _ in tests for v in suite.VALVES]
    out.append("</tr>")
    for model, cases in table.items():
        out.append(f"<tr><td>{html.escape(MODEL_TITLES[model])}</td>")
        passed = 0
        for t in tests:
            for v in suite.VALVES:
                dev = cases[(t, v.name)]
                ok = dev <= PASS_TOLERANCE
                passed += ok
                label = "pass" if ok else f"fail<br><small>{dev:.1f} %</small>"
                out.append(f"<td class={'pass' if ok else 'fail'} title='max |MV - expected| = {dev:.3g} %'>{label}</td>")
        rev = cases[("reversal", suite.REVERSAL_VALVE.name)]
        rev_ok = rev <= PASS_TOLERANCE
        out.append(f"<td><b>{passed}/15</b></td><td class={'pass' if rev_ok else 'fail'}>"
                   f"{'holds' if rev_ok else f'slips ({rev:.1f} %)'}</td></tr>")
    out.append("</table>")
    return "".join(out)


INTRO = """StictionValve simulated with fmpy on the packaged FMU (`target/fmu/StictionValve.fmu`),
communication step 0.01 s, OP given on that grid. A case passes when MV stays within
0.5 % of travel of the physically expected trace of SPEC section 3 at every sample: the valve
stays put until the pent-up command exceeds fs, jumps by J = fs - fd, follows OP fd behind,
stops when OP stops, needs J more to go on the same way and S = fs + fd to reverse.
Valves: vendor fs = fd = 0.835; nominal fs = 32.22, fd = 26.72; rough fs = 50.42, fd = 41.82.
The Fig. 5 reversal (Li 2015: fs = 30, fd = 15, OP ramps to 40 and drops to 0 at once) is
scored the same way: a physical valve holds where it stopped."""


LOOP_TEXT = ("A PI flow controller, the FMU (revised model, in fmpy) and a first-order-plus-"
             "dead-time process in one loop (python/closed_loop.py), stepped every 0.1 s; the "
             "valve samples at its default Ts = 0.01 s, ten times per step with OP held. "
             "Stiction turns the set-point "
             "step into a stick-slip limit cycle with the nominal and rough valves; the ideal valve "
             "settles. The stick-slip estimate is T = 2 S Ti / (Kc a), a the PV amplitude.")


BENCH_SUMMARY = ROOT / "target" / "bench" / "summary.md"


def bench_section():
    """The benchmark table, when scripts/bench.sh has written one (the main job does not run it)."""
    if not BENCH_SUMMARY.exists():
        return None
    return BENCH_SUMMARY.read_text().strip()


def platform_section():
    """The packaged platforms (the packager's table), the archive's size and the build time."""
    table = platforms.table()
    rows = ["| folder | built for | minimum OS | in this archive | how it is checked here |",
            "|---|---|---|---|---|"]
    for p in table["platforms"]:
        triples = " + ".join(s["triple"] for s in p["slices"])
        packaged = "yes" if p["folder"] in table["packaged"] else "no"
        rows.append(f"| binaries/{p['folder']} | {triples} | {p['minimum_os']} | {packaged} | "
                    f"{p['tested_here']} |")
    size = FMU.stat().st_size / 1e6
    rows += ["", f"Archive: {size:.1f} MB; the libraries were built in "
                 f"{table['build_seconds']:.0f} s (this run of the packager)."]
    return "\n".join(rows)


def write_pages(table, time_pngs, phase_pngs, loop_table, fmi3_tables, fit_md, dataset_md,
                detect_md):
    bench = bench_section()
    platform_md = platform_section()
    md = ["# StictionValve ISA report", "", INTRO, "", "## ISA pass table", "",
          compact_markdown_table(table), "",
          "v, n, r: vendor, nominal and rough valve. Worst deviation of each failing case:", "",
          markdown_table(table), "", "## FMI 3.0 pass tables", ""]
    for caption, fmi3_table in fmi3_tables:
        md += [caption, "", compact_markdown_table(fmi3_table), ""]
    md += ["## Traces against time", ""]
    md += [f"![{name}]({name})" for name in time_pngs]
    md += ["", "## OP-MV phase plots", ""]
    md += [f"![{name}]({name})" for name in phase_pngs]
    md += ["", "## Closed loop: the limit cycle stiction causes", "", LOOP_TEXT, "",
           loop_table, "", "![closed loop](closed_loop.png)"]
    md += ["", "## Stiction from data", "", fit_md]
    md += ["", "## Stiction in plant-like records: the benchmark of detectors", "", detect_md]
    md += ["", "## A labelled dataset of sticky loops", "", dataset_md]
    md += ["", "## Platforms", "", platform_md]
    if bench:
        md += ["", "## Speed and memory (from `scripts/bench.sh`)", "", bench]
    md += ["", "CSV traces (time, OP, MV, expected MV) for every case and model: `traces/`.", ""]
    (OUT / "report.md").write_text("\n".join(md))

    style = """body{font-family:sans-serif;max-width:1400px;margin:auto;padding:1em}
table{border-collapse:collapse;font-size:13px}td,th{border:1px solid #bbb;padding:3px 6px;text-align:center}
td.pass{background:#d7f5d7}td.fail{background:#f8d0d0}img{max-width:100%;border:1px solid #ddd;margin:6px 0}"""
    body = [f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>StictionValve ISA report</title><style>{style}</style></head><body>",
            "<h1>StictionValve ISA report</h1>", f"<p>{html.escape(INTRO)}</p>",
            "<h2>ISA pass table</h2>", html_table(table), "<h2>FMI 3.0 pass tables</h2>"]
    for caption, fmi3_table in fmi3_tables:
        body += [f"<p>{html.escape(caption)}</p>", html_table(fmi3_table)]
    body.append("<h2>Traces against time</h2>")
    body += [f"<img src='{n}' alt='{n}'>" for n in time_pngs]
    body.append("<h2>OP-MV phase plots</h2>")
    body += [f"<img src='{n}' alt='{n}'>" for n in phase_pngs]
    body += ["<h2>Closed loop: the limit cycle stiction causes</h2>",
             f"<p>{html.escape(LOOP_TEXT)}</p>", markdown_to_html(loop_table),
             "<img src='closed_loop.png' alt='closed loop'>"]
    body += ["<h2>Stiction from data</h2>", *blocks_to_html(fit_md)]
    body += ["<h2>Stiction in plant-like records: the benchmark of detectors</h2>",
             *blocks_to_html(detect_md)]
    body += ["<h2>A labelled dataset of sticky loops</h2>", *blocks_to_html(dataset_md)]
    platform_rows, _, platform_note = platform_md.partition("\n\n")
    body += ["<h2>Platforms</h2>", markdown_to_html(platform_rows),
             f"<p>{html.escape(platform_note)}</p>"]
    if bench:
        body += ["<h2>Speed and memory (from <code>scripts/bench.sh</code>)</h2>",
                 markdown_to_html(bench)]
    body.append("<p>CSV traces (time, OP, MV, expected MV) for every case and model: <code>traces/</code>.</p></body></html>")
    (OUT / "index.html").write_text("\n".join(body))


def blocks_to_html(markdown):
    """A section's Markdown blocks (paragraphs, tables, pictures) as HTML elements."""
    out = []
    for block in markdown.split("\n\n"):
        if block.startswith("|"):
            out.append(markdown_to_html(block))
        elif block.startswith("```"):
            out.append(f"<pre>{html.escape(block.strip('`').strip())}</pre>")
        elif block.startswith("!["):
            name = block[block.index("(") + 1:-1]
            out.append(f"<img src='{name}' alt='{name}'>")
        else:
            out.append(f"<p>{html.escape(block)}</p>")
    return out


def markdown_to_html(table):
    """A plain Markdown table (header, rule, rows) as an HTML table."""
    lines = [line.strip().strip("|").split("|") for line in table.splitlines()]
    head = "".join(f"<th>{html.escape(c.strip())}</th>" for c in lines[0])
    rows = ["<tr>" + "".join(f"<td>{html.escape(c.strip())}</td>" for c in row) + "</tr>"
            for row in lines[2:]]
    return f"<table><tr>{head}</tr>{''.join(rows)}</table>"


@contextmanager
def stage(what):
    """Says what the report is doing, and how long it took."""
    print(f"report: {what} ...", flush=True)
    started = time.monotonic()
    yield
    print(f"report: {what}: {time.monotonic() - started:.1f} s", flush=True)


def main():
    # --full: the heavy studies too (the fit_loop studies); the default report takes minutes.
    full = "--full" in sys.argv[1:]
    OUT.mkdir(parents=True, exist_ok=True)
    with stage("the ISA suite through fmpy (5 models x 16 cases, FMI 2.0 Co-Simulation)"):
        traces = simulate_all()
        write_csv(traces)
        table = pass_table(traces)
    with stage("the ISA figures"):
        tests = list(suite.TESTS) + ["reversal"]
        time_pngs = [time_figure(traces, test) for test in tests]
        phase_pngs = [phase_figure(traces, test) for test in tests]
    with stage("the closed loop"):
        loop_rows = closed_loop.results()
        closed_loop.figure(loop_rows, OUT / "closed_loop.png")
    with stage("FMI 3.0 and Model Exchange (the same suite)"):
        fmi3 = fmi3_section(table)
    with stage("the fits from data"):
        fits = fit_report.section(OUT, full=full)
    with stage("the labelled dataset (stictionvalve sweep)"):
        dataset = dataset_report.section(OUT, ROOT / "target" / "dataset" / "report-sweep")
    with stage("detect: the example record and the benchmark of detectors"):
        detection = "\n\n".join((detect_example.section(OUT), detect_benchmark.section(OUT),
                                   detuned_benchmark.section(),
                                   quantify_benchmark.section(OUT)))
    with stage("the pages"):
        write_pages(table, time_pngs, phase_pngs, closed_loop.markdown(loop_rows), fmi3, fits,
                    dataset, detection)
    print(compact_markdown_table(table))


if __name__ == "__main__":
    main()
