"""`stictionvalve detect FILE --op OP --pv PV [--sp SP] [--time COL | --ts TS]
[--op-range LO HI] [--process P] [--json] [--plot PNG]`: the verdict of `detect` on a
historian export, every method's figure, what was found in the data; with --plot the analysed
window against time and PV against OP with the fitted ellipse. Exit 0 with a verdict
(including "cannot tell"), 2 with one line for unusable input; a figure that cannot be written
is said on one line and does not change the verdict's exit status."""

import json
import math
import sys

from .. import PROCESSES
from ..table import lines_under_header_note, numbers_and_statuses, read_table, time_column
from .record import Finding


def add_parser(commands):
    parser = commands.add_parser(
        "detect", help="is this valve sticky? (a historian record of OP and PV)",
        description="Stiction in a plant record: the verdict of several published methods "
                    "and their combination (SPEC section 9).")
    parser.add_argument("file", help="CSV or Parquet file")
    parser.add_argument("--op", required=True, help="the OP column (controller output)")
    parser.add_argument("--pv", required=True, help="the PV column")
    parser.add_argument("--sp", help="the set-point column")
    timing = parser.add_mutually_exclusive_group(required=True)
    timing.add_argument("--time", help="the time column (seconds or time stamps)")
    timing.add_argument("--ts", type=float, help="the sample period, s")
    parser.add_argument("--op-range", nargs=2, type=float, metavar=("LO", "HI"),
                        help="OP's range when it is not 0-100 %%")
    parser.add_argument("--process", choices=PROCESSES,
                        help="the process type (default: read from the record)")
    parser.add_argument("--gaps", choices=["interpolate", "refuse"], default="interpolate",
                        help="missing samples (NaN): interpolated (default) or refused")
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    parser.add_argument("--plot", help="write the traces and the PV-OP plot to this PNG")
    return parser


def _number(value, unit=""):
    return "n/a" if value is None or not math.isfinite(value) else f"{value:.4g}{unit}"


def _span(pair):
    low, high = pair
    return f"{_number(low)}-{_number(high)}"


def status_finding(role, statuses):
    """The Finding of the text cells (text, count, first file row) a column's numbers held,
    read as gaps."""
    shown = ", ".join(f"{text!r} x{count} (first at row {row})" for text, count, row
                      in statuses[:4])
    more = f" and {len(statuses) - 4} more" if len(statuses) > 4 else ""
    cells = sum(count for _, count, _ in statuses)
    return Finding("status_text", f"{role} holds {cells} text cell{'s' if cells > 1 else ''} "
                   f"among its numbers ({shown}{more}): a historian's status, not a value, "
                   "read as a gap", float(cells))


def report_lines(found):
    verdict = {True: "sticky", False: "not sticky", None: "cannot tell"}[found.stiction]
    lines = [f"verdict: {verdict} (score {_number(found.score)}): {found.reason}"]
    if found.stiction:
        lines.append(f"S = {_number(found.S, ' %')} ({_span(found.S_range)}), "
                     f"J = {_number(found.J, ' %')} ({_span(found.J_range)}) (% of travel; "
                     "the ranges held the true S and J on about 9 in 10 development records)")
    if found.process:
        lines.append(f"process: {found.process}; cycle period {_number(found.period, ' s')}; "
                     f"samples {found.window[0]}-{found.window[1]} at {found.ts:g} s")
    for method in found.methods:
        said = {True: "stiction", False: "no stiction", None: "-"}[method.verdict]
        lines.append(f"  {method.name:22s} {said:12s} {_number(method.value):>8s}  "
                     f"({method.threshold}; {method.reference})")
    for finding in found.quality:
        lines.append(f"  data: {finding.note}")
    return lines


def run(args):
    from . import detect

    table = read_table(args.file)
    # With gaps interpolated, a historian's status text among the numbers is a gap, said; with
    # gaps refused, it is refused by row.
    columns = {role: numbers_and_statuses(table, args.file, name, role,
                                          statuses_as_gaps=args.gaps == "interpolate")
               for role, name in (("OP", args.op), ("PV", args.pv), ("SP", args.sp)) if name}
    op, pv = columns["OP"][0], columns["PV"][0]
    sp = columns["SP"][0] if "SP" in columns else None
    stamps, read = time_column(table, args.file, args.time) if args.time else (None, None)
    found = detect(op, pv, args.ts, time=stamps, sp=sp, process=args.process,
                   op_range=args.op_range, gaps=args.gaps)
    # What reading the file found comes first: the lines skipped, the time's unit, the texts.
    skipped = lines_under_header_note(table)
    from_file = [Finding("lines_under_header", skipped,
                         float(len(table.attrs["lines_under_header"])))] if skipped else []
    from_file += [Finding("time_unit", read, found.ts)] if read else []
    from_file += [status_finding(role, statuses)
                  for role, (_, statuses) in columns.items() if statuses]
    found.quality[:0] = from_file
    if args.json:
        print(json.dumps(found.as_dict(), indent=2))
    else:
        print("\n".join(report_lines(found)))
    if args.plot:
        try:
            from .figure import draw

            draw(found, args.plot)
            if not args.json:
                print(f"figure: {args.plot}")
        except Exception as error:  # a figure never ends the command: the verdict stands
            print(f"stictionvalve detect: the figure {args.plot} was not written: "
                  f"{str(error).splitlines()[0] if str(error) else type(error).__name__}",
                  file=sys.stderr)
    return 0
