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
                                         plant_record, tuned_for_lag)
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


def test_a_measurement_lag_filters_the_process_output_into_pv():
    # The loop's own valve positions through the process and then the lag, in plain Python
    # (the formulas of valve::closed_loop), give the recorded PV: the lag sits between the
    # process and the measurement, inside the loop.
    lag_s = 8.0
    record = plant_record(5, 3, 400, Artefacts(lag=lag_s), stiction=True)
    spec, drive = draw(5, 3, 400)
    pole, gain, offset = spec.difference_equation()
    lag = np.exp(-1.0 / lag_s)
    y = z = spec.pv0
    inputs, expected = [], []
    for k in range(400):
        expected.append(z + drive.noise[k])
        inputs.append(record.mv[k] + drive.load[k])
        delayed = inputs[k - spec.dead_time] if k >= spec.dead_time else spec.op0
        y = pole * y + gain * delayed + offset
        z = lag * z + (1 - lag) * y
    assert np.allclose(record.pv, expected, rtol=0, atol=1e-9)
    assert not np.allclose(record.pv, plant_record(5, 3, 400, stiction=True).pv)
    with pytest.raises(ValueError, match="lag"):
        plant_record(5, 3, 100, Artefacts(lag=-1.0))


def test_a_lagged_loop_is_tuned_by_simc_on_the_half_rules_model():
    from dataclasses import replace

    spec, _ = draw(5, 3, 10)
    first_order = replace(spec, process="fopdt", gain=2.0, time_constant=10.0, dead_time=2,
                          tc=4.0, pv0=2.0 * spec.op0)  # at rest
    # A lag of 4 s: dead time 2 + 2 = 4 s, time constant 10 + 2 = 12 s, tc 4 x 4 / 2 = 8 s;
    # kc = 12 / (2 (8 + 4)) = 0.5, Ti = min(12, 4 (8 + 4)) = 12 s.
    tuned = tuned_for_lag(first_order, 4.0)
    assert (tuned.tc, tuned.kc, tuned.ti) == pytest.approx((8.0, 0.5, 12.0))
    # Behind an integrator (k' 0.01) all of the lag is dead time: 2 + 4 = 6 s, tc 12 s;
    # kc = 1 / (0.01 (12 + 6)), Ti = 4 (12 + 6) = 72 s.
    level = tuned_for_lag(replace(first_order, process="integrating", gain=0.01), 4.0)
    assert (level.tc, level.kc, level.ti) == pytest.approx((12.0, 1 / 0.18, 72.0))
    assert tuned_for_lag(first_order, 0.0) is first_order
    # The gain margin counts the lag: simulated with it (the Rust loop), a linear loop whose
    # PI gains are 0.9 times the margin's rings down after a set-point step, 1.1 times up.
    from stictionvalve._native import simulate_loop

    margin = gain_margin(tuned, 4.0)
    pole, gain, offset = tuned.difference_equation()
    n = 3000
    sp, zeros = np.full(n, tuned.pv0 + 0.01), np.zeros(n)
    for factor, grows in ((0.9, False), (1.1, True)):
        kc, ki = (factor * margin * g for g in tuned.controller())
        _, pv, _, _ = simulate_loop(sp, zeros, zeros, model="revised", fs=0.0, fd=0.0,
                                    pole=pole, gain=gain, offset=offset, delay=tuned.dead_time,
                                    kc=kc, ki=ki, op0=tuned.op0, y0=tuned.pv0,
                                    lag=np.exp(-1.0 / 4.0))
        swing = [np.ptp(pv[k:k + 200]) for k in (200, 1000)]
        assert (swing[1] > swing[0]) == grows, (factor, swing)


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
    assert "lag" not in json.loads((sine / "sweep.json").read_text())
    lagged = tmp_path / "lagged"
    lagged.mkdir()
    _settings_file(lagged, Settings(loops=2, seed=7, samples=300, lag=20.0))
    assert json.loads((lagged / "sweep.json").read_text())["lag"] == 20.0


@pytest.mark.parametrize("args,message", [
    (["--seed", "-1"], "--seed -1"),
    (["--workers", "0"], "--workers 0"),
    (["--every", "0"], "--every 0"),
    (["--compression", "-1"], "--compression -1"),
    (["--lag", "-5"], "--lag -5"),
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
