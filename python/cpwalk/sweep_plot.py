#!/usr/bin/python3
"""Polar plots of a cpwalk push-recovery sweep directory (``cells.csv``, docs/sweep.md).

Usage::

    /usr/bin/python3 python/cpwalk/sweep_plot.py SWEEP_DIR [--format png|svg|pdf] [--out OUTDIR]

Writes one figure per push phase into OUTDIR (default: SWEEP_DIR) and prints their paths, one
per line: ``sweep_phase<i>.<fmt>``, a polar plot of the largest survived impulse (N·s) against
the push direction (world frame, 0° = forward, counter-clockwise) with the cell's three LIPM
capturability bounds (free timing, the headline; the timing the controller can use; fixed
timing), one set of curves per simulator and mode found in ``cells.csv``.

A missing or malformed ``cells.csv`` exits with status 2 and a message naming the file.

Like ``cpwalk.plot``, the module never imports ``matplotlib.pyplot`` (figures are rendered with
``matplotlib.figure.Figure`` and the Agg canvas). Entry points: :func:`load_cells`,
:func:`plot_sweep`, :func:`main`.
"""

import os
import sys

if __name__ == "__main__":
    _here = os.path.dirname(os.path.abspath(__file__))
    sys.path[:] = [p for p in sys.path if os.path.abspath(p or os.curdir) != _here]

import argparse
import csv
import math

FORMATS = ("png", "svg", "pdf")
REQUIRED = ("sim", "mode", "direction_deg", "phase_index", "phase", "time_left",
            "survived_impulse", "bound_impulse", "ratio", "usable_bound_impulse",
            "free_bound_impulse", "free_ratio")
NUMBERS = ("direction_deg", "phase", "time_left", "survived_impulse", "bound_impulse", "ratio",
           "usable_bound_impulse", "free_bound_impulse", "free_ratio")
# The three references (docs/sweep.md): column, legend, line style.
BOUNDS = (("free_bound_impulse", "bound, free timing (headline)", "-"),
          ("usable_bound_impulse", "bound, timing the controller can use", "--"),
          ("bound_impulse", "bound, fixed timing", ":"))


class SweepError(Exception):
    """A missing or malformed sweep directory."""


def load_cells(sweep_dir):
    """The rows of SWEEP_DIR/cells.csv as dicts with numbers converted; raises SweepError."""
    path = os.path.join(sweep_dir, "cells.csv")
    if not os.path.isfile(path):
        raise SweepError(f"{path}: no such file")
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        missing = [c for c in REQUIRED if c not in (reader.fieldnames or [])]
        if missing:
            raise SweepError(f"{path}: missing columns {', '.join(missing)}")
        rows = []
        for i, r in enumerate(reader, start=2):
            try:
                for k in NUMBERS:
                    r[k] = float(r[k])
                r["phase_index"] = int(r["phase_index"])
            except (TypeError, ValueError) as e:
                raise SweepError(f"{path}:{i}: {e}") from None
            rows.append(r)
    return rows


def plot_sweep(sweep_dir, fmt="png", out_dir=None):
    """Draws one polar figure per phase; returns the written paths."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    rows = load_cells(sweep_dir)
    out_dir = out_dir or sweep_dir
    os.makedirs(out_dir, exist_ok=True)
    groups = sorted({(r["sim"], r["mode"]) for r in rows})
    colours = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown"]
    paths = []
    for phase in sorted({r["phase_index"] for r in rows}):
        fig = Figure(figsize=(6.4, 6.4))
        FigureCanvasAgg(fig)
        ax = fig.add_subplot(111, projection="polar")
        title_phase = None
        for gi, (sim, mode) in enumerate(groups):
            cells = sorted((r for r in rows if r["sim"] == sim and r["mode"] == mode
                            and r["phase_index"] == phase), key=lambda r: r["direction_deg"])
            if not cells:
                continue
            title_phase = cells[0]
            th = [math.radians(r["direction_deg"]) for r in cells]
            th.append(th[0])
            surv = [r["survived_impulse"] for r in cells] + [cells[0]["survived_impulse"]]
            ratios = [r["free_ratio"] for r in cells if math.isfinite(r["free_ratio"])]
            mean = sum(ratios) / len(ratios) if ratios else float("nan")
            c = colours[gi % len(colours)]
            ax.plot(th, surv, "-o", color=c, ms=4,
                    label=f"{sim} {mode}: survived (mean ratio to the free-timing bound "
                          f"{mean:.2f})")
            for column, name, style in BOUNDS:
                bound = [max(0.0, r[column]) for r in cells]
                bound.append(bound[0])
                ax.plot(th, bound, style, color=c, lw=1.2, label=f"{sim} {mode}: LIPM {name}")
        if title_phase is not None:
            ax.set_title(f"push at phase {title_phase['phase']:.3f} of the step "
                         f"({title_phase['time_left']:.3f} s left), impulse in N·s", fontsize=10)
        ax.set_theta_zero_location("N")  # forward (world +x) up
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.06), fontsize=8, ncol=1)
        fig.tight_layout()
        p = os.path.join(out_dir, f"sweep_phase{phase}.{fmt}")
        fig.savefig(p)
        paths.append(p)
    return paths


def main(argv=None):
    """Command-line entry point; returns the exit status."""
    parser = argparse.ArgumentParser(description="Polar plots of a cpwalk sweep directory")
    parser.add_argument("sweep_dir", metavar="SWEEP_DIR", help="directory with cells.csv")
    parser.add_argument("--format", choices=FORMATS, default="png", help="output format (png)")
    parser.add_argument("--out", metavar="OUTDIR", default=None, help="where to write")
    args = parser.parse_args(argv)
    try:
        for p in plot_sweep(args.sweep_dir, args.format, args.out):
            print(p)
    except SweepError as e:
        print(f"sweep_plot: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
