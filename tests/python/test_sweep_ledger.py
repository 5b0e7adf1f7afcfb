"""The sweep folder as a transaction log (issue 25): a resume finds a truncated, emptied,
altered or half-deleted partition and redoes it to the same bytes; a second run into a folder
that a live run writes is refused and deletes nothing of it; a lock whose run is gone is taken
over."""

import json
import os
import socket
import subprocess
import sys

import pytest

from stictionvalve.dataset import Settings, ledger, partition, run

SETTINGS = Settings(loops=8, seed=3, samples=300, partition_size=2)


def files(directory):
    return {p.relative_to(directory): p.read_bytes()
            for p in sorted(directory.rglob("*.parquet"))}


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    out = tmp_path_factory.mktemp("ledger") / "reference"
    outcome = run(SETTINGS, out, workers=1, progress=False)
    assert outcome.redone == {} and outcome.loops == 8
    return out


def copy_of(reference, target):
    target.mkdir()
    for relative, data in files(reference).items():
        (target / relative).parent.mkdir(parents=True, exist_ok=True)
        (target / relative).write_bytes(data)
    for name in ("sweep.json", ledger.MANIFEST):
        (target / name).write_bytes((reference / name).read_bytes())
    return target


def test_the_manifest_records_every_partition(reference):
    entries = ledger.load(reference)
    assert sorted(entries) == [0, 1, 2, 3]
    assert entries[0]["labels"]["rows"] == 2 and entries[0]["traces"]["rows"] == 600
    assert not (reference / ledger.LOCK).exists()


@pytest.mark.parametrize("damage,reason", [
    ("truncate traces", "bytes"),
    ("empty labels", "bytes"),
    ("flip a byte", "sha256"),
    ("delete traces", "traces file is missing"),
])
def test_a_resume_redoes_a_damaged_partition_to_the_same_bytes(reference, tmp_path, damage,
                                                               reason):
    out = copy_of(reference, tmp_path / "copy")
    traces, labels = out / "traces" / partition.name(2), out / "labels" / partition.name(2)
    if damage == "truncate traces":
        traces.write_bytes(traces.read_bytes()[:1000])
    elif damage == "empty labels":
        labels.write_bytes(b"")
    elif damage == "flip a byte":
        data = bytearray(traces.read_bytes())
        data[len(data) // 2] ^= 0xFF
        traces.write_bytes(bytes(data))
    else:
        traces.unlink()
    outcome = run(SETTINGS, out, workers=1, progress=False)
    assert list(outcome.redone) == [2] and reason in outcome.redone[2], outcome.redone
    assert outcome.skipped == 3
    assert files(out) == files(reference)


def test_partitions_without_a_manifest_are_read_back_and_kept(reference, tmp_path):
    out = copy_of(reference, tmp_path / "older")
    (out / ledger.MANIFEST).unlink()  # a folder written before the manifest existed
    (out / "labels" / partition.name(1)).write_bytes(b"not parquet")
    before = {p: p.stat().st_mtime_ns for p in out.rglob("*.parquet")}
    outcome = run(SETTINGS, out, workers=1, progress=False)
    assert list(outcome.redone) == [1] and "unreadable" in outcome.redone[1]
    for path, mtime in before.items():
        if partition.name(1) not in path.name:
            assert path.stat().st_mtime_ns == mtime, path
    assert files(out) == files(reference)
    assert sorted(ledger.load(out)) == [0, 1, 2, 3]


def test_a_second_run_into_a_live_runs_folder_is_refused_and_deletes_nothing(tmp_path):
    out = tmp_path / "busy"
    out.mkdir()
    with ledger.Lock(out):  # this process plays the live run
        scratch = out / "traces" / ".part-00000.parquet.1-abc.tmp"
        scratch.parent.mkdir()
        scratch.write_bytes(b"half a partition")
        command = [sys.executable, "-m", "stictionvalve.cli", "sweep", "--loops", "2",
                   "--seed", "1", "--samples", "300", "--workers", "1", "--quiet", "--out",
                   str(out)]
        result = subprocess.run(command, capture_output=True, text=True, timeout=120)
        assert result.returncode == 2
        lines = result.stderr.strip().splitlines()
        assert len(lines) == 1 and f"pid {os.getpid()}" in lines[0], result.stderr
        assert scratch.exists()
    assert not (out / ledger.LOCK).exists()


def test_a_lock_whose_run_is_gone_is_taken_over(tmp_path):
    gone = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True)
    (tmp_path / ledger.LOCK).write_text(json.dumps(
        {"host": socket.gethostname(), "pid": int(gone.stdout), "started": "earlier"}))
    outcome = run(Settings(loops=2, seed=1, samples=300, partition_size=2), tmp_path,
                  workers=1, progress=False)
    assert outcome.loops == 2 and not (tmp_path / ledger.LOCK).exists()


def test_a_lock_of_another_host_is_not_judged(tmp_path):
    (tmp_path / ledger.LOCK).write_text(json.dumps(
        {"host": "elsewhere", "pid": 1, "started": "earlier"}))
    with pytest.raises(ValueError, match="pid 1 on elsewhere"):
        run(Settings(loops=2, seed=1, samples=300), tmp_path, workers=1, progress=False)


@pytest.mark.parametrize("failed,code", [(2, 0), (3, 1)])
def test_a_sweep_whose_loops_fail_beyond_5_percent_exits_1_and_says_so(
        monkeypatch, tmp_path, capsys, failed, code):
    # Loops fail only on a broken engine, so the sweep's outcome is given here: 2 of 40 failed
    # loops (5 %) is within the share, 3 (7.5 %) is beyond it.
    import stictionvalve.dataset
    from stictionvalve import cli
    from stictionvalve.dataset.sweep import Outcome

    outcome = Outcome(partitions=4, skipped=0, loops=40, failed=failed, seconds=1.0)
    monkeypatch.setattr(stictionvalve.dataset, "run", lambda *args, **kwargs: outcome)
    argv = ["sweep", "--loops", "40", "--seed", "1", "--out", str(tmp_path / "s"), "--quiet"]
    assert cli.main(argv) == code
    err = capsys.readouterr().err
    if code:
        assert err.strip() == ("stictionvalve sweep: 3 of 40 loops failed (more than 5%); "
                               "their reasons are in the labels' 'reason' column")
    else:
        assert err == ""
