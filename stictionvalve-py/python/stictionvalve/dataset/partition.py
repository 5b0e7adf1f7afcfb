"""One partition of a sweep: a block of consecutive loops simulated, labelled and written as two
Parquet files, traces/part-NNNNN.parquet and labels/part-NNNNN.parquet. This is the task a Dask
worker runs; it needs nothing but its arguments and the shared output directory.

Each file is written under a temporary name and renamed into place, the labels last, so a
partition is either whole or absent: a worker killed mid-write leaves no partition, a task run
twice writes the same bytes twice. A loop that fails is a labels row with status "failed" and
its reason, and no trace rows."""

from dataclasses import dataclass, fields
import math
import os
from pathlib import Path
import time
import uuid

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from . import engines, labels
from .distribution import TS, draw

TRACE_SCHEMA = pa.schema([
    ("loop", pa.int32()), ("k", pa.int32()), ("time", pa.float64()), ("sp", pa.float64()),
    ("pv", pa.float64()), ("op", pa.float64()), ("mv", pa.float64()), ("stuck", pa.bool_()),
])

LABEL_SCHEMA = pa.schema([
    ("loop", pa.int32()), ("status", pa.string()), ("reason", pa.string()),
    ("model", pa.string()), ("S", pa.float64()), ("J", pa.float64()), ("fs", pa.float64()),
    ("fd", pa.float64()), ("sigma_load", pa.float64()), ("J_over_sigma_load", pa.float64()),
    ("oscillates", pa.bool_()), ("period", pa.float64()), ("amplitude", pa.float64()),
    ("regularity", pa.float64()), ("correlation", pa.float64()),
    ("process", pa.string()), ("gain", pa.float64()), ("time_constant", pa.float64()),
    ("dead_time", pa.int32()), ("tc", pa.float64()), ("kc", pa.float64()), ("ti", pa.float64()),
    ("load_time_constant", pa.float64()), ("noise_sd", pa.float64()), ("op0", pa.float64()),
    ("pv0", pa.float64()),
])


ARTEFACT_FIELDS = ("every", "compression", "quantum", "cascade", "external", "external_shape",
                   "fault", "lag")


@dataclass(frozen=True)
class Settings:
    """What a sweep is: the same settings and seed give the same bytes. The plant artefacts
    (`plant.Artefacts`: every, compression, quantum, cascade, external and its shape, fault,
    lag) are off by default; with any of them on, each loop is read as a historian would
    (`plant.plant_record`, native engine only) and `samples` counts the samples kept."""

    loops: int
    seed: int
    samples: int = 8000
    partition_size: int = 100
    engine: str = "native"
    fmu: str = ""
    every: int = 1
    compression: float = 0.0
    quantum: float = 0.0
    cascade: bool = False
    external: float = 0.0  # amplitude, % of travel (the period is drawn per loop)
    external_shape: str = "sine"  # or "triangle", "square" (`plant.external_load`)
    fault: str = ""
    lag: float = 0.0  # s, a first-order lag between the process and PV

    def artefacts_set(self):
        """{name: value} of the plant artefacts that differ from their defaults."""
        return {f.name: getattr(self, f.name) for f in fields(self)
                if f.name in ARTEFACT_FIELDS and getattr(self, f.name) != f.default}

    @property
    def artefacts(self):
        """The plant.Artefacts of the sweep, or None when every one is off."""
        from .plant import Artefacts

        if not self.artefacts_set():
            return None
        return Artefacts(every=self.every, compression=self.compression, quantum=self.quantum,
                         cascade=self.cascade,
                         external=(self.external, None) if self.external else None,
                         external_shape=self.external_shape, fault=self.fault or None,
                         lag=self.lag)

    @property
    def partitions(self):
        return math.ceil(self.loops / self.partition_size)

    def loops_of(self, partition):
        first = partition * self.partition_size
        return range(first, min(first + self.partition_size, self.loops))


def name(partition):
    return f"part-{partition:05d}.parquet"


def is_done(directory, partition):
    directory = Path(directory)
    return (directory / "labels" / name(partition)).exists() and (
        directory / "traces" / name(partition)).exists()


def _plant_loop(settings, index, row):
    """(cycle, trace) of the loop read as a historian would (settings.artefacts): labels from
    PV before the artefacts, the trace as recorded."""
    from .plant import plant_record

    record = plant_record(settings.seed, index, settings.samples, settings.artefacts)
    row.update(record.spec.as_row())
    cycle = labels.cycle(record.pv_true[labels.window(settings.samples)], record.ts)
    trace = {"time": record.time, "sp": record.sp, "pv": record.pv, "op": record.op,
             "mv": record.mv, "stuck": record.stuck}
    return cycle, trace


def _sweep_loop(settings, index, row):
    """(cycle, trace) of the loop as the engine simulates it, every sample at Ts."""
    spec, drive = draw(settings.seed, index, settings.samples)
    row.update(spec.as_row())
    trace = engines.simulate(settings.engine, spec, drive, settings.fmu or None)
    cycle = labels.cycle(trace["pv"][labels.window(settings.samples)], TS)
    trace["sp"] = drive.sp
    return cycle, trace


def simulate_loop(settings, index):
    """(labels row, trace columns or None) of loop `index`; a failure is a row, not a raise."""
    row = {"loop": index, "status": "ok", "reason": ""}
    loop = _sweep_loop if settings.artefacts is None else _plant_loop
    try:
        cycle, trace = loop(settings, index, row)
    except Exception as e:  # noqa: BLE001 - recorded with its reason, the sweep goes on
        row.update(status="failed", reason=f"{type(e).__name__}: {e}")
        return row, None
    row.update(oscillates=cycle.oscillates, period=cycle.period, amplitude=cycle.amplitude,
               regularity=cycle.regularity, correlation=cycle.correlation)
    return row, trace


def _write(table, path):
    path.parent.mkdir(parents=True, exist_ok=True)
    scratch = path.with_name(f".{path.name}.{os.getpid()}-{uuid.uuid4().hex}.tmp")
    pq.write_table(table, scratch, compression="zstd")
    os.replace(scratch, path)


def run(settings, directory, partition):
    """Simulates and writes one partition (unless it is already there): a summary dict."""
    started = time.perf_counter()
    directory = Path(directory)
    loops = settings.loops_of(partition)
    if is_done(directory, partition):
        return {"partition": partition, "loops": len(loops), "failed": 0, "skipped": True,
                "seconds": 0.0}
    rows, columns = [], {field.name: [] for field in TRACE_SCHEMA}
    for index in loops:
        row, trace = simulate_loop(settings, index)
        rows.append(row)
        if trace is not None:
            n = len(trace["pv"])
            columns["loop"].append(pa.array(np.full(n, index, dtype=np.int32)))
            columns["k"].append(pa.array(np.arange(n, dtype=np.int32)))
            columns["time"].append(pa.array(trace["time"] if "time" in trace
                                            else np.arange(n) * TS))
            for column in ("sp", "pv", "op", "mv", "stuck"):
                columns[column].append(pa.array(trace[column]))
    traces = pa.table({c: pa.chunked_array(parts, TRACE_SCHEMA.field(c).type)
                       for c, parts in columns.items()}, schema=TRACE_SCHEMA)
    label_table = pa.Table.from_pylist(
        [{field.name: row.get(field.name) for field in LABEL_SCHEMA} for row in rows],
        schema=LABEL_SCHEMA)
    _write(traces.combine_chunks(), directory / "traces" / name(partition))
    _write(label_table, directory / "labels" / name(partition))
    return {"partition": partition, "loops": len(loops),
            "failed": sum(row["status"] != "ok" for row in rows), "skipped": False,
            "seconds": time.perf_counter() - started}
