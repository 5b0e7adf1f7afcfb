"""`stictionvalve detect FILE ...` (SPEC section 9): a verdict and exit 0 on a historian-like
export (time stamps, compression), JSON on request, a figure that cannot be written said on one
line without changing the verdict; exit 2 and one line, never a traceback, for a battery of
unusable files; and `--help` of every command works."""

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from test_detect import plain_loop

CLI = Path(sys.executable).with_name("stictionvalve")


def run(*args):
    return subprocess.run([str(CLI), *map(str, args)], capture_output=True, text=True)


@pytest.fixture(scope="module")
def export(tmp_path_factory):
    """A sticky loop at 1 s, exported as a historian would: stamps, OP held (compressed)."""
    op, pv = plain_loop(fs=3.0, fd=1.5)
    held = op.copy()
    held[1::2] = held[:-1:2]
    stamps = pd.Timestamp("2026-03-01 06:00") + pd.to_timedelta(np.arange(len(op)), unit="s")
    path = tmp_path_factory.mktemp("detect") / "fic101.csv"
    pd.DataFrame({"timestamp": stamps, "FIC101.OP": held, "FIC101.PV": pv,
                  "FIC101.SP": 75.0}).to_csv(path, index=False)
    return path


ARGS = ("--op", "FIC101.OP", "--pv", "FIC101.PV")


def test_detect_prints_the_verdict_every_method_and_the_data_findings(export, tmp_path):
    figure = tmp_path / "fic101.png"
    result = run("detect", export, *ARGS, "--sp", "FIC101.SP", "--time", "timestamp",
                 "--plot", figure)
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert lines[0].startswith("verdict: sticky"), result.stdout
    for name in ("horch_ccf", "horch_derivative_1", "bicoherence", "curve_fitting",
                 "apparent_stiction"):
        assert any(line.strip().startswith(name) for line in lines), name
    assert any("historian compression" in line for line in lines)
    assert "at 1 s" in result.stdout  # the time column's step, not a default
    assert figure.stat().st_size > 10_000


def test_detect_json_is_the_detection(export):
    result = run("detect", export, *ARGS, "--ts", "1", "--json")
    assert result.returncode == 0, result.stderr
    found = json.loads(result.stdout)
    assert found["stiction"] is True and 0 <= found["score"] <= 1
    assert found["S"] > 0 and found["J"] >= 0
    assert found["S_range"][0] <= found["S"] <= found["S_range"][1]
    assert found["J_range"][0] <= found["J"] <= found["J_range"][1]


def test_a_figure_that_cannot_be_written_leaves_the_verdict(export, tmp_path):
    result = run("detect", export, *ARGS, "--ts", "1", "--plot",
                 tmp_path / "no" / "such" / "folder" / "x.png")
    assert result.returncode == 0
    assert result.stdout.startswith("verdict:")
    assert len(result.stderr.strip().splitlines()) == 1 and "was not written" in result.stderr
    assert "Traceback" not in result.stderr


def _files(folder):
    op, pv = plain_loop(fs=3.0, fd=1.5, samples=800)
    good = pd.DataFrame({"t": np.arange(len(op)) * 1.0, "op": op, "pv": pv})
    cases = {}
    cases["folder"] = folder / "a_folder"
    cases["folder"].mkdir()
    cases["empty"] = folder / "empty.csv"
    cases["empty"].write_text("")
    cases["header only"] = folder / "header.csv"
    cases["header only"].write_text("t,op,pv\n")
    text = good.astype(object)
    text.loc[123, "pv"] = "abc"
    cases["text cell"] = folder / "text.csv"
    text.to_csv(cases["text cell"], index=False)
    cases["text column"] = folder / "text_column.csv"
    good.assign(pv="FIC101.PV").to_csv(cases["text column"], index=False)
    cases["bool column"] = folder / "bool.parquet"
    good.assign(op=good.op > 50).to_parquet(cases["bool column"])
    cases["duplicated column"] = folder / "duplicated.csv"
    cases["duplicated column"].write_text("t,op,op,pv\n" + "\n".join(
        f"{k},{a},{a},{b}" for k, (a, b) in enumerate(zip(op, pv))))
    cases["text named parquet"] = folder / "text.parquet"
    cases["text named parquet"].write_text("t,op,pv\n1,2,3\n")
    cases["text named xlsx"] = folder / "text.xlsx"
    cases["text named xlsx"].write_text("t,op,pv\n1,2,3\n")
    backwards = good.copy()
    backwards.loc[200, "t"] = 10.0
    cases["backwards time"] = folder / "backwards.csv"
    backwards.to_csv(cases["backwards time"], index=False)
    cases["short"] = folder / "short.csv"
    good.head(30).to_csv(cases["short"], index=False)
    cases["missing"] = folder / "missing.csv"
    return cases


EXPECTED = {
    "folder": "is a folder", "empty": "empty", "header only": "no rows",
    "text cell": "row 125 of the file: 'abc' is not a number",
    "text column": "row 2 of the file: 'FIC101.PV' is not a number",
    "bool column": "true/false", "duplicated column": "more than once",
    "text named parquet": "not a readable Parquet file",
    "text named xlsx": "not a readable Excel file",
    "backwards time": "time goes backwards at sample 200", "short": "at least 100",
    "missing": "no such file",
}


@pytest.mark.parametrize("command", ["detect", "fit"])
@pytest.mark.parametrize("case", sorted(EXPECTED))
def test_unusable_files_get_exit_2_and_one_line_naming_the_file(tmp_path, case, command):
    path = _files(tmp_path)[case]
    # detect reads a lone text cell as a historian's status, a gap (tested below), unless
    # gaps are refused.
    refuse = ["--gaps", "refuse"] if command == "detect" and case == "text cell" else []
    result = run(command, path, "--op", "op", "--pv", "pv", "--time", "t", *refuse)
    assert result.returncode == 2, (result.stdout, result.stderr)
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert "Traceback" not in result.stderr
    assert EXPECTED[case] in lines[0], lines[0]
    if case not in ("backwards time", "short"):
        assert path.name in lines[0]


def _historian_export(path, separator, decimal, stamp_format, start, sep_line=False,
                      names=("Time", "OP", "PV"), units=(), encoding="utf-8"):
    """A sticky loop at 1 s written as a historian of some locale exports it, across midnight,
    with status texts among the numbers: (path, op, pv) with the texts' samples NaN. `units`
    are lines written under the header, `encoding` the file's."""
    op, pv = plain_loop(fs=3.0, fd=1.5, samples=1200)
    stamps = pd.Timestamp(start) + pd.to_timedelta(np.arange(len(op)), unit="s")
    # The arrays as the file holds them, to four decimals.
    op, pv = (np.array([float(f"{v:.4f}") for v in signal]) for signal in (op, pv))
    cells = [[f"{v:.4f}".replace(".", decimal) for v in signal] for signal in (op, pv)]
    for signal, cell, row, text in ((op, cells[0], 100, "I/O Timeout"),
                                    (pv, cells[1], 300, "Bad Input"),
                                    (pv, cells[1], 301, "Bad Input")):
        cell[row], signal[row] = text, np.nan
    lines = ([f"sep={separator}"] if sep_line else []) + [separator.join(names), *units]
    lines += [separator.join((f"{t:{stamp_format}}", a, b))
              for t, a, b in zip(stamps, *cells)]
    path.write_text("\n".join(lines) + "\n", encoding=encoding)
    return path, op, pv


@pytest.mark.parametrize("separator,decimal,stamp_format,start,sep_line", [
    # A German export, Excel's "sep=;" line first; 05.12 to 06.12 read month-first would be 12
    # May to 12 June.
    (";", ",", "%d.%m.%Y %H:%M:%S", "2026-12-05 23:55", True),
    ("\t", ".", "%Y-%m-%d %H:%M:%S", "2026-12-05 23:55", False),
    # Day-first with slashes: 13/12 is no month-first date.
    (",", ".", "%d/%m/%Y %H:%M:%S", "2026-12-13 23:55", False),
])
def test_a_historian_export_is_read_as_its_locale_wrote_it(tmp_path, separator, decimal,
                                                           stamp_format, start, sep_line):
    from stictionvalve import detect

    path, op, pv = _historian_export(tmp_path / "export.csv", separator, decimal, stamp_format,
                                     start, sep_line)
    result = run("detect", path, "--op", "OP", "--pv", "PV", "--time", "Time", "--json")
    assert result.returncode == 0, result.stderr
    found = json.loads(result.stdout)
    # The numbers, the stamps (1 s apart over midnight: a month-first reading of 13.12 and
    # 14.12 would refuse them or jump) and the gaps are read as written: the command's answer is
    # the function's on the arrays.
    expected = detect(op, pv, 1.0)
    assert found["ts"] == 1.0 and found["score"] == pytest.approx(expected.score, abs=1e-12)
    assert found["S"] == pytest.approx(expected.S, abs=1e-12)
    notes = [q["note"] for q in found["quality"]]
    first_row = 2 + sep_line  # the file's line of sample 0: after the header (and sep line)
    assert any("'I/O Timeout' x1 (first at row " + str(100 + first_row) in n for n in notes)
    assert any("'Bad Input' x2 (first at row " + str(300 + first_row) in n for n in notes)
    assert not any(q["kind"] in ("irregular_stamps", "repeated_stamps")
                   for q in found["quality"]), notes
    refused = run("detect", path, "--op", "OP", "--pv", "PV", "--time", "Time",
                  "--gaps", "refuse")
    assert refused.returncode == 2
    assert (f"column 'OP' (OP), row {100 + first_row} of the file: 'I/O Timeout' is not a "
            "number") in refused.stderr


@pytest.mark.parametrize("separator,decimal", [(",", "."), (";", ",")])
def test_numbers_with_their_thousands_grouped_are_read_as_written(tmp_path, separator, decimal):
    """A spreadsheet's CSV keeps the screen's format: "8,625.61" (quoted where commas separate)
    or "8.625,61" in a decimal-comma file, in the time column too; refused by row before."""
    from stictionvalve import detect

    op, pv = plain_loop(fs=3.0, fd=1.5, samples=1700)  # 1200 samples after the start-up
    flow = np.array([float(f"{100 * v:.2f}") for v in pv])  # about 7,500 kg/h

    def written(value, places):
        text = f"{value:,.{places}f}"
        if decimal == ",":
            text = text.replace(",", "_").replace(".", ",").replace("_", ".")
        return f'"{text}"' if separator == "," and ("," in text) else text

    op = np.array([float(f"{v:.2f}") for v in op])
    lines = [separator.join(("Time", "OP", "Flow"))]
    lines += [separator.join((written(k, 0), written(a, 2), written(b, 2)))
              for k, (a, b) in enumerate(zip(op, flow))]
    lines[501] = separator.join((written(500, 0), written(op[500], 2), "Bad Input"))
    flow[500] = np.nan
    path = tmp_path / "flow.csv"
    path.write_text("\n".join(lines) + "\n")
    group = "," if decimal == "." else "."
    assert all(written(v, places).strip('"')[1] == group
               for v, places in ((len(op) - 1, 0), (flow[0], 2), (flow[-1], 2)))
    result = run("detect", path, "--op", "OP", "--pv", "Flow", "--time", "Time", "--json")
    assert result.returncode == 0, result.stderr
    found = json.loads(result.stdout)
    expected = detect(op, flow, 1.0)
    assert found["ts"] == 1.0 and found["score"] == pytest.approx(expected.score, abs=1e-12)
    notes = [q["note"] for q in found["quality"]]
    assert any("'Bad Input' x1 (first at row 502" in n for n in notes), notes


def test_a_number_in_text_is_read_in_the_files_decimal_mark():
    from stictionvalve.table import number_in_text

    assert number_in_text(" 8,625.61", ".") == 8625.61
    assert number_in_text("-1,234,567", ".") == -1234567.0
    assert number_in_text("8.625,61", ",") == 8625.61
    assert number_in_text("8,625", ".") == 8625.0
    # Where the decimal mark is a comma, 8,625 is eight and a bit, not eight thousand.
    assert number_in_text("8,625", ",") == 8.625
    for text in ("0,500", "12,34.5", "1,2345", "8.625,61", "1_000", "I/O Timeout"):
        assert number_in_text(text, ".") is None, text
    assert number_in_text("8,625.61", ",") is None
    assert number_in_text("nan", ".") is None and number_in_text("-inf", ".") == -math.inf


@pytest.mark.parametrize("encoding,separator,decimal,names,units", [
    # A German Windows desk: Windows-1252 (the PV's name and its unit are no UTF-8), a units
    # line and a description line under the header.
    ("cp1252", ";", ",", ("Zeit", "OP", "Durchflu\u00df"),
     ("s;%;\u00b0C", "Zeit;Stellgr\u00f6\u00dfe;Fluss")),
    # Excel's "Unicode text": UTF-16 with its byte-order mark, tabs.
    ("utf-16", "\t", ".", ("Time", "OP", "Durchflu\u00df"), ()),
    # A header and cells written with a space after each comma.
    ("utf-8", ", ", ".", ("Time", "OP", "PV"), ("s, %, m3/h",)),
    # A description line of words that pandas alone reads as dates ("May", "now").
    ("utf-8", ",", ".", ("Time", "OP", "PV"), ("now,May,Flow",)),
])
def test_an_export_in_its_desks_encoding_with_units_under_the_header(tmp_path, encoding,
                                                                     separator, decimal,
                                                                     names, units):
    from stictionvalve import detect

    path, op, pv = _historian_export(tmp_path / "export.csv", separator, decimal,
                                     "%Y-%m-%d %H:%M:%S", "2026-12-05 23:55", names=names,
                                     units=units, encoding=encoding)
    result = run("detect", path, "--op", "OP", "--pv", names[2], "--time", names[0], "--json")
    assert result.returncode == 0, result.stderr
    found = json.loads(result.stdout)
    expected = detect(op, pv, 1.0)
    assert found["ts"] == 1.0 and found["score"] == pytest.approx(expected.score, abs=1e-12)
    notes = [q["note"] for q in found["quality"]]
    # File rows are counted past the lines under the header.
    first_row = 2 + len(units)
    assert any("'I/O Timeout' x1 (first at row " + str(100 + first_row) in n for n in notes)
    skipped = [n for n in notes if "under the header" in n]
    if units:
        rows = ", ".join(str(2 + k) for k in range(len(units)))
        assert len(skipped) == 1 and f"{rows} of the file hold" in skipped[0], notes
        assert all(repr(text.strip()) in skipped[0]
                   for line in units for text in line.split(separator.strip())), skipped
    else:
        assert not skipped, notes
    if units:
        fitted = run("fit", path, "--op", "OP", "--pv", names[2], "--time", names[0],
                     "--plot", tmp_path / "map.png")
        # fit refuses the status texts by row, counted past the lines under the header, and
        # says the lines it skipped.
        assert fitted.returncode == 2
        assert "under the header" in fitted.stderr
        assert f"row {100 + first_row} of the file: 'I/O Timeout'" in fitted.stderr


@pytest.mark.parametrize("form,stamp,note", [
    # Excel's serial days as a "General" cell shows them, five decimals: 0.86 s of resolution.
    ("serial days", lambda k: f"{46361.25 + k / 86400:.5f}", "Excel's serial days"),
    ("epoch milliseconds", lambda k: f"{1796025600000 + 1000 * k}", "milliseconds since 1970"),
    ("seconds", lambda k: f"{k}", None),
])
def test_a_time_column_of_days_or_milliseconds_is_read_as_seconds(tmp_path, form, stamp, note):
    from stictionvalve import detect

    op, pv = plain_loop(fs=3.0, fd=1.5)
    path = tmp_path / "record.csv"
    path.write_text("t,OP,PV\n" + "".join(f"{stamp(k)},{float(a)!r},{float(b)!r}\n"
                                          for k, (a, b) in enumerate(zip(op, pv))))
    result = run("detect", path, "--op", "OP", "--pv", "PV", "--time", "t", "--json")
    assert result.returncode == 0, result.stderr
    found = json.loads(result.stdout)
    # 1 s a step, read as evenly spaced (the days' rounding undone): the function's answer.
    assert found["ts"] == 1.0, form
    assert found["score"] == pytest.approx(detect(op, pv, 1.0).score, abs=1e-12)
    kinds = {q["kind"]: q["note"] for q in found["quality"]}
    assert "irregular_stamps" not in kinds, kinds
    if note:
        assert note in kinds["time_unit"] and "1 s a step" in kinds["time_unit"], kinds
    else:
        assert "time_unit" not in kinds, kinds


def test_an_excel_export_is_read_from_its_first_sheet(tmp_path):
    from stictionvalve import detect

    op, pv = plain_loop(fs=3.0, fd=1.5, samples=1200)
    stamps = pd.Timestamp("2026-12-05 23:55") + pd.to_timedelta(np.arange(len(op)), unit="s")
    cells = pd.Series(pv, dtype=object)
    cells[300] = "Bad Input"
    # A units line under the header, as DataLink sheets often hold.
    columns = {"Time": ["s", *stamps], "OP": ["%", *op], "PV": ["m3/h", *cells]}
    path = tmp_path / "datalink.xlsx"
    with pd.ExcelWriter(path, engine="openpyxl") as book:
        pd.DataFrame(columns).to_excel(book, index=False)
        pd.DataFrame({"notes": ["a second sheet is not read"]}).to_excel(
            book, sheet_name="notes", index=False)
    result = run("detect", path, "--op", "OP", "--pv", "PV", "--time", "Time", "--json")
    assert result.returncode == 0, result.stderr
    found = json.loads(result.stdout)
    pv = pv.copy()
    pv[300] = np.nan
    assert found["ts"] == 1.0
    assert found["score"] == pytest.approx(detect(op, pv, 1.0).score, abs=1e-12)
    notes = [q["note"] for q in found["quality"]]
    assert any("'Bad Input' x1 (first at row 303)" in n for n in notes), notes
    assert any("row 2 of the file holds text and no value ('s', '%', 'm3/h')" in n
               for n in notes), notes
    old = tmp_path / "old.xls"
    old.write_bytes(b"\xd0\xcf\x11\xe0")
    refused = run("detect", old, "--op", "OP", "--pv", "PV", "--ts", "1")
    assert refused.returncode == 2 and "save it as .xlsx or CSV" in refused.stderr


@pytest.mark.parametrize("offsets", [True, False])
def test_a_record_over_the_end_of_daylight_saving(tmp_path, offsets):
    # Central European local time: 02:59:59 +02:00 is followed by 02:00:00 +01:00 (01:00 UTC).
    op, pv = plain_loop(fs=3.0, fd=1.5, samples=1200)
    utc = pd.Timestamp("2026-10-25 00:50") + pd.to_timedelta(np.arange(len(op)), unit="s")
    summer = utc < pd.Timestamp("2026-10-25 01:00")
    local = [u + pd.Timedelta(hours=2 if s else 1) for u, s in zip(utc, summer)]
    stamps = [f"{t:%Y-%m-%d %H:%M:%S}" + (("+02:00" if s else "+01:00") if offsets else "")
              for t, s in zip(local, summer)]
    path = tmp_path / "dst.csv"
    pd.DataFrame({"t": stamps, "op": op, "pv": pv}).to_csv(path, index=False)
    result = run("detect", path, "--op", "op", "--pv", "pv", "--time", "t")
    if offsets:  # one clock: 1 s steps throughout
        assert result.returncode == 0, result.stderr
        assert "at 1 s" in result.stdout and "stamps" not in result.stdout, result.stdout
    else:
        assert result.returncode == 2
        assert f"time goes backwards at sample {int(summer.sum())}" in result.stderr
        assert "daylight saving" in result.stderr


@pytest.mark.parametrize("arguments,message", [
    (["--workers", "0"], "--workers 0: a LocalCluster needs at least one worker"),
    (["--seed", "-1"], "--seed"),
    (["--every", "0"], "--every"),
    (["--quantum", "-1"], "--quantum"),
    (["--out", "/sys/sweep"], "--out /sys/sweep: cannot make the folder"),
])
def test_bad_sweep_arguments_get_exit_2_and_one_line(tmp_path, arguments, message):
    base = {"--loops": "2", "--seed": "1", "--samples": "2000", "--out": str(tmp_path / "s")}
    base.update(zip(arguments[::2], arguments[1::2]))
    result = run("sweep", *[w for pair in base.items() for w in pair], "--quiet")
    assert result.returncode == 2, (result.stdout, result.stderr)
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], result.stderr
    assert not (tmp_path / "s").exists() or arguments[0] == "--out"


@pytest.mark.parametrize("command", ["detect", "fit"])
def test_a_read_only_plot_path_keeps_the_result_and_says_so_in_one_line(export, command):
    # /sys refuses new files even to root, where a chmod'ed folder would not.
    result = run(command, export, *ARGS, "--ts", "1", "--plot", "/sys/figure.png")
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip()
    assert len(result.stderr.strip().splitlines()) == 1 and "/sys/figure.png" in result.stderr
    assert "Traceback" not in result.stderr


def test_a_missing_column_is_named_with_the_columns_there(export):
    result = run("detect", export, "--op", "OP", "--pv", "FIC101.PV", "--ts", "10")
    assert result.returncode == 2
    assert "no column 'OP'" in result.stderr and "FIC101.OP" in result.stderr
    # A name that differs in case alone is offered; so is a close one.
    result = run("detect", export, "--op", "fic101.op", "--pv", "FIC101.PV", "--ts", "10")
    assert "no column 'fic101.op' for OP; did you mean 'FIC101.OP'?" in result.stderr
    result = run("detect", export, "--op", "FIC101.OP", "--pv", "FIC101.PV", "--time", "timstamp")
    assert "no time column 'timstamp'; did you mean 'timestamp'?" in result.stderr


def test_a_missing_column_of_an_export_of_many_tags_lists_twenty(tmp_path):
    path = tmp_path / "tags.csv"
    pd.DataFrame({f"TAG{k:03d}.PV": [1.0, 2.0] for k in range(150)}).to_csv(path, index=False)
    result = run("detect", path, "--op", "OP", "--pv", "TAG000.PV", "--ts", "1")
    assert result.returncode == 2 and len(result.stderr.strip().splitlines()) == 1
    assert "TAG019.PV and 130 more)" in result.stderr and "TAG020.PV" not in result.stderr


@pytest.mark.parametrize("command", [[], ["fit"], ["sweep"], ["detect"]])
def test_help_of_every_command_works(command):
    result = run(*command, "--help")
    assert result.returncode == 0, result.stderr
    assert result.stdout.startswith("usage: stictionvalve")


ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def example_run(tmp_path_factory):
    """(command, printed) of python/detect_example.py, run once."""
    sys.path.insert(0, str(ROOT / "python"))
    try:
        import detect_example
    finally:
        sys.path.pop(0)
    return detect_example.run(tmp_path_factory.mktemp("example"))


@pytest.mark.parametrize("page", ["README.md", "docs/python.md"])
def test_the_pages_show_what_the_example_prints_today(page, example_run):
    # The pages quote the example's run: a change to detect that moves a figure must move the
    # pages too (the Hammerstein line once stayed 1.6 % stale).
    command, printed = example_run
    assert f"$ {command}\n{printed}" in (ROOT / page).read_text()
