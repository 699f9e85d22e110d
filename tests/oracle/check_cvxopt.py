#!/usr/bin/python3
"""Re-solve QPs from a cpwalk QP dump (format: docs/qp.md) with cvxopt.solvers.qp and compare.

Usage: /usr/bin/python3 check_cvxopt.py DUMP [--tol 1e-5] [--kkt-tol 1e-8] [--verbose]

For every record whose recorded status is optimal, checks
  * the recorded solution's KKT residuals (computed here, independently of the C++ code),
  * ||x_cpwalk - x_cvxopt||_inf / (1 + ||x_cvxopt||_inf) <= tol * max(1, cond(H) / 1e3)
    (cvxopt's interior point is accurate to ~1e-8..1e-6; ill-conditioned H amplifies that),
  * f(x_cpwalk) <= f(x_cvxopt) + 1e-8 (1 + |f|) when x_cvxopt is feasible.
For records recorded as infeasible, checks that cvxopt does not find a feasible point.
Exits with status 1 if any check fails.
"""
import argparse
import math
import sys

import numpy as np
from cvxopt import matrix, solvers


def read_records(path):
    with open(path) as f:
        lines = [ln.split() for ln in f if ln.strip() and not ln.lstrip().startswith("#")]
    pos = 0

    def take(key, count):
        nonlocal pos
        t = lines[pos]
        pos += 1
        if t[0] != key or len(t) != count + 1:
            raise ValueError(f"record line {pos}: expected '{key}' with {count} values, got {t[:3]}")
        return np.array([float(v) for v in t[1:]])

    def take_matrix(key, rows, cols):
        nonlocal pos
        if lines[pos] != [key]:
            raise ValueError(f"record line {pos + 1}: expected '{key}'")
        pos += 1
        M = np.array([[float(v) for v in lines[pos + i]] for i in range(rows)]).reshape(rows, cols)
        pos += rows
        return M

    while pos < len(lines):
        t = lines[pos]
        pos += 1
        if t[0] != "qp":
            raise ValueError(f"expected 'qp n m', got {t}")
        n, m = int(t[1]), int(t[2])
        rec = {"n": n, "m": m}
        rec["H"] = take_matrix("H", n, n)
        rec["g"] = take("g", n)
        rec["lb"] = take("lb", n)
        rec["ub"] = take("ub", n)
        rec["A"] = take_matrix("A", m, n)
        rec["lbA"] = take("lbA", m)
        rec["ubA"] = take("ubA", m)
        st = lines[pos]
        pos += 1
        rec["status"] = int(st[1])
        rec["status_name"] = st[2] if len(st) > 2 else ""
        rec["iterations"] = int(lines[pos][1])
        pos += 1
        rec["objective"] = float(lines[pos][1])
        pos += 1
        rec["x"] = take("x", n)
        rec["y_bounds"] = take("y_bounds", n)
        rec["y_rows"] = take("y_rows", m)
        act = lines[pos]
        pos += 1
        rec["active"] = [(int(act[2 + 2 * k]), act[3 + 2 * k] == "1") for k in range(int(act[1]))]
        if lines[pos] != ["end"]:
            raise ValueError("expected 'end'")
        pos += 1
        yield rec


def kkt(rec):
    """Same scaling as tests/oracle/qp_random.hpp (docs/qp.md, Tolerances)."""
    H, g, A, x = rec["H"], rec["g"], rec["A"], rec["x"]
    yb, yr = rec["y_bounds"], rec["y_rows"]
    xn = np.abs(x).max(initial=0.0)
    st = H @ x + g + yb + (A.T @ yr if rec["m"] else 0.0)
    a_inf = np.abs(A).sum(axis=0).max(initial=0.0) if rec["m"] else 0.0
    scale = (1 + np.abs(H).sum(axis=1).max() * xn + np.abs(g).max(initial=0) +
             a_inf * np.abs(yr).max(initial=0) + np.abs(yb).max(initial=0))
    stat = np.abs(st).max(initial=0.0) / scale
    ymax = max(np.abs(yb).max(initial=0), np.abs(yr).max(initial=0))
    primal = dual = compl = 0.0
    vals = [(x[i], rec["lb"][i], rec["ub"][i], yb[i], 1.0) for i in range(rec["n"])]
    if rec["m"]:
        ax = A @ x
        vals += [(ax[i], rec["lbA"][i], rec["ubA"][i], yr[i], np.abs(A[i]).sum())
                 for i in range(rec["m"])]
    for v, lo, hi, y, a1 in vals:
        bmag = max(abs(lo) if math.isfinite(lo) else 0.0, abs(hi) if math.isfinite(hi) else 0.0)
        sc = 1 + a1 * xn + bmag
        viol = max(0.0, lo - v if math.isfinite(lo) else 0.0, v - hi if math.isfinite(hi) else 0.0)
        primal = max(primal, viol / sc)
        if y > 0:
            if math.isfinite(hi):
                compl = max(compl, y * abs(hi - v) / ((1 + ymax) * sc))
            else:
                dual = max(dual, y / (1 + ymax))
        elif y < 0:
            if math.isfinite(lo):
                compl = max(compl, -y * abs(v - lo) / ((1 + ymax) * sc))
            else:
                dual = max(dual, -y / (1 + ymax))
    return max(stat, primal, dual, compl)


def cvxopt_solve(rec):
    n, m = rec["n"], rec["m"]
    H, g, A = rec["H"], rec["g"], rec["A"]
    G, h, E, e = [], [], [], []
    for i in range(n):
        lo, hi = rec["lb"][i], rec["ub"][i]
        row = np.zeros(n)
        row[i] = 1.0
        if lo == hi:
            E.append(row); e.append(lo)
            continue
        if math.isfinite(lo):
            G.append(-row); h.append(-lo)
        if math.isfinite(hi):
            G.append(row); h.append(hi)
    for i in range(m):
        lo, hi = rec["lbA"][i], rec["ubA"][i]
        if lo == hi:
            E.append(A[i]); e.append(lo)
            continue
        if math.isfinite(lo):
            G.append(-A[i]); h.append(-lo)
        if math.isfinite(hi):
            G.append(A[i]); h.append(hi)
    # cvxopt needs full-row-rank equalities: keep a maximal independent subset (greedy).
    keep, basis = [], np.zeros((0, n))
    for k, row in enumerate(E):
        trial = np.vstack([basis, row])
        if np.linalg.matrix_rank(trial, tol=1e-10 * max(1.0, np.abs(trial).max())) > len(keep):
            keep.append(k)
            basis = trial
    E = [E[k] for k in keep]
    e = [e[k] for k in keep]
    args = [matrix(0.5 * (H + H.T)), matrix(g)]
    args += [matrix(np.array(G)), matrix(np.array(h))] if G else [None, None]
    if E:
        args += [matrix(np.array(E)), matrix(np.array(e))]
    solvers.options.update({"show_progress": False, "abstol": 1e-12, "reltol": 1e-12,
                            "feastol": 1e-12, "maxiters": 200})
    sol = solvers.qp(*args)
    return sol["status"], np.array(sol["x"]).ravel() if sol["x"] is not None else None


def violation(rec, x):
    v = max(0.0, np.max(rec["lb"] - x, initial=0.0), np.max(x - rec["ub"], initial=0.0))
    if rec["m"]:
        ax = rec["A"] @ x
        v = max(v, np.max(rec["lbA"] - ax, initial=0.0), np.max(ax - rec["ubA"], initial=0.0))
    return v


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dump")
    ap.add_argument("--tol", type=float, default=1e-5)
    ap.add_argument("--kkt-tol", type=float, default=1e-8)
    ap.add_argument("--verbose", action="store_true")
    a = ap.parse_args()
    failures = checked = skipped = 0
    worst_dx = worst_kkt = 0.0
    for k, rec in enumerate(read_records(a.dump)):
        if rec["status"] == 0:
            res = kkt(rec)
            worst_kkt = max(worst_kkt, res)
            status, xc = cvxopt_solve(rec)
            if xc is None:
                print(f"record {k}: cvxopt returned no point ({status})")
                failures += 1
                continue
            x = rec["x"]
            dx = np.abs(x - xc).max(initial=0.0) / (1 + np.abs(xc).max(initial=0.0))
            cond = np.linalg.cond(rec["H"])
            tol = a.tol * max(1.0, cond / 1e3)
            H, g = rec["H"], rec["g"]
            fo, fc = 0.5 * x @ H @ x + g @ x, 0.5 * xc @ H @ xc + g @ xc
            f_ok = violation(rec, xc) > 1e-9 or fo <= fc + 1e-8 * (1 + abs(fo))
            ok = dx <= tol and res <= a.kkt_tol and f_ok
            worst_dx = max(worst_dx, dx)
            checked += 1
            if not ok or a.verbose:
                print(f"record {k}: n={rec['n']} m={rec['m']} cond={cond:.1e} cvxopt={status} "
                      f"dx={dx:.2e} (tol {tol:.1e}) kkt={res:.2e} f={fo:.10g} f_cvxopt={fc:.10g}"
                      + ("" if ok else "  FAIL"))
            failures += not ok
        elif rec["status"] == 1:  # infeasible
            status, xc = cvxopt_solve(rec)
            ok = status != "optimal" or xc is None or violation(rec, xc) > 1e-6
            checked += 1
            failures += not ok
            if not ok or a.verbose:
                print(f"record {k}: recorded infeasible, cvxopt {status}" + ("" if ok else " FAIL"))
        else:
            skipped += 1
    print(f"check_cvxopt: {checked} records checked, {skipped} skipped (not optimal/infeasible), "
          f"{failures} failures; worst dx {worst_dx:.2e}, worst KKT residual {worst_kkt:.2e}")
    return 1 if failures or checked == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
