"""`stictionvalve fit FILE --op OP --mv MV`: the estimate printed with its loss and the contour
map written, from CSV and from Parquet; a record that cannot tell fs gets a message and exit
status 2, not a number."""

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from isa import loops, reference, suite

CLI = Path(sys.executable).with_name("stictionvalve")


def run(*args):
    return subprocess.run([str(CLI), *map(str, args)], capture_output=True, text=True)


@pytest.fixture
def record(tmp_path):
    _, op = suite.TESTS["rampPause"]()
    valve = suite.VALVE_BY_NAME["nominal"]
    mv = np.array(reference.MODELS[1](op, valve.fs, valve.fd))
    mv += np.random.default_rng(2).normal(0, 0.1, len(mv))
    return pd.DataFrame({"controller": op, "stem": mv}), valve


@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_fit_prints_the_estimate_and_draws_the_map(tmp_path, record, suffix):
    table, valve = record
    path = tmp_path / f"loop{suffix}"
    table.to_csv(path, index=False) if suffix == ".csv" else table.to_parquet(path)
    result = run("fit", path, "--op", "controller", "--mv", "stem")
    assert result.returncode == 0, result.stderr
    found = re.search(r"fs = ([\d.]+) %, fd = ([\d.]+) %", result.stdout)
    assert found, result.stdout
    assert abs(float(found[1]) - valve.fs) <= 0.1 and abs(float(found[2]) - valve.fd) <= 0.1
    assert "loss = " in result.stdout
    assert path.with_suffix(".loss.png").stat().st_size > 10_000


def test_fit_all_models_names_those_the_record_cannot_tell_apart(tmp_path, record):
    table, _ = record
    path = tmp_path / "loop.csv"
    table.to_csv(path, index=False)
    result = run("fit", path, "--op", "controller", "--mv", "stem", "--model", "all",
                 "--plot", tmp_path / "map.png")
    assert result.returncode == 0, result.stderr
    assert all(model in result.stdout for model in suite.MODELS.values())
    assert "cannot tell" in result.stdout and (tmp_path / "map.png").exists()


@pytest.mark.parametrize("op,mv,message", [
    (np.full(200, 40.0), np.full(200, 40.0), "OP never moves"),
    (np.linspace(40, 40.5, 200), np.full(200, 40.0), "no break-away"),
    (np.linspace(0, 100, 4), np.linspace(0, 100, 4), "too short"),
])
def test_a_record_that_cannot_tell_fs_is_refused(tmp_path, op, mv, message):
    path = tmp_path / "bad.csv"
    pd.DataFrame({"op": op, "mv": mv}).to_csv(path, index=False)
    result = run("fit", path, "--op", "op", "--mv", "mv")
    assert result.returncode == 2 and message in result.stderr, result.stderr
    assert result.stdout == ""


def test_fit_says_when_the_record_does_not_pin_fs_down(tmp_path):
    _, op = suite.TESTS["baseline"]()
    valve = suite.VALVE_BY_NAME["nominal"]
    mv = np.array(reference.MODELS[1](op, valve.fs, valve.fd))
    mv += np.random.default_rng(5).normal(0, 0.1, len(mv))
    path = tmp_path / "few.csv"
    pd.DataFrame({"op": op, "mv": mv}).to_csv(path, index=False)
    result = run("fit", path, "--op", "op", "--mv", "mv")
    assert result.returncode == 0 and "does not pin fs down" in result.stdout, result.stdout


def test_a_missing_column_is_named(tmp_path, record):
    table, _ = record
    path = tmp_path / "loop.csv"
    table.to_csv(path, index=False)
    result = run("fit", path, "--op", "OP", "--mv", "stem")
    assert result.returncode == 2 and "no column 'OP'" in result.stderr


def test_fit_a_closed_loop_from_op_and_pv(tmp_path):
    rng = np.random.default_rng(4)
    loop = loops.draw(rng)
    op, pv = loops.simulate(loop, rng)
    path = tmp_path / "loop.parquet"
    pd.DataFrame({"OP": op, "PV": pv}).to_parquet(path)
    result = run("fit", path, "--op", "OP", "--pv", "PV", "--ts", "1")
    assert result.returncode == 0, result.stderr
    found = re.search(r"S = ([\d.]+) %, J = ([\d.]+) %", result.stdout)
    assert found and abs(float(found[1]) - loop.s) / loop.s < 0.1, result.stdout
    assert "dead time" in result.stdout and path.with_suffix(".loss.png").exists()
    assert "noise: moving-average term" in result.stdout


def test_fit_an_integrating_loop_when_told_so(tmp_path):
    rng = np.random.default_rng(5)
    loop = loops.draw(rng)
    op, pv = loops.simulate(loop, rng, integrating=True)
    path = tmp_path / "level.csv"
    pd.DataFrame({"OP": op, "PV": pv}).to_csv(path, index=False)
    result = run("fit", path, "--op", "OP", "--pv", "PV", "--ts", "1", "--process",
                 "integrating", "--plot", tmp_path / "map.png")
    assert result.returncode == 0, result.stderr
    found = re.search(r"process: integrating, ([\d.]+) PV/s per % of MV", result.stdout)
    assert found and abs(float(found[1]) - loop.gain / loop.time_constant) < 0.02, result.stdout
    found = re.search(r"S = ([\d.]+) %", result.stdout)
    assert abs(float(found[1]) - loop.s) / loop.s < 0.05, result.stdout
