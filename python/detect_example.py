"""The README's and the report's example of `stictionvalve detect`: a flow loop's two-hour
historian export (751 samples at 10 s, time stamps, OP compressed by the historian's dead band,
a sticky valve: S = 6 %, J = 3 %), written as target/report/fic101.csv and run through the
command, which prints its verdict and draws target/report/detect_example.png."""

from pathlib import Path
import subprocess
import sys

import pandas as pd
from stictionvalve.dataset.plant import Artefacts, plant_record

ROOT = Path(__file__).resolve().parents[1]
CLI = Path(sys.executable).with_name("stictionvalve")


def write_record(path):
    record = plant_record(7, 104, 751, Artefacts(every=10, compression=0.1, sp_steps=False),
                          friction=(6.0, 3.0))
    stamps = pd.Timestamp("2026-03-01 06:00") + pd.to_timedelta(record.time, unit="s")
    pd.DataFrame({"timestamp": stamps.strftime("%Y-%m-%d %H:%M:%S"), "FIC101.OP": record.op,
                  "FIC101.PV": record.pv, "FIC101.SP": record.sp}).to_csv(
        path, index=False, float_format="%.4f")
    return record


def run(out_dir):
    """(the command line, what it printed)."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    write_record(out_dir / "fic101.csv")
    args = ["detect", "fic101.csv", "--op", "FIC101.OP", "--pv", "FIC101.PV", "--sp",
            "FIC101.SP", "--time", "timestamp", "--plot", "detect_example.png"]
    result = subprocess.run([str(CLI), *args], capture_output=True, text=True, cwd=out_dir,
                            check=True)
    return "stictionvalve " + " ".join(args), result.stdout


def section(out_dir):
    command, output = run(out_dir)
    return "\n\n".join([
        "A flow loop's two-hour export (751 samples at 10 s, the historian's time stamps, "
        "OP compressed by a dead band; the valve sticks with S = 6 % and J = 3 %: "
        "`python/detect_example.py`) through the command:",
        "```\n$ " + command + "\n" + output.rstrip() + "\n```",
        "![detect example](detect_example.png)"])


if __name__ == "__main__":
    print(section(ROOT / "target" / "report"))
