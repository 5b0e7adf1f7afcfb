"""`--scheduler` where no Dask scheduler answers (issue 25): a silent server (an HTTP server
waiting for its request) and one that talks first in text are refused within seconds with one
line, not after minutes or with "Unable to allocate 3.07 EiB"."""

import socket
import threading
import time

import pytest

from stictionvalve.dataset import Settings, run


def serve(greeting):
    """A server on 127.0.0.1 that sends `greeting` (nothing: b"") to every connection and keeps
    it open; (its address, the listening socket)."""
    listener = socket.socket()
    listener.bind(("127.0.0.1", 0))
    listener.listen()
    held = []

    def accept():
        while True:
            try:
                connection, _ = listener.accept()
            except OSError:
                return
            held.append(connection)
            if greeting:
                connection.sendall(greeting)

    threading.Thread(target=accept, daemon=True).start()
    return f"tcp://127.0.0.1:{listener.getsockname()[1]}", listener


@pytest.mark.parametrize("greeting,message", [
    (b"", "says nothing"),
    (b"SSH-2.0-OpenSSH_9.6\r\n", "does not speak Dask's protocol"),
])
def test_a_server_that_is_not_a_dask_scheduler_is_refused_in_seconds(tmp_path, greeting,
                                                                     message):
    address, listener = serve(greeting)
    started = time.perf_counter()
    try:
        with pytest.raises(ValueError, match=message):
            run(Settings(loops=1, seed=1, samples=100), tmp_path, scheduler=address,
                progress=False)
    finally:
        listener.close()
    assert time.perf_counter() - started < 15


def test_lost_partitions_are_our_lines_and_not_dasks_noise(tmp_path):
    """Every task fails (its traces folder is a file, as a full disk fails each write): the
    command says which partitions were not written and exits 1; Dask's "Compute Failed" log
    lines stay out unless --verbose."""
    import subprocess
    import sys
    from pathlib import Path

    out = tmp_path / "blocked"
    out.mkdir()
    (out / "traces").write_text("not a folder")
    command = [str(Path(sys.executable).with_name("stictionvalve")), "sweep", "--loops", "4",
               "--seed", "1", "--samples", "200", "--partition-size", "2", "--workers", "1",
               "--quiet", "--out", str(out)]
    quiet = subprocess.run(command, capture_output=True, text=True, timeout=120)
    assert quiet.returncode == 1
    lines = quiet.stderr.strip().splitlines()
    assert [line.split(":")[0] for line in lines] == ["partition 0 not written",
                                                       "partition 1 not written",
                                                       "the same command again does the "
                                                       "partitions not written"], quiet.stderr
    loud = subprocess.run(command + ["--verbose"], capture_output=True, text=True, timeout=120)
    assert loud.returncode == 1 and "Compute Failed" in loud.stderr
