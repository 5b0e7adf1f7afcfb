"""StictionValve's command: `fit` estimates a valve's friction from a record, `sweep` writes a
labelled dataset of sticky closed loops, `detect` tells whether a plant record's valve sticks
(`stictionvalve.detection.command`).

`stictionvalve fit FILE --op OP (--mv MV | --pv PV [--ts TS] [--process P] [--gain-sign 1|-1])
[--model M] [--plot PNG]`:
fs and fd from an OP-MV record, or S, J, the process and its noise from a closed-loop OP-PV
record, in a
CSV or Parquet file (pandas reads either), printed with the loss, and the loss over S and J
drawn as a contour map. With `--mv` and `--model all` every model is fitted and the ones the
record cannot tell apart are named. Exit status 2 with a message for a record that cannot tell
fs (OP never moving, MV never breaking away, too short, missing columns)."""

import argparse
import sys
from pathlib import Path


def read_record(table, path, op_column, other_column):
    from .table import numeric_column

    return (numeric_column(table, path, op_column, "OP"),
            numeric_column(table, path, other_column, other_column))


def contour(fit, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    fig, ax = plt.subplots(figsize=(6, 5))
    levels = np.unique(np.quantile(fit.loss_grid, np.linspace(0, 1, 25)))
    if len(levels) >= 2:
        shown = ax.contourf(fit.j_grid, fit.s_grid, np.log10(fit.loss_grid + 1e-12),
                            levels=np.log10(levels + 1e-12), cmap="viridis")
        fig.colorbar(shown, label="log10 loss (mean squared MV error, %²)")
    else:  # a flat loss (the record cannot tell S and J): nothing to contour
        ax.text(0.5, 0.5, "the loss is the same everywhere", ha="center",
                transform=ax.transAxes)
    ax.plot([fit.J], [fit.S], "r+", markersize=14, label=f"fit: S = {fit.S:.3f}, J = {fit.J:.3f}")
    ax.set_xlabel("J = fs - fd (% of travel)")
    ax.set_ylabel("S = fs + fd (% of travel)")
    ax.set_title(f"{getattr(fit, 'model', 'revised')}: fs = {fit.fs:.3f} %, fd = {fit.fd:.3f} %")
    ax.legend(loc="upper right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def draw_map(fit, plot):
    """The loss map, or one line on stderr when it cannot be drawn: a figure never ends the
    command."""
    try:
        contour(fit, plot)
        print(f"loss map: {plot}")
    except Exception as error:  # noqa: BLE001 - the estimate printed above stands
        first = str(error).splitlines()[0] if str(error) else type(error).__name__
        print(f"stictionvalve fit: the loss map {plot} was not written: {first}",
              file=sys.stderr)


LONG_RECORD = 20_000


def _thinned(args, *columns):
    """The columns with one sample in --every kept; a long record is said up front."""
    every, samples = args.every, len(columns[0])
    if every < 1:
        raise ValueError(f"--every {every} must be at least 1")
    if samples > LONG_RECORD * every:
        print(f"stictionvalve fit: {args.file} has {samples} samples; the fit takes about "
              f"{samples / 2000:.0f} s or more. --every N keeps one sample in N",
              file=sys.stderr)
    return [column[::every] for column in columns]


def _sample_period(args, table):
    """The PV record's sample period: --ts, or the step of the --time column."""
    if args.time:
        from .detection.record import regular_grid, seconds_of
        from .table import time_column

        stamps, read = time_column(table, args.file, args.time)
        if read:
            print(f"stictionvalve fit: {args.file}: {read}", file=sys.stderr)
        seconds = seconds_of(stamps)
        quality = []
        ts, _ = regular_grid(seconds, [], quality)
        if quality:
            raise ValueError(f"{args.file}: {quality[0].note.split(':')[0]}: the fit needs "
                             "evenly spaced samples (`stictionvalve detect` resamples)")
        return ts
    if args.ts is None:
        raise ValueError("with --pv, give the sample period (--ts) or the time column (--time)")
    return args.ts


def fit_command(args):
    from . import MODELS, compare_models, fit_loop, fit_valve
    from .loop import DETERMINED_WITHIN
    from .table import lines_under_header_note, read_table

    table = read_table(args.file)
    skipped = lines_under_header_note(table)
    if skipped:
        print(f"stictionvalve fit: {args.file}: {skipped}", file=sys.stderr)
    if args.pv:
        if args.model == "all":
            raise ValueError("--model all compares the valve models on an OP-MV record (--mv); "
                             "with --pv give one model")
        ts = _sample_period(args, table) * args.every
        op, pv = _thinned(args, *read_record(table, args.file, args.op, args.pv))
        model = args.model
        fit = fit_loop(op, pv, ts, model=model, process=args.process,
                       gain_sign=args.gain_sign)
        print(f"{model}: S = {fit.S:.4f} %, J = {fit.J:.4f} % (fs = {fit.fs:.4f} %, fd = "
              f"{fit.fd:.4f} %), loss = {fit.loss:.6g} (a linear valve: {fit.linear_loss:.6g})")
        if fit.process == "integrating":
            print(f"process: integrating, {fit.b / ts:.4g} PV/s per % of MV, dead time "
                  f"{fit.delay * ts:g} s")
        else:
            print(f"process: gain {fit.gain:.4g} PV/%, time constant "
                  f"{fit.time_constant_samples * ts:.4g} s, dead time {fit.delay * ts:g} s")
        print(f"noise: moving-average term {fit.c:.2f} (0: a load, towards -1: measurement noise)")
        if not fit.oscillates:
            print("the loop shows no clear stick-slip: S and J are not well determined")
        elif not fit.determined:
            print(f"S is not pinned down: moved {100 * DETERMINED_WITHIN:g} % either way, it "
                  "fits about as well")
        draw_map(fit, args.plot or Path(args.file).with_suffix(".loss.png"))
        return
    op, mv = _thinned(args, *read_record(table, args.file, args.op, args.mv))
    if args.model == "all":
        comparison = compare_models(op, mv)
        for model in MODELS:
            fit = comparison.fits[model]
            print(f"{model:10s} fs = {fit.fs:.4f} %  fd = {fit.fd:.4f} %  loss = {fit.loss:.6g}")
        for group in comparison.indistinguishable:
            print(f"the record cannot tell {', '.join(group)} apart (same loss)")
        fit = comparison.best()
    else:
        fit = fit_valve(op, mv, model=args.model)
        print(f"{fit.model}: fs = {fit.fs:.4f} %, fd = {fit.fd:.4f} % (S = {fit.S:.4f}, "
              f"J = {fit.J:.4f}), loss = {fit.loss:.6g} (mean squared MV error, %²)")
        if not fit.determined:
            print("the record does not pin fs down to 0.5 % of travel (too few break-aways): "
                  "other fs, fd fit as well")
    draw_map(fit, args.plot or Path(args.file).with_suffix(".loss.png"))


# A sweep in which more loops than this share fail exits 1: the dataset is not what was asked.
FAILED_SHARE = 0.05


def sweep_command(args):
    import logging

    from .dataset import Settings, run

    if not args.verbose:  # this process's Dask lines ("Couldn't gather keys" on Ctrl-C)
        logging.getLogger("distributed").setLevel(logging.CRITICAL)

    settings = Settings(loops=args.loops, seed=args.seed, samples=args.samples,
                        partition_size=args.partition_size, engine=args.engine,
                        fmu=str(Path(args.fmu).resolve()) if args.engine == "fmu" else "",
                        every=args.every, compression=args.compression, quantum=args.quantum,
                        cascade=args.cascade, external=args.external,
                        external_shape=args.external_shape, fault=args.fault or "",
                        lag=args.lag)
    try:
        outcome = run(settings, args.out, scheduler=args.scheduler, workers=args.workers,
                      progress=not args.quiet, verbose=args.verbose)
    except KeyboardInterrupt:
        print(f"\nstictionvalve sweep: interrupted; the partitions written stay in {args.out}, "
              "and the same command again goes on from them", file=sys.stderr)
        return 130
    print(f"{args.out}: {outcome.loops} loops in {outcome.partitions} partitions "
          f"({outcome.skipped} already written), {outcome.failed} failed, "
          f"{outcome.seconds:.1f} s")
    for partition, reason in sorted(outcome.redone.items()):
        print(f"partition {partition} was damaged ({reason}): redone", file=sys.stderr)
    for partition, reason in sorted(outcome.unwritten.items()):
        print(f"partition {partition} not written: {reason}", file=sys.stderr)
    if outcome.unwritten:
        print("the same command again does the partitions not written", file=sys.stderr)
        return 1
    if outcome.failed > FAILED_SHARE * outcome.loops:
        print(f"stictionvalve sweep: {outcome.failed} of {outcome.loops} loops failed (more "
              f"than {FAILED_SHARE:.0%}); their reasons are in the labels' 'reason' column",
              file=sys.stderr)
        return 1
    return 0


# The extra each command needs, and the modules of it the command imports.
COMMAND_EXTRAS = {"fit": ("fit",), "detect": ("fit",), "sweep": ("sweep",)}


def parser():
    """The `stictionvalve` command's parser, and the detect command's runner (None when the
    [fit] extra is missing). The documentation's CLI reference is written from it."""
    from . import MODELS, PROCESSES

    root = argparse.ArgumentParser(prog="stictionvalve", description=__doc__.split("\n\n")[0])
    commands = root.add_subparsers(dest="command", required=True)
    fit = commands.add_parser("fit", help="fs and fd from an OP-MV record (or S, J from OP-PV)")
    fit.add_argument("file", help="CSV or Parquet file")
    fit.add_argument("--op", required=True, help="the OP column (%% of travel)")
    record = fit.add_mutually_exclusive_group(required=True)
    record.add_argument("--mv", help="the MV column (%% of travel): fit_valve")
    record.add_argument("--pv", help="the PV column, a closed loop without MV: fit_loop")
    timing = fit.add_mutually_exclusive_group()
    timing.add_argument("--ts", type=float, help="the sample period with --pv, s")
    timing.add_argument("--time", help="the time column with --pv (seconds or time stamps)")
    fit.add_argument("--every", type=int, default=1,
                     help="keep one sample in N (a long record fits N times faster)")
    fit.add_argument("--model", default="revised", choices=[*MODELS, "all"])
    fit.add_argument("--process", choices=PROCESSES,
                     help="with --pv: the process type (default: the better fit of the two)")
    fit.add_argument("--gain-sign", type=int, choices=[1, -1],
                     help="with --pv: 1 when opening the valve raises PV, -1 when it lowers it "
                          "(default: read from the record)")
    fit.add_argument("--plot", help="the contour map's PNG (default: FILE.loss.png)")
    sweep = commands.add_parser(
        "sweep", help="a labelled dataset of sticky closed loops (Parquet, on Dask)",
        description="N closed loops drawn from the documented distribution "
                    "(stictionvalve.dataset.distribution), simulated and labelled, written as "
                    "partitioned Parquet: DIR/traces, DIR/labels. The same seed gives the same "
                    "bytes; a second run into DIR resumes the first.")
    sweep.add_argument("--loops", type=int, required=True, help="how many loops")
    sweep.add_argument("--seed", type=int, required=True, help="the sweep's seed")
    sweep.add_argument("--out", required=True, help="the output directory")
    sweep.add_argument("--samples", type=int, default=8000, help="samples a loop (Ts = 1 s)")
    sweep.add_argument("--partition-size", type=int, default=100, help="loops a partition")
    sweep.add_argument("--engine", choices=["native", "fmu"], default="native",
                       help="the Rust core (default) or the FMU through fmpy")
    sweep.add_argument("--fmu", default="target/fmu/StictionValve.fmu",
                       help="the FMU for --engine fmu")
    sweep.add_argument("--scheduler", help="an existing Dask scheduler (default: a LocalCluster)")
    sweep.add_argument("--workers", type=int, default=2, help="the LocalCluster's workers")
    sweep.add_argument("--quiet", action="store_true", help="no progress bar")
    sweep.add_argument("--verbose", action="store_true",
                       help="show Dask's own log lines (kept out of the terminal by default)")
    plant = sweep.add_argument_group(
        "plant artefacts", "each loop read as a historian would (stictionvalve.dataset.plant; "
        "native engine; labels from PV before the artefacts)")
    plant.add_argument("--every", type=int, default=1,
                       help="keep one sample in N (1-60 s sampling of the 1 s loop)")
    plant.add_argument("--compression", type=float, default=0.0,
                       help="dead-band compression, a share of the signal's standard deviation")
    plant.add_argument("--quantum", type=float, default=0.0, help="PV rounded to this step")
    plant.add_argument("--cascade", action="store_true",
                       help="a set point that moves on every sample (a cascade secondary)")
    plant.add_argument("--external", type=float, default=0.0,
                       help="an outside oscillating load of this amplitude (%% of travel)")
    plant.add_argument("--external-shape", choices=["sine", "triangle", "square"],
                       default="sine", help="the outside load's wave (square: an upstream "
                       "sticky valve's slips, through a lag)")
    plant.add_argument("--fault", choices=["dead", "frozen"], help="a sensor fault on PV")
    plant.add_argument("--lag", type=float, default=0.0,
                       help="a first-order lag of this many seconds between the process and PV "
                       "(a transmitter's damping, a second tank): a second-order loop")
    from .extras import MissingExtra

    try:
        from .detection import command as detect_command

        detect_command.add_parser(commands)
        detect = detect_command.run
    except MissingExtra:  # said when the command runs; the other commands still work
        commands.add_parser("detect", help="needs the [fit] extra").add_argument(
            "arguments", nargs=argparse.REMAINDER)
        detect = None
    return root, detect


def main(argv=None):
    from .extras import MissingExtra, require

    command_parser, detect = parser()
    args = command_parser.parse_args(argv)
    command = {"fit": fit_command, "sweep": sweep_command, "detect": detect}[args.command]

    try:
        require(*COMMAND_EXTRAS[args.command], "the command")
        if args.command == "sweep" and args.engine == "fmu":
            require("fmu", "--engine fmu")
        return command(args) or 0
    except MissingExtra as e:
        print(f"stictionvalve {args.command}: {e}", file=sys.stderr)
        return 2
    except (ValueError, FileNotFoundError, IsADirectoryError, PermissionError) as e:
        print(f"stictionvalve {args.command}: {e}", file=sys.stderr)
        return 2
    except OSError as e:  # a read-only or full output folder, a vanished file
        print(f"stictionvalve {args.command}: {e.strerror or e}: {e.filename or ''}",
              file=sys.stderr)
        return 2
    except Exception as e:  # noqa: BLE001 - a bug still ends in one line, not a traceback
        first = str(e).splitlines()[0] if str(e) else ""
        print(f"stictionvalve {args.command}: failed ({type(e).__name__}: {first}); this is a "
              "bug of stictionvalve, please report it with the command and the file",
              file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
