"""A sweep on a real dask.distributed scheduler with two worker processes on 127.0.0.1, one of
them killed mid-sweep; and a sweep killed outright, then resumed (issue 13). Each must end with
every loop written exactly once, byte-identical to an uninterrupted run."""

import os
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from stictionvalve.dataset import Settings, read, run

BIN = Path(sys.executable).parent


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for(condition, timeout, what):
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            raise TimeoutError(what)
        time.sleep(0.05)


def written(directory):
    folder = Path(directory) / "labels"
    return len(list(folder.glob("part-*.parquet"))) if folder.exists() else 0


def parquet_files(directory):
    return {p.relative_to(directory): p.read_bytes()
            for p in sorted(Path(directory).rglob("*.parquet"))}


@pytest.fixture
def cluster():
    """A scheduler and two single-threaded workers without nannies (a killed worker stays
    dead), each its own process."""
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL}
    processes = [subprocess.Popen([BIN / "dask", "scheduler", "--host", "127.0.0.1", "--port",
                                   str(port), "--no-dashboard"], **quiet)]
    try:
        from dask.distributed import Client

        for name in ("first", "second"):
            processes.append(subprocess.Popen(
                [BIN / "dask", "worker", address, "--name", name, "--nthreads", "1",
                 "--no-nanny", "--no-dashboard", "--host", "127.0.0.1"], **quiet))
        with Client(address, timeout=60) as client:
            client.wait_for_workers(2, timeout=60)
        yield address, processes[1:]
    finally:
        for process in processes:
            process.kill()
            process.wait()


def test_a_worker_killed_mid_sweep_loses_no_loop_and_doubles_none(cluster, fmu, tmp_path):
    address, workers = cluster
    # About 30 ms a loop through the FMU: 20 partitions of two loops keep both workers busy for
    # well over a second, so the kill lands with most partitions still to do.
    settings = Settings(loops=40, seed=8, samples=8000, partition_size=2, engine="fmu",
                        fmu=str(fmu))
    out = tmp_path / "on-cluster"
    at_kill = []

    def kill_one_worker():
        # Not by the clock: the kill waits until the scheduler shows the first worker holding
        # tasks of this sweep, so those are lost and must be redone, however loaded the machine.
        from dask.distributed import Client

        with Client(address, timeout=60) as observer:
            def first_worker_tasks():
                names = {a: w["name"] for a, w in observer.scheduler_info()["workers"].items()}
                return [key for a, keys in observer.processing().items()
                        if names.get(a) == "first" for key in keys]

            wait_for(lambda: written(out) >= 2 and first_worker_tasks(), 120,
                     "the first worker never held a task")
            held = first_worker_tasks()
            workers[0].send_signal(signal.SIGKILL)
        at_kill.append((written(out), held))

    killer = threading.Thread(target=kill_one_worker)
    killer.start()
    outcome = run(settings, out, scheduler=address, progress=False)
    killer.join()
    assert workers[0].wait(timeout=10) == -signal.SIGKILL
    written_at_kill, held = at_kill[0]
    assert held and written_at_kill < settings.partitions, "the kill came mid-sweep"
    assert (outcome.loops, outcome.failed, outcome.unwritten) == (40, 0, {})
    labels, traces = read(out)
    assert labels["loop"].tolist() == list(range(40))
    assert (labels["status"] == "ok").all()
    assert not traces.duplicated(["loop", "k"]).any() and len(traces) == 40 * 8000
    reference = tmp_path / "local"
    run(Settings(loops=40, seed=8, samples=8000, partition_size=2), reference, progress=False)
    assert parquet_files(out) == parquet_files(reference)


def test_a_killed_sweep_resumes_where_it_stopped(fmu, tmp_path):
    out = tmp_path / "killed"
    command = [BIN / "stictionvalve", "sweep", "--loops", "60", "--seed", "9", "--samples",
               "8000", "--partition-size", "2", "--engine", "fmu", "--fmu", str(fmu), "--out",
               str(out), "--quiet"]
    first = subprocess.Popen(command, start_new_session=True, stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL)
    try:
        wait_for(lambda: written(out) >= 3, 120, "no partition written")
    finally:
        os.killpg(first.pid, signal.SIGKILL)  # the command and its LocalCluster's workers
        first.wait()
    done = written(out)
    assert 3 <= done < 30
    before = {p: p.stat().st_mtime_ns for p in (out / "labels").glob("part-*.parquet")}
    second = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert second.returncode == 0, second.stderr
    assert f"({len(before)} already written)" in second.stdout
    for path, mtime in before.items():
        assert path.stat().st_mtime_ns == mtime
    reference = tmp_path / "whole"
    run(Settings(loops=60, seed=9, samples=8000, partition_size=2), reference, progress=False)
    assert parquet_files(out) == parquet_files(reference)
