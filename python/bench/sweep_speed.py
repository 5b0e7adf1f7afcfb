"""Loops per second of `stictionvalve sweep` with 1 and 2 workers (a LocalCluster, one thread
each), the native and the FMU engines, and the workers' memory. The cluster is started before
the clock (its start is reported apart); partitions are written to a scratch directory, so
the figures include the Parquet writes. Writes target/bench/sweep.json for summary.py.

    bash scripts/bench.sh   # runs this among the rest
"""

import json
import resource
import shutil
import sys
import tempfile
import time
from pathlib import Path

from dask.distributed import Client, LocalCluster

from stictionvalve.dataset import Settings, run

ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "target" / "bench"
FMU = ROOT / "target" / "fmu" / "StictionValve.fmu"
SAMPLES = 8000  # the command's default: 8000 s at Ts = 1 s


def worker_memory():
    import psutil

    return {"rss": psutil.Process().memory_info().rss,
            "peak_rss": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024}


def measure(engine, workers, loops, partition_size):
    started = time.perf_counter()
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                           dashboard_address=":0", silence_logs=40)
    client = Client(cluster)
    startup = time.perf_counter() - started
    scratch = Path(tempfile.mkdtemp(prefix="sweep-bench-"))
    try:
        settings = Settings(loops=loops, seed=1, samples=SAMPLES, partition_size=partition_size,
                            engine=engine, fmu=str(FMU) if engine == "fmu" else "")
        outcome = run(settings, scratch, client=client, progress=False)
        memory = list(client.run(worker_memory).values())
        size = sum(p.stat().st_size for p in scratch.rglob("*.parquet"))
    finally:
        client.close()
        cluster.close()
        shutil.rmtree(scratch, ignore_errors=True)
    return {"engine": engine, "workers": workers, "loops": loops, "seconds": outcome.seconds,
            "loops_per_second": loops / outcome.seconds, "cluster_start_seconds": startup,
            "worker_rss_mb": max(m["rss"] for m in memory) / 2**20,
            "worker_peak_rss_mb": max(m["peak_rss"] for m in memory) / 2**20,
            "parquet_bytes_per_loop": size / loops}


def main():
    rows = []
    for engine, loops, partition_size in (("native", 2000, 100), ("fmu", 200, 10)):
        for workers in (1, 2):
            row = measure(engine, workers, loops, partition_size)
            print(json.dumps(row))
            rows.append(row)
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / "sweep.json").write_text(json.dumps({"samples": SAMPLES, "runs": rows}, indent=2))


if __name__ == "__main__":
    sys.exit(main())
