#!/usr/bin/python3
"""Plots of a cpwalk run directory (``log.csv`` + ``summary.json``).

Usage::

    /usr/bin/python3 python/cpwalk/plot.py RUN_DIR [--format png|svg|pdf] [--out OUTDIR]

Writes four figures into OUTDIR (default: RUN_DIR) and prints their paths, one per line:

``cp_com_zmp.<fmt>``
    CP, CoM, ZMP reference and applied ZMP against time (x and y panels) with the support
    bounds (extent of the current support polygon on that axis) as a shaded band and pushes
    marked (cf. Fig. 4 of the paper).
``footprints.<fmt>``
    Top view: every footprint where a foot was placed, the ZMP reference / applied ZMP, CoM
    and CP paths, final planned landing poses and push arrows (cf. Fig. 5 of the paper).
``velocity.<fmt>``
    Velocity command (robot frame) against the stride-averaged CoM velocity expressed in the
    robot frame, and yaw-rate command against the measured yaw rate; feedback velocities
    (``fb_vx, fb_vy, fb_wz``) in an extra panel when the log has them.
``timing.<fmt>``
    Histogram of the controller cycle time with median / p99 lines.

A missing or malformed log exits with status 2 and a message naming the file and the problem.

The module is importable as ``cpwalk.plot`` without side effects: it never imports
``matplotlib.pyplot`` and never changes the matplotlib backend (figures are rendered with
``matplotlib.figure.Figure`` and the Agg canvas directly). Entry points: :func:`plot_run`,
:func:`load_run`, :func:`main`.
"""

import os
import sys

if __name__ == "__main__":
    # Run as a script, sys.path[0] is this package directory; drop it so that sibling modules
    # (e.g. compiled bindings added to the package later) can never shadow stdlib modules.
    _here = os.path.dirname(os.path.abspath(__file__))
    sys.path[:] = [p for p in sys.path if os.path.abspath(p or os.curdir) != _here]

import argparse
import csv
import json
import math

try:
    import numpy as np
except ImportError:  # pragma: no cover - reported by main()
    np = None

__all__ = [
    "REQUIRED_COLUMNS", "FEEDBACK_COLUMNS", "FIGURES", "LogError",
    "load_log", "load_summary", "load_run", "support_bounds", "landing_poses",
    "stride_averaged_velocity", "plot_cp_com_zmp", "plot_footprints", "plot_velocity",
    "plot_timing", "plot_run", "main",
]



def _log_columns_module():
    """The generated column table (columns.py next to this file; `cpwalk columns --python`),
    also when this file runs as a script (its directory is then not on sys.path)."""
    import importlib
    if __package__:
        return importlib.import_module(__package__ + ".columns")  # not the package's attributes
    import importlib.util
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "columns.py")
    spec = importlib.util.spec_from_file_location("_cpwalk_columns", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


#: Columns every log.csv has (from the C++ column table, include/cpwalk/sim/log_columns.hpp).
REQUIRED_COLUMNS = _log_columns_module().REQUIRED
#: Optional columns that are plotted when present (feedback velocity correction).
FEEDBACK_COLUMNS = ("fb_vx", "fb_vy", "fb_wz")
#: Figure base names, in the order they are written.
FIGURES = ("cp_com_zmp", "footprints", "velocity", "timing")
SUPPORT_LEFT, SUPPORT_RIGHT, SUPPORT_DOUBLE = 0, 1, 2
FORMATS = ("png", "svg", "pdf")

FIGSIZE = (10.0, 6.0)
DPI = 120

# Colours (colour-blind friendly "tab" palette).
C_CP = "tab:red"
C_COM = "black"
C_ZMP_REF = "tab:orange"
C_ZMP = "tab:green"
C_LEFT = "tab:blue"
C_RIGHT = "tab:red"
C_PUSH = "tab:purple"
C_FALL = "crimson"
C_CMD = "tab:gray"
C_MEAS = "tab:blue"


class LogError(Exception):
    """A run directory, log.csv or summary.json is missing or malformed."""


# --------------------------------------------------------------------------------------------
# Loading and validation
# --------------------------------------------------------------------------------------------

def _parse_number(cell):
    s = cell.strip()
    low = s.lower()
    if low == "true":
        return 1.0
    if low == "false":
        return 0.0
    return float(s)  # accepts "nan", "inf", "1e-3"; raises ValueError otherwise


def load_log(path):
    """Reads log.csv into a dict column name -> float ndarray.

    Only the required columns and the known optional ones (``fb_vx, fb_vy, fb_wz``) are parsed;
    unknown columns are ignored. Raises :class:`LogError` naming the file, line and column on
    any problem.
    """
    if not os.path.exists(path):
        raise LogError(f"{path}: file not found")
    if not os.path.isfile(path):
        raise LogError(f"{path}: not a regular file")
    wanted = list(REQUIRED_COLUMNS) + list(FEEDBACK_COLUMNS)
    try:
        with open(path, newline="", encoding="utf-8") as f:
            reader = csv.reader(f)
            header = next(reader, None)
            while header is not None and not any(c.strip() for c in header):
                header = next(reader, None)
            if header is None:
                raise LogError(f"{path}: empty file (no header row)")
            header = [h.strip() for h in header]
            if header and header[0].startswith("\ufeff"):
                header[0] = header[0][1:]
            index = {}
            for i, name in enumerate(header):
                if name in index and name in wanted:
                    raise LogError(f"{path}: duplicate column '{name}' in header")
                index.setdefault(name, i)
            missing = [c for c in REQUIRED_COLUMNS if c not in index]
            if missing:
                raise LogError(f"{path}: missing required column(s): {', '.join(missing)}")
            present = [c for c in wanted if c in index]
            data = {c: [] for c in present}
            ncols = len(header)
            for row in reader:
                if not row or not any(c.strip() for c in row):
                    continue  # blank line
                line = reader.line_num
                if len(row) != ncols:
                    raise LogError(f"{path}: line {line}: expected {ncols} fields (as in the "
                                   f"header), got {len(row)}")
                for c in present:
                    cell = row[index[c]]
                    try:
                        data[c].append(_parse_number(cell))
                    except ValueError:
                        raise LogError(f"{path}: line {line}, column '{c}': non-numeric value "
                                       f"{cell.strip()!r}") from None
    except LogError:
        raise
    except UnicodeDecodeError as e:
        raise LogError(f"{path}: not valid UTF-8 text ({e.reason} at byte {e.start})") from None
    except csv.Error as e:
        raise LogError(f"{path}: malformed CSV: {e}") from None
    except OSError as e:
        raise LogError(f"{path}: cannot read: {e.strerror or e}") from None

    log = {c: np.asarray(v, dtype=float) for c, v in data.items()}
    n = len(log["t"])
    if n == 0:
        raise LogError(f"{path}: no data rows after the header")
    t = log["t"]
    bad = np.flatnonzero(~np.isfinite(t))
    if bad.size:
        raise LogError(f"{path}: column 't': non-finite time in data row {bad[0] + 1}")
    back = np.flatnonzero(np.diff(t) < 0)
    if back.size:
        raise LogError(f"{path}: column 't': time goes backwards at data row {back[0] + 2} "
                       f"({t[back[0]]:g} -> {t[back[0] + 1]:g})")
    sup = log["support"]
    bad = np.flatnonzero(~np.isin(sup, (SUPPORT_LEFT, SUPPORT_RIGHT, SUPPORT_DOUBLE)))
    if bad.size:
        raise LogError(f"{path}: column 'support': value {sup[bad[0]]:g} in data row "
                       f"{bad[0] + 1} is not 0 (left), 1 (right) or 2 (double)")
    log["support"] = sup.astype(int)
    return log


def _is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _polygon(path, key, value):
    if not isinstance(value, list) or len(value) < 3:
        raise LogError(f"{path}: '{key}' must be a list of at least 3 [x, y] vertices")
    for i, v in enumerate(value):
        if not (isinstance(v, list) and len(v) == 2 and all(_is_number(c) for c in v)):
            raise LogError(f"{path}: '{key}'[{i}] must be a pair of finite numbers [x, y], "
                           f"got {json.dumps(v)}")
    poly = np.asarray(value, dtype=float)
    if np.ptp(poly[:, 0]) <= 0 or np.ptp(poly[:, 1]) <= 0:
        raise LogError(f"{path}: '{key}' is degenerate (zero extent)")
    return poly


def load_summary(path):
    """Reads and validates summary.json. Returns the dict with extra keys ``_sole_left``,
    ``_sole_right`` (vertex arrays), ``_pushes`` (normalised list) and ``_step_duration`` (the
    run's T_sp: ``step_duration``, a required key)."""
    if not os.path.exists(path):
        raise LogError(f"{path}: file not found")
    try:
        with open(path, encoding="utf-8") as f:
            s = json.load(f)
    except json.JSONDecodeError as e:
        raise LogError(f"{path}: invalid JSON: {e.msg} (line {e.lineno}, column {e.colno})") \
            from None
    except UnicodeDecodeError as e:
        raise LogError(f"{path}: not valid UTF-8 text ({e.reason})") from None
    except OSError as e:
        raise LogError(f"{path}: cannot read: {e.strerror or e}") from None
    if not isinstance(s, dict):
        raise LogError(f"{path}: top level must be a JSON object")
    missing = [k for k in ("scenario", "sim", "duration_s", "fallen", "steps", "sole_polygon",
                           "cycle_us", "step_duration") if k not in s]
    if missing:
        raise LogError(f"{path}: missing required key(s): {', '.join(missing)}")

    base = _polygon(path, "sole_polygon", s["sole_polygon"])
    s["_sole_left"] = (_polygon(path, "sole_polygon_left", s["sole_polygon_left"])
                       if s.get("sole_polygon_left") is not None else base)
    s["_sole_right"] = (_polygon(path, "sole_polygon_right", s["sole_polygon_right"])
                        if s.get("sole_polygon_right") is not None else base)

    cyc = s["cycle_us"]
    if not isinstance(cyc, dict):
        raise LogError(f"{path}: 'cycle_us' must be an object {{median, p99, max}}")
    for k in ("median", "p99", "max"):
        if k not in cyc:
            raise LogError(f"{path}: 'cycle_us' lacks '{k}'")
        if not (cyc[k] is None or _is_number(cyc[k])):
            raise LogError(f"{path}: 'cycle_us.{k}' must be a number, got {json.dumps(cyc[k])}")

    sd = s["step_duration"]  # T_sp of the run (summary.json always has it)
    if _is_number(sd) and sd > 0:
        s["_step_duration"] = float(sd)
    else:
        raise LogError(f"{path}: 'step_duration' must be a positive number, got {json.dumps(sd)}")

    pushes = s.get("pushes")
    out = []
    if pushes is not None:
        if not isinstance(pushes, list):
            raise LogError(f"{path}: 'pushes' must be a list")
        for i, p in enumerate(pushes):
            if not isinstance(p, dict):
                raise LogError(f"{path}: 'pushes'[{i}] must be an object {{t, impulse, duration}}")
            if not _is_number(p.get("t")):
                raise LogError(f"{path}: 'pushes'[{i}].t must be a number")
            imp = p.get("impulse")
            if not (isinstance(imp, list) and len(imp) in (2, 3)
                    and all(_is_number(c) for c in imp)):
                raise LogError(f"{path}: 'pushes'[{i}].impulse must be [Jx, Jy, Jz] numbers")
            dur = p.get("duration", 0.0)
            if not (_is_number(dur) and dur >= 0):
                raise LogError(f"{path}: 'pushes'[{i}].duration must be a non-negative number")
            imp = [float(c) for c in imp] + [0.0] * (3 - len(imp))
            out.append({"t": float(p["t"]), "impulse": imp, "duration": float(dur)})
    s["_pushes"] = out
    return s


def load_run(run_dir):
    """Loads ``(log, summary)`` from a run directory; raises :class:`LogError`."""
    if not os.path.exists(run_dir):
        raise LogError(f"{run_dir}: run directory does not exist")
    if not os.path.isdir(run_dir):
        raise LogError(f"{run_dir}: not a directory")
    log = load_log(os.path.join(run_dir, "log.csv"))
    summary = load_summary(os.path.join(run_dir, "summary.json"))
    return log, summary


# --------------------------------------------------------------------------------------------
# Derived quantities
# --------------------------------------------------------------------------------------------

def _sole_world_xy(poly, x, y, yaw):
    """World vertex coordinates (N×V arrays) of `poly` placed at poses (x, y, yaw) (length N)."""
    c, s = np.cos(yaw)[:, None], np.sin(yaw)[:, None]
    px, py = poly[None, :, 0], poly[None, :, 1]
    return x[:, None] + c * px - s * py, y[:, None] + s * px + c * py


def support_bounds(log, sole_left, sole_right):
    """Per-row extent of the current support polygon on the world x and y axes.

    The support polygon is the stance sole (support 0: left, 1: right) or the convex hull of
    both soles (support 2); the extent of a hull on an axis equals the extent of its vertices.
    Returns ``(x_lo, x_hi, y_lo, y_hi)`` arrays.
    """
    lx, ly = _sole_world_xy(sole_left, log["lfoot_x"], log["lfoot_y"], log["lfoot_yaw"])
    rx, ry = _sole_world_xy(sole_right, log["rfoot_x"], log["rfoot_y"], log["rfoot_yaw"])
    sup = log["support"]
    out = []
    for lv, rv in ((lx, rx), (ly, ry)):
        lo_l, hi_l = lv.min(axis=1), lv.max(axis=1)
        lo_r, hi_r = rv.min(axis=1), rv.max(axis=1)
        lo = np.where(sup == SUPPORT_LEFT, lo_l,
                      np.where(sup == SUPPORT_RIGHT, lo_r, np.minimum(lo_l, lo_r)))
        hi = np.where(sup == SUPPORT_LEFT, hi_l,
                      np.where(sup == SUPPORT_RIGHT, hi_r, np.maximum(hi_l, hi_r)))
        out += [lo, hi]
    return tuple(out)


def _wrap(a):
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def landing_poses(t, x, y, yaw, in_support, pos_tol=2e-3, yaw_tol=0.02):
    """Distinct poses at which a foot stood: a new footprint whenever the foot, while it is a
    support foot, is more than `pos_tol` m / `yaw_tol` rad away from the previous footprint.
    Returns a list of (t, x, y, yaw). Falls back to the first finite pose when the foot never
    supports."""
    poses = []
    last = None
    ok = np.isfinite(x) & np.isfinite(y) & np.isfinite(yaw)
    for i in np.flatnonzero(ok & in_support):
        p = (float(x[i]), float(y[i]), float(yaw[i]))
        if (last is None or math.hypot(p[0] - last[0], p[1] - last[1]) > pos_tol
                or abs(_wrap(p[2] - last[2])) > yaw_tol):
            poses.append((float(t[i]),) + p)
            last = p
    if not poses and ok.any():
        i = int(np.flatnonzero(ok)[0])
        poses.append((float(t[i]), float(x[i]), float(y[i]), float(yaw[i])))
    return poses


def _final_plans(log):
    """The planned landing pose at the end of each single-support phase:
    list of (t, x, y, yaw, swing_foot) with swing_foot 'left' / 'right'."""
    sup = log["support"]
    out = []
    n = len(sup)
    for i in range(n):
        if sup[i] == SUPPORT_DOUBLE or (i + 1 < n and sup[i + 1] == sup[i]):
            continue
        x, y, yaw = log["next_x"][i], log["next_y"][i], log["next_yaw"][i]
        if np.isfinite(x) and np.isfinite(y) and np.isfinite(yaw):
            swing = "right" if sup[i] == SUPPORT_LEFT else "left"
            out.append((float(log["t"][i]), float(x), float(y), float(yaw), swing))
    return out


def _fill_nan(t, v):
    ok = np.isfinite(v)
    if ok.all():
        return v
    if not ok.any():
        return np.zeros_like(v)
    return np.interp(t, t[ok], v[ok])


def stride_averaged_velocity(t, com_x, com_y, yaw, step_duration):
    """Stride-averaged CoM velocity in the robot frame and stride-averaged yaw rate.

    v(t) = R(ψ̄)ᵀ (c(t) − c(t − 2·T_sp)) / (2·T_sp), ψ̄ the mean (unwrapped) yaw over the
    window. Returns ``(valid, vx, vy, wz)``; rows with ``t − 2·T_sp`` before the log start are
    NaN and ``valid`` is False there.
    """
    w = 2.0 * step_duration
    tw = t - w
    valid = tw >= t[0] - 1e-9
    yu = np.unwrap(_fill_nan(t, yaw))
    # Mean yaw over [t − w, t] from the cumulative trapezoidal integral of ψ.
    integ = np.concatenate(([0.0], np.cumsum(0.5 * (yu[1:] + yu[:-1]) * np.diff(t))))
    ybar = (integ - np.interp(tw, t, integ)) / w
    dx = (com_x - np.interp(tw, t, com_x)) / w
    dy = (com_y - np.interp(tw, t, com_y)) / w
    c, s = np.cos(ybar), np.sin(ybar)
    vx = c * dx + s * dy
    vy = -s * dx + c * dy
    wz = (yu - np.interp(tw, t, yu)) / w
    for a in (vx, vy, wz):
        a[~valid] = np.nan
    return valid, vx, vy, wz


# --------------------------------------------------------------------------------------------
# Figures
# --------------------------------------------------------------------------------------------

def _new_figure(figsize=FIGSIZE):
    from matplotlib.figure import Figure
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    fig = Figure(figsize=figsize, dpi=DPI)
    FigureCanvasAgg(fig)
    return fig


def _run_label(summary):
    scen = summary.get("scenario")
    sim = summary.get("sim")
    parts = [str(scen) if scen not in (None, "") else "run"]
    if sim not in (None, ""):
        parts.append(f"[{sim}]")
    if summary.get("fallen") is True:
        parts.append("— FELL")
    return " ".join(parts)


def _fall_time(log):
    idx = np.flatnonzero(np.nan_to_num(log["fallen"]) > 0.5)
    return float(log["t"][idx[0]]) if idx.size else None


def _mark_events(ax, log, summary, label=True, text=False):
    """Vertical lines (and spans) at push times and at the fall time."""
    first = True
    for p in summary["_pushes"]:
        ax.axvline(p["t"], color=C_PUSH, lw=1.2, ls="-", alpha=0.85,
                   label="push" if (label and first) else None)
        if p["duration"] > 0:
            ax.axvspan(p["t"], p["t"] + p["duration"], color=C_PUSH, alpha=0.12, lw=0)
        if text:
            j = math.hypot(p["impulse"][0], p["impulse"][1])
            ax.annotate(f" {j:.3g} N·s", xy=(p["t"], 1.0), xycoords=("data", "axes fraction"),
                        xytext=(2, -2), textcoords="offset points", va="top", ha="left",
                        fontsize=8, color=C_PUSH)
        first = False
    tf = _fall_time(log)
    if tf is not None:
        ax.axvline(tf, color=C_FALL, lw=1.5, ls="--", label="fallen" if label else None)


def _legend_right(ax, **kw):
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        ax.legend(handles, labels, loc="upper left", bbox_to_anchor=(1.01, 1.0),
                  borderaxespad=0.0, fontsize=9, frameon=False, **kw)


def plot_cp_com_zmp(log, summary):
    """Fig. 4 style: CP, CoM, ZMP ref and applied ZMP against time, with support bounds."""
    fig = _new_figure()
    axes = fig.subplots(2, 1, sharex=True)
    t = log["t"]
    x_lo, x_hi, y_lo, y_hi = support_bounds(log, summary["_sole_left"], summary["_sole_right"])
    for ax, a, lo, hi in ((axes[0], "x", x_lo, x_hi), (axes[1], "y", y_lo, y_hi)):
        ax.fill_between(t, lo, hi, step="post", color="0.55", alpha=0.25, lw=0,
                        label="support bounds")
        ax.plot(t, log[f"zmp_ref_{a}"], color=C_ZMP_REF, lw=1.6, ls="--", label="ZMP reference")
        ax.plot(t, log[f"zmp_{a}"], color=C_ZMP, lw=1.0, alpha=0.9, label="ZMP applied")
        ax.plot(t, log[f"com_{a}"], color=C_COM, lw=1.6, label="CoM")
        ax.plot(t, log[f"cp_{a}"], color=C_CP, lw=1.3, label="CP")
        _mark_events(ax, log, summary, label=(a == "x"), text=(a == "x"))
        ax.set_ylabel(f"{a} (world) [m]")
        ax.grid(True, alpha=0.3)
    axes[1].set_xlabel("time [s]")
    axes[0].set_xlim(t[0], t[-1] if t[-1] > t[0] else t[0] + 1.0)
    axes[0].set_title("x axis", fontsize=10, loc="left")
    axes[1].set_title("y axis", fontsize=10, loc="left")
    _legend_right(axes[0])
    fig.suptitle(f"Capture point, CoM and ZMP — {_run_label(summary)}")
    fig.tight_layout()
    return fig


def plot_footprints(log, summary):
    """Fig. 5 style top view: footprints, ZMP/CoM/CP paths, planned landings, pushes."""
    from matplotlib.patches import Polygon, Patch
    from matplotlib.lines import Line2D
    fig = _new_figure()
    ax = fig.add_subplot(1, 1, 1)
    t = log["t"]
    sup = log["support"]
    handles = []
    xs, ys = [], []
    nsteps = {}
    for foot, col, poly, supp in (("left", C_LEFT, summary["_sole_left"], SUPPORT_LEFT),
                                  ("right", C_RIGHT, summary["_sole_right"], SUPPORT_RIGHT)):
        p = "lfoot" if foot == "left" else "rfoot"
        in_sup = (sup == supp) | (sup == SUPPORT_DOUBLE)
        poses = landing_poses(t, log[f"{p}_x"], log[f"{p}_y"], log[f"{p}_yaw"], in_sup)
        nsteps[foot] = len(poses)
        for (_, x, y, yaw) in poses:
            vx, vy = _sole_world_xy(poly, np.array([x]), np.array([y]), np.array([yaw]))
            verts = np.column_stack([vx[0], vy[0]])
            ax.add_patch(Polygon(verts, closed=True, facecolor=col, alpha=0.10, lw=0))
            ax.add_patch(Polygon(verts, closed=True, fill=False, edgecolor=col, lw=1.1))
            xs.extend(vx[0])
            ys.extend(vy[0])
        handles.append(Patch(facecolor=col, edgecolor=col, alpha=0.5,
                             label=f"{foot} footprints ({len(poses)})"))

    plans = _final_plans(log)
    if plans:
        for foot, col in (("left", C_LEFT), ("right", C_RIGHT)):
            pts = np.array([(x, y) for (_, x, y, _, f) in plans if f == foot])
            if len(pts):
                ax.plot(pts[:, 0], pts[:, 1], ls="none", marker="+", ms=7, mew=1.2, color=col,
                        alpha=0.8)
        handles.append(Line2D([], [], ls="none", marker="+", ms=7, mew=1.2, color="0.3",
                              label="planned landing (last plan)"))

    for key, col, lw, ls, alpha, label in (
            ("zmp_ref", C_ZMP_REF, 1.5, "--", 1.0, "ZMP reference"),
            ("zmp", C_ZMP, 0.9, "-", 0.8, "ZMP applied"),
            ("com", C_COM, 1.8, "-", 1.0, "CoM"),
            ("cp", C_CP, 0.8, "-", 0.9, "CP")):
        x, y = log[f"{key}_x"], log[f"{key}_y"]
        h, = ax.plot(x, y, color=col, lw=lw, ls=ls, alpha=alpha, label=label)
        handles.append(h)
        xs.extend(x[np.isfinite(x)])
        ys.extend(y[np.isfinite(y)])
    cx, cy = log["com_x"], log["com_y"]
    h, = ax.plot(cx[:1], cy[:1], ls="none", marker="o", ms=6, mfc="white", mec=C_COM,
                 label="start")
    handles.append(h)

    xs = np.asarray(xs)
    ys = np.asarray(ys)
    span = max(np.ptp(xs) if xs.size else 0.0, np.ptp(ys) if ys.size else 0.0, 0.2)

    pushes = summary["_pushes"]
    if pushes:
        jmax = max(math.hypot(p["impulse"][0], p["impulse"][1]) for p in pushes)
        for p in pushes:
            px = float(np.interp(p["t"], t, cx))
            py = float(np.interp(p["t"], t, cy))
            jx, jy = p["impulse"][0], p["impulse"][1]
            j = math.hypot(jx, jy)
            if j <= 0 or not (math.isfinite(px) and math.isfinite(py)):
                continue
            length = 0.15 * span * (0.4 + 0.6 * j / jmax)
            tail = (px - jx / j * length, py - jy / j * length)
            ax.annotate("", xy=(px, py), xytext=tail,
                        arrowprops=dict(arrowstyle="-|>", color=C_PUSH, lw=2.0,
                                        mutation_scale=14, shrinkA=0, shrinkB=0))
            ax.annotate(f"{j:.3g} N·s\nt={p['t']:.2f} s", xy=tail, fontsize=8, color=C_PUSH,
                        ha="right" if jx > 0 else "left", va="top" if jy > 0 else "bottom",
                        bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="none", alpha=0.8))
            xs = np.append(xs, tail[0])
            ys = np.append(ys, tail[1])
        handles.append(Line2D([], [], color=C_PUSH, lw=2.0, marker=">", ms=6,
                              label="push (impulse at CoM)"))
    tf = _fall_time(log)
    if tf is not None:
        i = int(np.searchsorted(t, tf))
        h, = ax.plot(cx[i:i + 1], cy[i:i + 1], ls="none", marker="X", ms=10, color=C_FALL,
                     label=f"fallen (t={tf:.2f} s)")
        handles.append(h)

    if xs.size and ys.size:
        pad = 0.05 * span
        ax.set_xlim(np.min(xs) - pad, np.max(xs) + pad)
        ax.set_ylim(np.min(ys) - pad, np.max(ys) + pad)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (world) [m]")
    ax.set_ylabel("y (world) [m]")
    ax.grid(True, alpha=0.3)
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0,
              fontsize=9, frameon=False)
    steps = summary.get("steps")
    extra = f", {steps} steps" if isinstance(steps, int) and not isinstance(steps, bool) else ""
    ax.set_title(f"Footprints and ground-plane paths (top view) — {_run_label(summary)}{extra}")
    fig.tight_layout()
    return fig


def plot_velocity(log, summary):
    """Command (robot frame) vs stride-averaged CoM velocity, yaw rate; feedback if logged."""
    has_fb = all(c in log for c in FEEDBACK_COLUMNS)
    n = 4 if has_fb else 3
    fig = _new_figure((10.0, 7.5) if has_fb else FIGSIZE)
    axes = fig.subplots(n, 1, sharex=True)
    t = log["t"]
    tsp = summary["_step_duration"]
    valid, vx, vy, wz = stride_averaged_velocity(t, log["com_x"], log["com_y"], log["yaw"], tsp)
    panels = (
        (axes[0], "cmd_vx", vx, None, "vx [m/s]", "forward velocity vx (robot frame)"),
        (axes[1], "cmd_vy", vy, None, "vy [m/s]", "lateral velocity vy (robot frame)"),
        (axes[2], "cmd_wz", wz, "yaw_rate", "wz [rad/s]", "yaw rate wz"),
    )
    for ax, cmd, meas, inst, ylabel, title in panels:
        if inst is not None:
            ax.plot(t, log[inst], color=C_MEAS, lw=0.8, alpha=0.45, label="measured")
        ax.plot(t, log[cmd], color=C_CMD, lw=2.0, drawstyle="steps-post", label="command")
        ax.plot(t, meas, color=C_MEAS if inst is None else "navy", lw=1.6,
                label="CoM, stride avg." if inst is None else "measured, stride avg.")
        _mark_events(ax, log, summary, label=(ax is axes[0]))
        ax.set_ylabel(ylabel)
        ax.set_title(title, fontsize=10, loc="left")
        ax.grid(True, alpha=0.3)
        _legend_right(ax)
    if has_fb:
        ax = axes[3]
        ax.plot(t, log["fb_vx"], color="tab:blue", lw=1.2, label="fb_vx")
        ax.plot(t, log["fb_vy"], color="tab:orange", lw=1.2, label="fb_vy")
        ax.set_ylabel("fb_vx, fb_vy [m/s]")
        ax.grid(True, alpha=0.3)
        ax2 = ax.twinx()
        ax2.plot(t, log["fb_wz"], color="tab:green", lw=1.2, label="fb_wz (right axis)")
        ax2.set_ylabel("fb_wz [rad/s]")
        _mark_events(ax, log, summary, label=False)
        ax.set_title("feedback velocity correction", fontsize=10, loc="left")
        h1, l1 = ax.get_legend_handles_labels()
        h2, l2 = ax2.get_legend_handles_labels()
        ax.legend(h1 + h2, l1 + l2, loc="upper left", bbox_to_anchor=(1.12, 1.0),
                  borderaxespad=0.0, fontsize=9, frameon=False)
    axes[-1].set_xlabel("time [s]")
    axes[0].set_xlim(t[0], t[-1] if t[-1] > t[0] else t[0] + 1.0)
    fig.suptitle(f"Velocity command vs. achieved — {_run_label(summary)}\n"
                 f"(stride average: CoM displacement over 2·T_sp = {2 * tsp:.2f} s, rotated into "
                 f"the mean heading of the window)", fontsize=11)
    fig.tight_layout()
    return fig


def plot_timing(log, summary):
    """Histogram of the controller cycle time with median / p99 (and max) lines."""
    fig = _new_figure()
    ax = fig.add_subplot(1, 1, 1)
    c = log["cycle_us"]
    c = c[np.isfinite(c)]
    cyc = summary["cycle_us"]

    def stat(key, fallback):
        v = cyc.get(key)
        if _is_number(v):
            return float(v)
        return float(fallback(c)) if c.size else None

    med = stat("median", np.median)
    p99 = stat("p99", lambda a: np.percentile(a, 99))
    mx = stat("max", np.max)
    if c.size:
        lo, hi = float(c.min()), float(c.max())
        if hi <= lo:
            lo, hi = lo - 0.5, hi + 0.5
        q75, q25 = np.percentile(c, [75, 25])
        width = 2.0 * (q75 - q25) / c.size ** (1.0 / 3.0)  # Freedman–Diaconis
        nbins = int(np.clip(math.ceil((hi - lo) / width) if width > 0 else 30, 10, 150))
        bins = np.linspace(lo, hi, nbins + 1)
        counts, _, _ = ax.hist(c, bins=bins, color="tab:blue", alpha=0.75, edgecolor="white",
                               lw=0.4, label=f"cycles (n = {c.size})")
        nz = counts[counts > 0]
        if nz.size and nz.max() / nz.min() > 50:
            ax.set_yscale("log")
    else:
        ax.text(0.5, 0.5, "no finite cycle_us values in log.csv", transform=ax.transAxes,
                ha="center", va="center")
    for v, name, ls, col in ((med, "median", "-", "black"), (p99, "p99", "--", "tab:red"),
                             (mx, "max", ":", "tab:purple")):
        if v is not None:
            ax.axvline(v, color=col, ls=ls, lw=1.6, label=f"{name} = {v:.4g} µs")
    ax.set_xlabel("controller cycle time [µs]")
    ax.set_ylabel("number of cycles")
    ax.grid(True, alpha=0.3)
    _legend_right(ax)
    ax.set_title(f"Controller cycle time (control period 40 ms) — {_run_label(summary)}")
    fig.tight_layout()
    return fig


_PLOTTERS = {
    "cp_com_zmp": plot_cp_com_zmp,
    "footprints": plot_footprints,
    "velocity": plot_velocity,
    "timing": plot_timing,
}


def plot_run(run_dir, out_dir=None, fmt="png"):
    """Loads RUN_DIR, writes the four figures into OUT_DIR (default RUN_DIR) in format `fmt`
    and returns the list of written paths. Raises :class:`LogError` on bad input."""
    if fmt not in FORMATS:
        raise ValueError(f"unknown format {fmt!r} (expected one of {', '.join(FORMATS)})")
    log, summary = load_run(run_dir)
    out_dir = run_dir if out_dir is None else out_dir
    os.makedirs(out_dir, exist_ok=True)
    written = []
    meta = {"Date": None} if fmt in ("svg", "pdf") else None  # reproducible output
    for name in FIGURES:
        fig = _PLOTTERS[name](log, summary)
        path = os.path.join(out_dir, f"{name}.{fmt}")
        fig.savefig(path, format=fmt, dpi=DPI, metadata=meta)
        written.append(path)
    return written


def main(argv=None):
    """Command-line entry point; returns the exit status."""
    parser = argparse.ArgumentParser(
        prog="plot.py", description="Plot a cpwalk run directory (log.csv + summary.json).")
    parser.add_argument("run_dir", metavar="RUN_DIR",
                        help="directory with log.csv and summary.json")
    parser.add_argument("--format", choices=FORMATS, default="png", help="output format (png)")
    parser.add_argument("--out", metavar="OUTDIR", default=None,
                        help="output directory (default: RUN_DIR)")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    if np is None:
        print("plot.py: error: numpy is not available in this interpreter "
              f"({sys.executable}); run with /usr/bin/python3", file=sys.stderr)
        return 1
    import importlib.util
    if importlib.util.find_spec("matplotlib") is None:
        print("plot.py: error: matplotlib is not available in this interpreter "
              f"({sys.executable}); run with /usr/bin/python3", file=sys.stderr)
        return 1
    try:
        paths = plot_run(args.run_dir, args.out, args.format)
    except LogError as e:
        print(f"plot.py: error: {e}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"plot.py: error: cannot write output: {e.filename or ''}: {e.strerror or e}",
              file=sys.stderr)
        return 1
    for p in paths:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
