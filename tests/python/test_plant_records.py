"""Synthetic plant records (issue 22, item 4): `stictionvalve.dataset.plant` and the sweep's
plant artefacts. Each artefact is checked on the record by its own definition (a dead band's
stored values, a quantum's multiples, the historian's sample period, an outside load's
period), the sweep without artefacts writes the settings file it always did, and bad sweep
arguments are refused with one line."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from stictionvalve.dataset import Settings, partition, read
from stictionvalve.dataset.plant import (Artefacts, dead_band, external_load, gain_margin,
                                         plant_record)
from stictionvalve.dataset.distribution import draw

CLI = Path(sys.executable).with_name("stictionvalve")


def test_dead_band_compression_stores_a_value_only_past_the_band():
    values = np.array([0.0, 0.4, 0.9, 1.2, 1.1, 0.1, -0.2])
    assert dead_band(values, 1.0).tolist() == [0.0, 0.0, 0.0, 1.2, 1.2, 0.1, 0.1]


def test_each_artefact_shows_in_the_record():
    slow = plant_record(3, 1, 300, Artefacts(every=10))
    assert np.all(np.diff(slow.time) == 10.0) and slow.ts == 10.0
    assert np.array_equal(slow.pv, slow.pv_true)
    quantised = plant_record(3, 1, 300, Artefacts(quantum=0.5))
    assert np.allclose(quantised.pv / 0.5, np.round(quantised.pv / 0.5))
    compressed = plant_record(3, 1, 300, Artefacts(compression=0.3))
    assert np.mean(compressed.pv[1:] == compressed.pv[:-1]) > 0.3
    dead = plant_record(3, 1, 300, Artefacts(fault="dead"))
    assert np.all(dead.pv == 3.5e-44)
    frozen = plant_record(3, 1, 300, Artefacts(fault="frozen"))
    assert np.all(frozen.pv[150:] == frozen.pv[150])
    cascade = plant_record(3, 1, 300, Artefacts(cascade=True))
    assert np.mean(cascade.sp[1:] != cascade.sp[:-1]) > 0.9


def test_an_outside_oscillation_sets_the_period_of_a_linear_loop():
    record = plant_record(4, 2, 2000, Artefacts(external=(5.0, 100.0)), stiction=False)
    assert record.spec.S == 0 and record.spec.J == 0
    spectrum = np.abs(np.fft.rfft(record.pv - record.pv.mean()))
    peak = np.fft.rfftfreq(len(record.pv))[np.argmax(spectrum[1:]) + 1]
    assert 1 / peak == pytest.approx(100.0, rel=0.05)


def test_an_outside_load_has_the_shape_it_is_named_for():
    period, amplitude = 40.0, 3.0
    sine = external_load(amplitude, period, 0.0, "sine", 400)
    assert np.allclose(sine, 3.0 * np.sin(2 * np.pi * np.arange(400) / 40.0))
    # The triangle: from -3 at t = 30 to +3 at t = 50, a straight line of slope 4 A / period.
    triangle = external_load(amplitude, period, 0.0, "triangle", 400)
    assert triangle[30] == pytest.approx(-3.0) and triangle[50] == pytest.approx(3.0)
    assert np.allclose(np.diff(triangle[30:51]), 4 * 3.0 / 40.0)
    # The square wave through a lag of 4 s: at its level from the start (it ran before the
    # record), turned at t = 20 and then within 2 A e^-(t - 20) / 4 of -A.
    square = external_load(amplitude, period, 0.1, "square", 400)
    turn = (np.pi - 0.1) * 40.0 / (2 * np.pi)  # 19.4 s
    assert square[0] == pytest.approx(3.0)
    later = np.arange(int(turn) + 1, int(turn) + 20)
    assert np.all(np.abs(square[later] + 3.0) <= 6.0 * np.exp(-(later - turn) / 4.0) + 1e-12)
    assert np.all(np.abs(square) <= 3.0 + 1e-12)
    with pytest.raises(ValueError, match="not one of sine, triangle, square"):
        external_load(amplitude, period, 0.0, "saw", 10)


def test_the_gain_margin_is_where_the_loop_starts_to_ring():
    spec, drive = draw(5, 0, 10)
    while spec.process != "fopdt":
        spec, drive = draw(5, spec.loop + 1, 10)
    margin = gain_margin(spec)
    swings = []
    for factor in (0.5 * margin, 1.3 * margin):
        record = plant_record(5, spec.loop, 3000, Artefacts(sp_steps=False), stiction=False,
                              controller_gain=factor)
        swings.append(np.ptp(record.op[-500:]))
    assert swings[1] > 5 * swings[0]


def test_a_sweep_without_artefacts_keeps_its_settings_file(tmp_path):
    from stictionvalve.dataset.sweep import _settings_file

    _settings_file(tmp_path, Settings(loops=4, seed=1))
    keys = set(json.loads((tmp_path / "sweep.json").read_text()))
    assert keys == {"format", "package", "loops", "seed", "samples", "partition_size",
                    "engine", "fmu"}


def test_a_partition_with_artefacts_is_read_as_the_historian_read_it(tmp_path):
    settings = Settings(loops=2, seed=7, samples=300, partition_size=2, every=5, quantum=0.5)
    summary = partition.run(settings, tmp_path, 0)
    assert summary["failed"] == 0
    labels, traces = read(tmp_path)
    assert traces.groupby("loop").size().tolist() == [300, 300]
    assert set(np.diff(traces[traces.loop == 0].time)) == {5.0}
    assert np.allclose(traces.pv / 0.5, np.round(traces.pv / 0.5))
    assert labels.status.tolist() == ["ok", "ok"]


def test_a_sweeps_outside_load_takes_its_wave_and_says_it(tmp_path):
    from stictionvalve.dataset.sweep import _settings_file

    settings = Settings(loops=2, seed=7, samples=300, partition_size=2, external=4.0,
                        external_shape="square")
    assert settings.artefacts.external_shape == "square"
    _settings_file(tmp_path, settings)
    written = json.loads((tmp_path / "sweep.json").read_text())
    assert written["external"] == 4.0 and written["external_shape"] == "square"
    # The sine is the default, and a sweep of sines writes the sweep.json it always did.
    sine = tmp_path / "sine"
    sine.mkdir()
    _settings_file(sine, Settings(loops=2, seed=7, samples=300, external=4.0))
    assert "external_shape" not in json.loads((sine / "sweep.json").read_text())


@pytest.mark.parametrize("args,message", [
    (["--seed", "-1"], "--seed -1"),
    (["--workers", "0"], "--workers 0"),
    (["--every", "0"], "--every 0"),
    (["--compression", "-1"], "--compression -1"),
    (["--external-shape", "square"], "give its amplitude with --external"),
    (["--engine", "fmu", "--every", "10"], "native engine only"),
])
def test_bad_sweep_arguments_get_one_line_and_exit_2(tmp_path, args, message):
    base = {"--loops": "2", "--seed": "1", "--out": str(tmp_path / "out")}
    for flag, value in zip(args[::2], args[1::2]):
        base[flag] = value
    argv = [str(CLI), "sweep", "--quiet", *[x for pair in base.items() for x in pair]]
    if "--engine" in base:
        argv += ["--fmu", str(tmp_path / "none.fmu")]
    result = subprocess.run(argv, capture_output=True, text=True, timeout=120)
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], result.stderr
