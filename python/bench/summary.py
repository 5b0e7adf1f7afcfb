"""Collects the benchmark figures (criterion estimates, the interleaved timings, the instance
harness, the fmpy run) into target/bench/summary.md, the table the README shows.

    bash scripts/bench.sh   # runs everything, then this
"""

import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
CRITERION = ROOT / "target" / "criterion"
OUT = ROOT / "target" / "bench"


def mean_ns(group, bench):
    estimates = json.loads((CRITERION / group / bench / "new" / "estimates.json").read_text())
    return estimates["mean"]["point_estimate"]


def main():
    floor = mean_ns("sample", "floor")
    ts0 = mean_ns("sample", "fmu_ts_0")
    ts_default = mean_ns("sample", "fmu_ts_default")
    fmi3_ts0 = mean_ns("sample", "fmu3_ts_0")
    fmi3_ts_default = mean_ns("sample", "fmu3_ts_default")
    me_event = mean_ns("sample", "fmu_me_event")
    instructions = json.loads((OUT / "instructions.json").read_text())
    calls = {name: mean_ns("call", name) for name in ("fmi2SetReal", "fmi2DoStep", "fmi2GetReal")}
    held = mean_ns("hour_at_ts_0.01", "op_held")
    varying = mean_ns("hour_at_ts_0.01", "op_varying")
    instances = json.loads((OUT / "instances.json").read_text())
    fmpy = json.loads((OUT / "fmpy.json").read_text())
    batch = json.loads((OUT / "simulate.json").read_text())
    sweep = json.loads((OUT / "sweep.json").read_text())
    ratio = lambda loop: instructions[loop] / instructions["floor"]  # noqa: E731
    rows = [
        ("one sample through the C API (fmi2SetReal + fmi2DoStep + fmi2GetReal), Ts = 0",
         f"{ts0:.1f} ns",
         f"{ts0 / floor:.2f}x the floor; {instructions['fmu_ts_0']:.0f} instructions "
         f"({ratio('fmu_ts_0'):.1f}x)"),
        ("the same at the default Ts = 0.01 s, h = Ts (one sample per step)",
         f"{ts_default:.1f} ns",
         f"{ts_default / floor:.2f}x the floor; {instructions['fmu_ts_default']:.0f} "
         f"instructions ({ratio('fmu_ts_default'):.1f}x)"),
        ("the same through FMI 3.0 (fmi3SetFloat64 + fmi3DoStep + fmi3GetFloat64), Ts = 0",
         f"{fmi3_ts0:.1f} ns",
         f"{fmi3_ts0 / floor:.2f}x the floor; {instructions['fmu3_ts_0']:.0f} instructions "
         f"({ratio('fmu3_ts_0'):.1f}x)"),
        ("FMI 3.0 at the default Ts = 0.01 s, h = Ts",
         f"{fmi3_ts_default:.1f} ns",
         f"{fmi3_ts_default / floor:.2f}x the floor; {instructions['fmu3_ts_default']:.0f} "
         f"instructions ({ratio('fmu3_ts_default'):.1f}x)"),
        ("one Model Exchange time event: fmi2SetTime, fmi2SetReal, fmi2EnterEventMode, "
         "fmi2NewDiscreteStates, fmi2GetReal, fmi2EnterContinuousTimeMode",
         f"{me_event:.1f} ns",
         f"{me_event / floor:.2f}x the floor's three calls; "
         f"{instructions['fmu_me_event']:.0f} instructions"),
        ("the floor: the revised model alone behind the same three C functions, same calls",
         f"{floor:.1f} ns", f"1x; {instructions['floor']:.0f} instructions"),
        *((f"the checked floor, {ts}: the floor's valve with the FMU's checks and nothing else "
           "(benches/floor/src/checked.rs)", f"{instructions[loop]:.0f} instructions",
           f"{ratio(loop):.2f}x the floor's instructions; timed in the interleaved rows")
          for loop, ts in (("checked_floor_ts_0", "Ts = 0"),
                           ("checked_floor_ts_default", "default Ts, h = Ts"))),
        *((f"`{name}` alone", f"{ns:.1f} ns", "") for name, ns in calls.items()),
        ("an hour at Ts = 0.01 s in one fmi2DoStep, OP held (fixed point)",
         f"{held / 1e3:.2f} µs", "instantiate and initialise included"),
        ("an hour at Ts = 0.01 s in one fmi2DoStep, OP varying (input derivative)",
         f"{varying / 1e6:.2f} ms", f"{varying / 360_000:.1f} ns per sample, 360,000 samples"),
        ("heap memory of one initialised instance",
         f"{instances['heap_bytes_per_instance']:.0f} bytes",
         f"mallinfo2 over {instances['instances']:,} live instances"),
        ("instantiate and free 10,000 instances",
         f"{instances['instantiate_and_free_seconds'] * 1e3:.2f} ms",
         f"{instances['per_instance_microseconds']:.3f} µs each"),
        (f"fmpy `simulate_fmu`, the 15 ISA cases ({fmpy['samples']:,} steps), StictionValve",
         f"{fmpy['rust_seconds']:.2f} s", "best of 3"),
        ("the same with the revised model as a pythonfmu FMU",
         f"{fmpy['pythonfmu_seconds']:.2f} s",
         f"{fmpy['pythonfmu_over_rust']:.2f}x StictionValve; same MV: {fmpy['same_mv']}"),
        *((f"`stictionvalve.simulate`, model {model}, {batch['samples']:,} samples",
           f"{rate / 1e6:.0f} M samples/s", "best of 5, numpy in and out")
          for model, rate in batch["per_second"].items()),
        *((f"`stictionvalve sweep --engine {run['engine']}`, {run['workers']} worker"
           f"{'s' if run['workers'] > 1 else ''} (LocalCluster), {sweep['samples']:,} samples a "
           "loop",
           f"{run['loops_per_second']:.1f} loops/s",
           f"{run['loops']} loops, Parquet written; worker memory {run['worker_rss_mb']:.0f} MB "
           f"(peak {run['worker_peak_rss_mb']:.0f} MB); cluster start "
           f"{run['cluster_start_seconds']:.1f} s apart")
          for run in sweep["runs"]),
    ]
    interleaved = json.loads((OUT / "interleaved.json").read_text())
    rows += [
        (f"`{loop}`, the least of {interleaved['rounds']} interleaved runs of "
         f"{interleaved['samples_per_run']:,} samples (one core)", f"{f['least']:.1f} ns",
         f"{f['ratio_least']:.2f}x the floor; third least {f['ratio_third_least']:.2f}x, "
         f"median {f['ratio_median']:.2f}x")
        for loop, f in interleaved["loops"].items()
    ]
    lines = ["| what | figure | note |", "|---|---|---|"]
    lines += [f"| {what} | {figure} | {note} |" for what, figure, note in rows]
    table = "\n".join(lines)
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / "summary.md").write_text(table + "\n")
    print(table)


if __name__ == "__main__":
    sys.exit(main())
