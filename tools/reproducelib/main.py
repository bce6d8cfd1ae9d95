"""Command line of tools/reproduce-paper."""

import argparse
import os
import sys
import time

from . import jobs as J

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.realpath(__file__))))


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        self.print_usage(sys.stderr)
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        sys.exit(2)


def build_parser():
    p = _Parser(prog="reproduce-paper",
                description="Regenerates the figures and stated numbers of Ervin & Wickert (2007).")
    p.add_argument("--out", default=os.path.join(ROOT, "docs", "paper"),
                   help="folder for the PNGs and the table (default docs/paper)")
    p.add_argument("--quick", action="store_true",
                   help="coarser frequency grids (about 2-3 minutes; same figures and table)")
    p.add_argument("--data", default=None,
                   help="folder for the HDF5 files (default build-paper/ or build-paper-quick/)")
    p.add_argument("--vibrosweep", default=None,
                   help="the vibrosweep binary (default $VIBROSWEEP, then build/vibrosweep)")
    p.add_argument("--threads", type=int, default=None,
                   help="OpenMP threads per run (default: vibrosweep's, all cores)")
    p.add_argument("--reuse", action="store_true",
                   help="skip runs whose HDF5 file exists from the identical command")
    p.add_argument("--only-figures", action="store_true",
                   help="with --reuse: fail instead of running anything missing")
    return p


def main(argv=None):
    args = build_parser().parse_args(argv)
    t_start = time.monotonic()
    data = args.data or os.path.join(ROOT, "build-paper-quick" if args.quick else "build-paper")
    out = os.path.abspath(args.out)
    try:
        os.makedirs(out, exist_ok=True)
        binary = J.find_binary(args.vibrosweep, ROOT)
    except (OSError, J.RunError) as exc:
        print(f"reproduce-paper: error: {exc}", file=sys.stderr)
        return 2
    # Imported late: matplotlib start-up is not needed for --help or a missing binary.
    from . import figures, measure, report

    log_lines = []

    def log(text):
        print(text, flush=True)
        log_lines.append(text)

    runner = J.Runner(binary, data, threads=args.threads, reuse=args.reuse, log=log)
    plan = J.plan(quick=args.quick)
    total = sum(j.lane_periods for j in plan)
    log(f"reproduce-paper: {len(plan)} runs ({total / 1e6:.1f} M lane-periods), "
        f"{'quick' if args.quick else 'full'} grids, binary {binary}")
    log(f"  data: {data}   figures and table: {out}")
    done = {}
    try:
        for job in plan:
            if args.only_figures:
                runner.reuse = True
            done[job.name] = runner.run(job)
            if args.only_figures and not done[job.name].reused:
                raise J.RunError(f"{job.name}: not reusable (--only-figures)")
        t0 = time.monotonic()
        cross = measure.antisymmetric_crossing(runner)
        log(f"  {time.monotonic() - t0:6.1f} s crossing  k where the antisymmetric S1 mode becomes "
            "the lowest (bisection on `modes --json`)")
    except J.RunError as exc:
        print(f"reproduce-paper: error: {exc}", file=sys.stderr)
        return 1
    t_runs = time.monotonic() - t_start

    t0 = time.monotonic()
    files = {name: job.out for name, job in done.items()}
    files.update(cross)
    rows = measure.measure_all(files)
    t_measure = time.monotonic() - t0
    log(f"  {t_measure:6.1f} s measurements ({len(rows)} rows)")

    t0 = time.monotonic()
    pictures = figures.make_all(files, out, rows, log=log)
    t_fig = time.monotonic() - t0
    log(f"  {t_fig:6.1f} s figures ({len(pictures)} PNGs)")

    wall = time.monotonic() - t_start
    # The table inside docs/paper-reproduction.md follows only runs into the default folder.
    default_out = os.path.abspath(os.path.join(ROOT, "docs", "paper"))
    doc = os.path.join(ROOT, "docs", "paper-reproduction.md") if out == default_out else None
    report.write(out, rows, pictures, plan, quick=args.quick, binary=binary,
                 timings=dict(runs=t_runs, measure=t_measure, figures=t_fig, wall=wall),
                 log_lines=log_lines, doc=doc)
    log(f"reproduce-paper: done in {wall:.0f} s (runs {t_runs:.0f} s, figures {t_fig:.0f} s); "
        f"table: {os.path.join(out, 'table.md')}")
    return 0
