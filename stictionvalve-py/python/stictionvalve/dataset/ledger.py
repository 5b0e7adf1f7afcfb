"""The sweep folder as a transaction log: which partitions are finished, checked, and who is
writing.

- `manifest.json` records each finished partition's two files (rows, bytes, sha256). Only the
  run's driver writes it, under a temporary name renamed into place, so it is whole or absent.
- A resume trusts no file because it exists. A partition in the manifest must match it byte for
  byte (size, then hash); one that is not (its files written by a run killed before the
  manifest was, or by an older version) must read back whole: the labels one row a loop, the
  traces the samples of every loop that did not fail. Anything else is redone, and the reason
  said.
- `.lock` holds the writing run's host, pid and start time, created exclusively: a second run
  into a folder that a live run writes is refused with its name; a lock whose run is gone (same
  host, no such process) is taken over. Stale temporary files are removed only under the lock,
  so never another live run's.
"""

from datetime import datetime, timezone
import hashlib
import json
import os
from pathlib import Path
import socket

MANIFEST = "manifest.json"
LOCK = ".lock"
FOLDERS = ("traces", "labels")


def _digest(path):
    hasher = hashlib.sha256()
    with open(path, "rb") as file:
        for block in iter(lambda: file.read(1 << 20), b""):
            hasher.update(block)
    return hasher.hexdigest()


def file_entry(path):
    import pyarrow.parquet as pq

    return {"rows": pq.ParquetFile(path).metadata.num_rows, "bytes": path.stat().st_size,
            "sha256": _digest(path)}


def load(directory):
    """{partition: entry} of the manifest; an unreadable manifest counts as empty (every
    partition is then checked by reading it)."""
    try:
        found = json.loads((Path(directory) / MANIFEST).read_text())
        return {int(k): v for k, v in found["partitions"].items()}
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return {}


def save(directory, entries):
    path = Path(directory) / MANIFEST
    scratch = path.with_name(f".{MANIFEST}.{os.getpid()}.tmp")
    scratch.write_text(json.dumps({"partitions": {str(k): entries[k] for k in sorted(entries)}},
                                  indent=1) + "\n")
    os.replace(scratch, path)


def _paths(directory, name):
    return {folder: Path(directory) / folder / name for folder in FOLDERS}


def _read_back(paths, loops, samples):
    """Why the partition's files are not whole, or None."""
    import pyarrow.parquet as pq

    labels = pq.read_table(paths["labels"], columns=["loop", "status"], use_threads=False)
    if labels.num_rows != len(loops) or labels.column("loop").to_pylist() != list(loops):
        return f"the labels hold {labels.num_rows} rows for {len(loops)} loops"
    ok = sum(1 for s in labels.column("status").to_pylist() if s == "ok")
    rows = pq.ParquetFile(paths["traces"]).metadata.num_rows
    if rows != ok * samples:
        return f"the traces hold {rows} rows, not {ok} loops x {samples} samples"
    return None


def check(directory, settings, partition, name, entries):
    """(entry or None, reason or None): the partition's entry when it is finished and whole;
    else why not (None when it was simply never written)."""
    paths = _paths(directory, name)
    present = [folder for folder, path in paths.items() if path.exists()]
    if not present:
        return None, None
    if len(present) < 2:
        missing = next(f for f in FOLDERS if f not in present)
        return None, f"its {missing} file is missing"
    known = entries.get(partition)
    try:
        if known is not None:
            for folder, path in paths.items():
                if path.stat().st_size != known[folder]["bytes"]:
                    return None, (f"{path} is {path.stat().st_size} bytes, "
                                  f"{known[folder]['bytes']} were written")
                if _digest(path) != known[folder]["sha256"]:
                    return None, f"{path} changed since it was written (sha256)"
            return known, None
        wrong = _read_back(paths, settings.loops_of(partition), settings.samples)
        if wrong:
            return None, wrong
        return {folder: file_entry(path) for folder, path in paths.items()}, None
    except Exception as error:  # noqa: BLE001 - any unreadable file is a damaged partition
        first = str(error).splitlines()[0] if str(error) else type(error).__name__
        return None, f"unreadable ({first})"


def remove(directory, name):
    """A damaged partition's files, labels first (a partition is done when both exist)."""
    for folder in ("labels", "traces"):
        path = Path(directory) / folder / name
        if path.exists():
            path.unlink()


def _alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


class Lock:
    """The folder's lock for the length of a run (a context manager)."""

    def __init__(self, directory):
        self.path = Path(directory) / LOCK
        self.mine = False

    def __enter__(self):
        holder = {"host": socket.gethostname(), "pid": os.getpid(),
                  "started": datetime.now(timezone.utc).isoformat(timespec="seconds")}
        for _ in range(2):
            try:
                descriptor = os.open(self.path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
            except FileExistsError:
                if not self._stale():
                    raise ValueError(self._refusal()) from None
                self.path.unlink(missing_ok=True)
                continue
            with os.fdopen(descriptor, "w") as file:
                json.dump(holder, file)
            self.mine = True
            return self
        raise ValueError(self._refusal())

    def _holder(self):
        try:
            return json.loads(self.path.read_text())
        except (OSError, ValueError):
            return None

    def _stale(self):
        holder = self._holder()
        if holder is None:
            return False  # being written this instant, or not ours to judge
        return holder.get("host") == socket.gethostname() and not _alive(int(holder["pid"]))

    def _refusal(self):
        holder = self._holder() or {}
        return (f"{self.path.parent} is being written by another run (pid "
                f"{holder.get('pid', '?')} on {holder.get('host', '?')}, started "
                f"{holder.get('started', '?')}): wait for it to end, or remove {self.path} if "
                "that run is gone")

    def __exit__(self, *_):
        if self.mine:
            self.path.unlink(missing_ok=True)
            self.mine = False
        return False
