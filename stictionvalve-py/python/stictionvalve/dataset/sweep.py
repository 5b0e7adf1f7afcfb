"""A sweep on dask.distributed: one task a partition, on a LocalCluster by default or on an
existing scheduler, with a progress bar, resuming where an earlier run of the same sweep
stopped.

The output directory holds sweep.json (the settings: a second run with other settings is
refused, not mixed in), traces/ and labels/ (one Parquet file a partition; pandas or pyarrow
read either folder as one table), manifest.json (the finished partitions, checked on resume)
and, while a run writes, .lock (`ledger`). On a cluster the directory must be one every worker sees."""

from dataclasses import asdict, dataclass, field
import json
import logging
from pathlib import Path
import socket
import sys
import time
import uuid

from . import ledger
from . import partition as partitions
from .engines import ENGINES
from .partition import ARTEFACT_FIELDS, Settings

FORMAT = 1
CONNECT_TIMEOUT = "10s"
PROBE_SECONDS = 5.0


@dataclass(frozen=True)
class Outcome:
    partitions: int
    skipped: int  # already written by an earlier run
    loops: int
    failed: int
    seconds: float
    # Partitions whose task itself failed (a worker lost for good, a full disk): not written,
    # so the next run of the same sweep does them. {partition: reason}
    unwritten: dict = field(default_factory=dict)
    # Partitions found damaged or half written, and redone by this run. {partition: reason}
    redone: dict = field(default_factory=dict)


def _settings_file(directory, settings):
    """Writes sweep.json, or checks that the one there is this sweep's."""
    path = directory / "sweep.json"
    from importlib.metadata import version

    # The artefacts at their defaults are left out, so a sweep without them writes (and
    # resumes from) the sweep.json it always did.
    written = {k: v for k, v in asdict(settings).items() if k not in ARTEFACT_FIELDS}
    wanted = {"format": FORMAT, "package": version("stictionvalve"), **written,
              **settings.artefacts_set()}
    if path.exists():
        found = json.loads(path.read_text())
        if found != wanted:
            changed = ", ".join(f"{k}: {found.get(k)!r} there, {v!r} now"
                                for k, v in wanted.items() if found.get(k) != v)
            raise ValueError(f"{directory} holds another sweep ({changed}): use another --out")
        return
    path.write_text(json.dumps(wanted, indent=2) + "\n")


def _check(settings):
    if settings.loops < 1:
        raise ValueError(f"--loops {settings.loops}: a sweep needs at least one loop")
    if settings.samples < 64:
        raise ValueError(f"--samples {settings.samples}: a loop needs at least 64 samples")
    if settings.partition_size < 1:
        raise ValueError(f"--partition-size {settings.partition_size} must be at least 1")
    if settings.engine not in ENGINES:
        raise ValueError(f"--engine {settings.engine!r} is not an engine: {', '.join(ENGINES)}")
    if settings.seed < 0:
        raise ValueError(f"--seed {settings.seed}: a seed is a whole number >= 0")
    if settings.every < 1 or settings.every > 3600:
        raise ValueError(f"--every {settings.every}: keep one sample in 1 to 3600")
    for name in ("compression", "quantum", "external", "lag"):
        value = getattr(settings, name)
        if not (value >= 0 and value < float("inf")):
            raise ValueError(f"--{name} {value}: must be a finite number >= 0")
    from .plant import EXTERNAL_SHAPES

    if settings.external_shape not in EXTERNAL_SHAPES:
        raise ValueError(f"--external-shape {settings.external_shape!r}: one of "
                         f"{', '.join(EXTERNAL_SHAPES)}")
    if settings.external_shape != "sine" and not settings.external > 0:
        raise ValueError(f"--external-shape {settings.external_shape} shapes the outside load: "
                         "give its amplitude with --external")
    if settings.fault not in ("", "dead", "frozen"):
        raise ValueError(f"--fault {settings.fault!r}: 'dead' or 'frozen'")
    if settings.artefacts is not None and settings.engine != "native":
        raise ValueError("the plant artefacts (--every, --compression, --quantum, --cascade, "
                         "--external, --fault, --lag) are simulated by the native engine only")
    if settings.engine == "fmu" and not Path(settings.fmu).is_file():
        raise ValueError(f"--fmu {settings.fmu!r}: the fmu engine needs the packaged FMU")


class Progress:
    """A one-line bar on stderr, redrawn as partitions finish."""

    def __init__(self, total, shown):
        self.total, self.shown, self.done, self.loops, self.failed = total, shown, 0, 0, 0
        self.started = time.perf_counter()

    def update(self, summary):
        self.done += 1
        self.loops += summary["loops"]
        self.failed += summary["failed"]
        if not self.shown:
            return
        width = 30
        filled = width * self.done // max(self.total, 1)
        rate = self.loops / max(time.perf_counter() - self.started, 1e-9)
        sys.stderr.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {self.done}/{self.total} "
                         f"partitions, {self.loops} loops ({self.failed} failed), "
                         f"{rate:.0f} loops/s")
        if self.done == self.total:
            sys.stderr.write("\n")
        sys.stderr.flush()


def _probe(scheduler):
    """Refuses, within seconds, a TCP address where no Dask scheduler answers: a scheduler
    sends its handshake as soon as a connection opens (a frame count, then its lengths, as
    little-endian 64-bit integers), where an HTTP server waits silently for a request (and
    Dask's client would wait with it) and other servers send text (whose bytes, read as a
    length, asked Dask for exabytes)."""
    address = scheduler if "://" in scheduler else f"tcp://{scheduler}"
    scheme, _, rest = address.partition("://")
    if scheme != "tcp":
        return
    host, _, port = rest.rpartition(":")
    try:
        with socket.create_connection((host.strip("[]"), int(port)), timeout=PROBE_SECONDS) as s:
            s.settimeout(PROBE_SECONDS)
            head = b""
            while len(head) < 8:
                part = s.recv(8 - len(head))
                if not part:
                    break
                head += part
    except socket.timeout:
        raise ValueError(f"--scheduler {scheduler}: something answers there but says nothing "
                         f"in {PROBE_SECONDS:g} s: not a Dask scheduler") from None
    except (OSError, ValueError) as e:
        raise ValueError(f"--scheduler {scheduler}: no scheduler answers there ({e})") from None
    if len(head) < 8 or int.from_bytes(head, "little") > 1 << 20:
        raise ValueError(f"--scheduler {scheduler}: what answers there does not speak Dask's "
                         f"protocol (it began with {head[:8]!r})")


def _client(scheduler, workers, verbose=False):
    from ..extras import require

    require("sweep", "a sweep", ("dask", "distributed"))
    from dask.distributed import Client, LocalCluster

    if scheduler:
        _probe(scheduler)
        try:
            return Client(scheduler, timeout=CONNECT_TIMEOUT), None
        except (OSError, TimeoutError) as e:
            raise ValueError(f"--scheduler {scheduler}: no scheduler answers there ({e})") from e
        except Exception as e:  # noqa: BLE001 - e.g. MemoryError: a length read from HTTP
            raise ValueError(f"--scheduler {scheduler}: what answers there does not speak "
                             f"Dask's protocol ({type(e).__name__})") from None
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                           dashboard_address=":0",
                           silence_logs=logging.WARNING if verbose else logging.CRITICAL)
    return Client(cluster), cluster


def run(settings, out, scheduler=None, workers=2, progress=True, client=None, verbose=False):
    """Runs the sweep `settings` into the directory `out`: its Outcome. The folder is locked
    for the run (`ledger.Lock`); every partition already there is checked against the manifest
    (or read back) and redone when it is not whole. The LocalCluster's workers log only
    critical messages unless `verbose` (a worker's "Compute Failed" for each lost task): what
    failed is in the Outcome."""
    _check(settings)
    if client is None and scheduler is None and workers < 1:
        raise ValueError(f"--workers {workers}: a LocalCluster needs at least one worker")
    directory = Path(out).resolve()
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise ValueError(f"--out {out}: cannot make the folder ({e.strerror})") from None
    with ledger.Lock(directory):
        return _run_locked(settings, directory, scheduler, workers, progress, client, verbose)


def _run_locked(settings, directory, scheduler, workers, progress, client, verbose):
    from dask.distributed import as_completed

    _settings_file(directory, settings)
    for stale in directory.glob("*/.part-*.tmp"):  # left by a run that was killed mid-write
        stale.unlink()
    entries = ledger.load(directory)
    todo, redone = [], {}
    for p in range(settings.partitions):
        entry, reason = ledger.check(directory, settings, p, partitions.name(p), entries)
        if entry is not None:
            entries[p] = entry
            continue
        entries.pop(p, None)
        if reason:
            redone[p] = reason
            ledger.remove(directory, partitions.name(p))
        todo.append(p)
    ledger.save(directory, entries)
    skipped = settings.partitions - len(todo)
    started = time.perf_counter()
    owned = None
    if client is None:
        client, cluster = _client(scheduler, workers, verbose)
        owned = (client, cluster)
    bar = Progress(len(todo), progress)
    try:
        token = uuid.uuid4().hex  # task keys unique to this run on a shared scheduler
        futures = [client.submit(partitions.run, settings, str(directory), p,
                                 key=f"stictionvalve-partition-{token}-{p}")
                   for p in todo]
        unwritten = {}
        for future in as_completed(futures):
            partition = int(future.key.rsplit("-", 1)[1])
            try:
                bar.update(future.result())
            except Exception as e:  # noqa: BLE001 - one partition lost is not the sweep lost
                unwritten[partition] = f"{type(e).__name__}: {e}"
                bar.update({"loops": 0, "failed": 0})
                continue
            entry, reason = ledger.check(directory, settings, partition,
                                         partitions.name(partition), {})
            if entry is None:
                unwritten[partition] = f"written but not whole: {reason}"
                continue
            entries[partition] = entry
            ledger.save(directory, entries)
    finally:
        if owned:
            owned[0].close()
            if owned[1] is not None:
                owned[1].close()
    failed = 0
    loops = 0
    if any((directory / "labels").glob("part-*.parquet")):  # none when every task was lost
        import pyarrow.parquet as pq

        labels = pq.read_table(directory / "labels", columns=["status"],
                               use_threads=False).column("status")
        loops = len(labels)
        failed = sum(1 for s in labels.to_pylist() if s != "ok")
    return Outcome(partitions=settings.partitions, skipped=skipped, loops=loops, failed=failed,
                   seconds=time.perf_counter() - started, unwritten=unwritten, redone=redone)


def read(out):
    """(labels, traces) of a sweep's directory as pandas DataFrames, in loop order."""
    from ..table import read_parquet_without_threads

    directory = Path(out)
    labels = read_parquet_without_threads(directory / "labels").sort_values("loop", kind="stable")
    traces = read_parquet_without_threads(directory / "traces").sort_values(["loop", "k"],
                                                                            kind="stable")
    return labels.reset_index(drop=True), traces.reset_index(drop=True)
