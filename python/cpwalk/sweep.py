#!/usr/bin/python3
"""Push-recovery sweeps (docs/sweep.md) from Python: on local threads or on Dask distributed.

Usage::

    cpwalk.sweep.run("scenarios/sweep/default.yaml", "out/sw")                 # local threads
    cpwalk.sweep.run(config, "out/sw", client=dask.distributed.Client(address))  # a cluster

    PYTHONPATH=build/python /usr/bin/python3 -m cpwalk.sweep --scheduler tcp://HOST:PORT \\
        --out DIR [--sim lipm|mujoco] [--directions N] [--phases N] [--walking] [CONFIG.yaml]

``cpwalk sweep --scheduler tcp://HOST:PORT ...`` runs this module with the same options.

Each cell of the grid is one task (``sweep_evaluate_cell``: the cell's unpushed run and its
bisection, in C++, on the worker). The settings travel in each task as YAML text (the sweep file
with every default and the whole base scenario), so workers need no sweep or scenario file; a
result comes back pickled as a full-precision cells.csv row. Results are written as they
complete by the same C++ writer as ``cpwalk sweep`` (``SweepOutput``: cells.csv, replay/,
summary.json), so the files have one format and the rows are those of a local run of the same
grid (all columns but ``wall_s``; the row order is the completion order, as locally with more
than one job). Cells already in ``DIR/cells.csv`` are not run again: after the driver stops (a
worker lost too often, Ctrl-C) the same call resumes. A worker that dies mid-run costs only its
running cells, which the scheduler gives to another worker.
"""

import argparse
import json
import os
import sys

if __name__ == "__main__":
    _here = os.path.dirname(os.path.abspath(__file__))
    sys.path[:] = [p for p in sys.path if os.path.abspath(p or os.curdir) != _here]

from cpwalk import _cpwalk

__all__ = ["run", "evaluate_cell", "main"]

_OVERRIDES = ("directions", "phases", "walking", "walking_speed", "jobs")


def evaluate_cell(settings_yaml, sim, index):
    """One Dask task: measures cell ``index`` (grid order) of the settings; a SweepCellResult."""
    return _cpwalk.sweep_evaluate_cell(settings_yaml, sim, index)


def _run_distributed(client, output, settings_yaml, sim, progress):
    from distributed import as_completed
    from dask.base import tokenize

    pending = output.pending()
    token = tokenize(settings_yaml, sim)
    futures = [client.submit(evaluate_cell, settings_yaml, sim, i, key=f"cpwalk-cell-{token}-{i}",
                             pure=False)
               for i in pending]
    done = 0
    try:
        for future in as_completed(futures):
            output.add(future.result())
            done += 1
            if progress:
                progress(done, len(pending))
    finally:
        client.cancel([f for f in futures if not f.done()])
    return done


def run(config=None, out=None, *, client=None, sim="lipm", restart=False, plot=True,
        fmt="png", progress=None, **overrides):
    """Runs a sweep into ``out`` and returns its summary (summary.json as a dict).

    config: None (defaults), a sweep file path or a dict of its keys; ``overrides``: sweep keys
    over it (``directions``, ``phases``, ``walking``, ``jobs``, ...). client: a
    ``dask.distributed.Client`` (each cell a task) or None (local threads, ``jobs`` of them, as
    ``cpwalk sweep``). restart: discard the cells already in ``out``. plot: draw the polar plots.
    progress: called as progress(done, pending) after each cell of a distributed run.
    """
    if out is None:
        raise TypeError("cpwalk.sweep.run: out (the output directory) is required")
    settings_yaml = _cpwalk.sweep_settings(config, sim, {k: v for k, v in overrides.items()
                                                         if v is not None})
    output = _cpwalk.SweepOutput(os.fspath(out), settings_yaml, sim, restart)
    try:
        if client is None:
            output.run_local()
        else:
            _run_distributed(client, output, settings_yaml, sim, progress)
    finally:
        output.write_summary()
    if plot and output.cells:
        from cpwalk import sweep_plot
        sweep_plot.plot_sweep(os.fspath(out), fmt)
    with open(os.path.join(os.fspath(out), "summary.json")) as f:
        return json.load(f)


def _parser():
    p = argparse.ArgumentParser(prog="python3 -m cpwalk.sweep", description=__doc__.split("\n")[0])
    p.add_argument("config", nargs="?", help="sweep settings YAML (default: built-in defaults)")
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--scheduler", help="Dask scheduler address (tcp://HOST:PORT); else local")
    p.add_argument("--sim", default="lipm", choices=("lipm", "mujoco"))
    p.add_argument("--directions", type=int)
    p.add_argument("--phases", type=int)
    p.add_argument("--walking", action="store_true", default=None)
    p.add_argument("--walking-speed", type=float, help="m/s; implies --walking")
    p.add_argument("--jobs", "-j", type=int)
    p.add_argument("--restart", action="store_true")
    p.add_argument("--no-plot", action="store_true")
    p.add_argument("--format", default="png", choices=("png", "svg", "pdf"))
    p.add_argument("--quiet", "-q", action="store_true")
    return p


def main(argv=None):
    a = _parser().parse_args(argv)
    if a.walking_speed is not None:
        a.walking = True
    client = None
    if a.scheduler:
        from distributed import Client
        client = Client(a.scheduler)

    def progress(done, total):
        if not a.quiet and sys.stderr.isatty():
            print(f"\r\033[Ksweep {a.sim}: {done}/{total} cells", end="", file=sys.stderr)

    try:
        summary = run(a.config, a.out, client=client, sim=a.sim, restart=a.restart,
                      plot=not a.no_plot, fmt=a.format, progress=progress,
                      **{k: getattr(a, k) for k in _OVERRIDES})
    except _cpwalk.ConfigError as e:
        print(f"cpwalk: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted: run the same command again to measure the remaining cells",
              file=sys.stderr)
        return 130
    finally:
        if client is not None:
            client.close()
    if a.quiet:
        print(a.out)
    else:
        print(f"done: outputs in {a.out}/cells.csv, {a.out}/summary.json")
        for group, s in summary.items():
            print(f"  {group}: {s['cells']} cells, mean ratio to the free-timing bound "
                  f"{s['free_mean_ratio']} (usable timing {s['usable_mean_ratio']}, fixed "
                  f"{s['mean_ratio']})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
