"""`stictionvalve sweep` (issue 13): datasets of labelled sticky loops on dask.distributed.

The traces are checked against code that shares nothing with the Rust loop: the valve's MV
against the plain-Python models (`isa.reference`) fed the loop's own OP, and the controller's
and the process's equations recomputed here from the recorded signals. The labels are checked
against each loop's own trace by other means (the spectrum's peak, percentiles)."""

import math

import numpy as np
import pyarrow.parquet as pq
import pytest

from isa import reference
from stictionvalve import MODELS
from stictionvalve.dataset import Settings, distribution, labels, partition, read, run

REFERENCE = {name: reference.MODELS[code + 1] for code, name in enumerate(MODELS)}
SMALL = Settings(loops=24, seed=5, samples=1500, partition_size=4)


@pytest.fixture(scope="module")
def small_sweep(tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep")
    outcome = run(SMALL, out, workers=2, progress=False)
    return out, outcome


def files(directory):
    return {p.relative_to(directory): p.read_bytes()
            for p in sorted(directory.rglob("*.parquet"))}


def test_a_small_sweep_on_a_local_cluster_writes_every_loop_once(small_sweep):
    out, outcome = small_sweep
    assert (outcome.partitions, outcome.skipped, outcome.loops, outcome.failed) == (6, 0, 24, 0)
    label_table, traces = read(out)
    assert label_table["loop"].tolist() == list(range(24))
    assert (label_table["status"] == "ok").all()
    assert traces.groupby("loop").size().tolist() == [1500] * 24
    assert not traces.duplicated(["loop", "k"]).any()
    assert set(traces.columns) == {"loop", "k", "time", "sp", "pv", "op", "mv", "stuck"}


def test_the_same_seed_gives_the_same_bytes_and_another_seed_others(small_sweep, tmp_path):
    out, _ = small_sweep
    again = tmp_path / "again"
    run(SMALL, again, workers=1, progress=False)
    assert files(again) == files(out)
    other = tmp_path / "other"
    run(Settings(loops=4, seed=6, samples=1500, partition_size=4), other, progress=False)
    assert files(other)[partition.Path("labels/part-00000.parquet")] != files(out)[
        partition.Path("labels/part-00000.parquet")]


def reference_loop_errors(spec, drive, trace):
    """The largest differences between the recorded trace and the loop's equations evaluated
    here, with the reference valve fed the recorded OP."""
    op, pv, mv = trace["op"], trace["pv"], trace["mv"]
    expected_mv = REFERENCE[spec.model]([spec.op0] + list(op), spec.fs, spec.fd)[1:]
    ti_gain = spec.kc * distribution.TS / spec.ti
    integral, expected_op = spec.op0, []
    for k in range(len(op)):
        e = drive.sp[k] - pv[k]
        raw = spec.kc * e + integral
        if 0 < raw < 100:
            integral += ti_gain * e
        expected_op.append(min(max(raw, 0.0), 100.0))
    if spec.process == "integrating":
        a, b, c = 1.0, spec.gain, -spec.gain * spec.op0
    else:
        a = math.exp(-1.0 / spec.time_constant)
        b, c = spec.gain * (1 - a), 0.0
    u = np.concatenate([np.full(spec.dead_time, spec.op0), mv + drive.load])
    y = pv - drive.noise
    expected_y = a * y[:-1] + b * u[: len(y) - 1] + c
    return (np.max(np.abs(np.array(expected_mv) - mv)), np.max(np.abs(np.array(expected_op) - op)),
            np.max(np.abs(expected_y - y[1:])))


def test_traces_follow_the_loop_equations_with_the_reference_valves(small_sweep):
    out, _ = small_sweep
    label_table, traces = read(out)
    models = set()
    for index in range(SMALL.loops):
        spec, drive = distribution.draw(SMALL.seed, index, SMALL.samples)
        rows = traces[traces["loop"] == index]
        trace = {c: rows[c].to_numpy() for c in ("op", "pv", "mv")}
        np.testing.assert_array_equal(rows["sp"].to_numpy(), drive.sp)
        mv_error, op_error, pv_error = reference_loop_errors(spec, drive, trace)
        assert mv_error == 0.0, (index, spec.model)
        assert op_error < 1e-9 and pv_error < 1e-9, (index, op_error, pv_error)
        models.add(spec.model)
    assert models == set(MODELS)


def test_labels_match_each_loops_own_trace(tmp_path):
    out = tmp_path / "labelled"
    settings = Settings(loops=60, seed=11, samples=6000, partition_size=20)
    run(settings, out, workers=2, progress=False)
    label_table, traces = read(out)
    oscillating = 0
    for row in label_table.itertuples():
        spec, _ = distribution.draw(settings.seed, row.loop, settings.samples)
        assert row.S == pytest.approx(row.fs + row.fd) and row.J == pytest.approx(row.fs - row.fd)
        assert (row.S, row.J, row.model) == (spec.S, spec.J, spec.model)
        assert row.J_over_sigma_load == pytest.approx(row.J / row.sigma_load)
        pv = traces[traces["loop"] == row.loop]["pv"].to_numpy()[settings.samples // 2:]
        if not row.oscillates:
            assert math.isnan(row.period) and math.isnan(row.amplitude)
            continue
        oscillating += 1
        # The period: the spectrum's highest peak (a method apart from the autocorrelation's).
        spectrum = np.abs(np.fft.rfft(pv - pv.mean()))
        frequencies = np.fft.rfftfreq(len(pv), d=distribution.TS)
        peak = frequencies[1 + np.argmax(spectrum[1:])]
        assert row.period == pytest.approx(1 / peak, rel=0.2), row.loop
        half_range = (np.percentile(pv, 97.5) - np.percentile(pv, 2.5)) / 2
        assert 0.6 * half_range < row.amplitude < 1.6 * half_range, row.loop
    assert oscillating >= 5


def test_the_detector_on_known_signals():
    rng = np.random.default_rng(0)
    t = np.arange(4000.0)
    sine = 2.0 * np.sin(2 * np.pi * t / 150) + rng.normal(0, 0.3, t.size)
    found = labels.cycle(sine, 1.0)
    assert found.oscillates
    assert found.period == pytest.approx(150, rel=0.02)
    assert found.amplitude == pytest.approx(2.0, rel=0.25)
    # A square-ish stick-slip cycle, period 80 s, amplitude 1.
    square = np.sign(np.sin(2 * np.pi * t / 80)) + rng.normal(0, 0.1, t.size)
    assert labels.cycle(square, 1.0).period == pytest.approx(80, rel=0.02)
    # Slow AR(1) noise, white noise and a constant: no oscillation.
    slow = np.zeros(t.size)
    for k in range(1, t.size):
        slow[k] = 0.98 * slow[k - 1] + rng.normal()
    for signal in (slow, rng.normal(size=t.size), np.full(t.size, 3.0)):
        assert not labels.cycle(signal, 1.0).oscillates


def test_the_fmu_engine_writes_the_same_bytes_as_the_native_one(fmu, tmp_path):
    settings = Settings(loops=10, seed=21, samples=1200, partition_size=5)
    run(settings, tmp_path / "native", progress=False)
    through_fmu = Settings(**{**settings.__dict__, "engine": "fmu", "fmu": str(fmu)})
    run(through_fmu, tmp_path / "fmu", progress=False)
    assert files(tmp_path / "fmu") == files(tmp_path / "native")
    assert len(files(tmp_path / "fmu")) == 4


def test_a_loop_that_fails_is_recorded_with_its_reason(tmp_path, monkeypatch):
    real = partition.engines.simulate

    def failing(engine, spec, drive, fmu_path=None):
        if spec.loop == 2:
            raise ValueError("the loop diverged: PV is not finite at sample 17")
        return real(engine, spec, drive, fmu_path)

    monkeypatch.setattr(partition.engines, "simulate", failing)
    summary = partition.run(Settings(loops=4, seed=1, samples=500, partition_size=4), tmp_path, 0)
    assert summary["failed"] == 1
    table = pq.read_table(tmp_path / "labels").to_pandas()
    failed = table[table["loop"] == 2].iloc[0]
    assert failed["status"] == "failed"
    assert failed["reason"] == "ValueError: the loop diverged: PV is not finite at sample 17"
    assert failed["model"] in MODELS and math.isnan(failed["period"])
    traces = pq.read_table(tmp_path / "traces").to_pandas()
    assert sorted(traces["loop"].unique()) == [0, 1, 3]


def test_a_sweep_whose_fmu_cannot_load_records_every_loop_as_failed(tmp_path):
    broken = tmp_path / "broken.fmu"
    broken.write_bytes(b"PK\x05\x06" + bytes(18))  # an empty zip: no modelDescription.xml
    settings = Settings(loops=3, seed=1, samples=200, partition_size=2, engine="fmu",
                        fmu=str(broken))
    outcome = run(settings, tmp_path / "out", progress=False)
    assert (outcome.loops, outcome.failed) == (3, 3)
    label_table, traces = read(tmp_path / "out")
    assert all("modelDescription.xml" in r for r in label_table["reason"]), label_table["reason"]
    assert len(traces) == 0


def test_a_second_run_resumes_without_redoing_finished_partitions(small_sweep, tmp_path):
    out, _ = small_sweep
    copy = tmp_path / "resumed"
    copy.mkdir()
    for relative, data in files(out).items():
        (copy / relative).parent.mkdir(parents=True, exist_ok=True)
        (copy / relative).write_bytes(data)
    (copy / "sweep.json").write_bytes((out / "sweep.json").read_bytes())
    for folder in ("labels", "traces"):
        (copy / folder / partition.name(3)).unlink()
    (copy / "traces" / partition.name(5)).unlink()  # a partition killed between its two files
    before = {p: p.stat().st_mtime_ns for p in copy.rglob("*.parquet")}
    outcome = run(SMALL, copy, progress=False)
    assert (outcome.skipped, outcome.loops) == (4, 24)
    for path, mtime in before.items():
        if partition.name(5) not in path.name:
            assert path.stat().st_mtime_ns == mtime, path
    assert files(copy) == files(out)


def test_a_directory_of_another_sweep_is_refused(small_sweep):
    out, _ = small_sweep
    with pytest.raises(ValueError, match="holds another sweep .*seed: 5 there, 6 now"):
        run(Settings(loops=24, seed=6, samples=1500, partition_size=4), out, progress=False)


def test_the_command_shows_progress_and_refuses_bad_settings(tmp_path):
    import subprocess
    import sys
    from pathlib import Path

    command = Path(sys.executable).parent / "stictionvalve"
    done = subprocess.run([command, "sweep", "--loops", "6", "--seed", "2", "--samples", "300",
                           "--partition-size", "3", "--workers", "1", "--out", tmp_path / "cli"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert "2/2 partitions, 6 loops (0 failed)" in done.stderr
    assert "6 loops in 2 partitions (0 already written), 0 failed" in done.stdout
    for arguments, message in [(["--loops", "0"], "at least one loop"),
                               (["--loops", "2", "--samples", "10"], "at least 64 samples"),
                               (["--loops", "2", "--engine", "fmu", "--fmu", "nowhere.fmu"],
                                "needs the packaged FMU")]:
        refused = subprocess.run([command, "sweep", "--seed", "1", "--out", tmp_path / "bad",
                                  *arguments], capture_output=True, text=True, timeout=60)
        assert refused.returncode == 2 and message in refused.stderr, refused.stderr


def test_a_partition_whose_task_fails_is_reported_and_done_by_the_next_run(tmp_path, monkeypatch):
    from dask.distributed import Client, LocalCluster

    real = partition.run

    def full_disk(settings, directory, number):
        if number == 1:
            raise OSError(28, "No space left on device")
        return real(settings, directory, number)

    settings = Settings(loops=6, seed=4, samples=300, partition_size=2)
    # Threads in this process, so that the patched task is the one the workers run.
    with LocalCluster(n_workers=1, processes=False, dashboard_address=":0") as cluster, \
            Client(cluster) as client:
        monkeypatch.setattr(partition, "run", full_disk)
        outcome = run(settings, tmp_path, client=client, progress=False)
    assert outcome.unwritten == {1: "OSError: [Errno 28] No space left on device"}
    assert outcome.loops == 4
    monkeypatch.setattr(partition, "run", real)
    again = run(settings, tmp_path, progress=False)
    assert (again.skipped, again.loops, again.unwritten) == (2, 6, {})


def test_an_unreachable_scheduler_is_named(tmp_path):
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    with pytest.raises(ValueError, match=f"--scheduler tcp://127.0.0.1:{port}: no scheduler"):
        run(Settings(loops=1, seed=1, samples=100), tmp_path, scheduler=f"tcp://127.0.0.1:{port}",
            progress=False)
