"""cpwalk.qp.solve against cvxopt on random strictly convex QPs (bounds, two-sided, one-sided and
equality rows), KKT conditions with the documented multiplier signs, statuses reported in info,
warm start from x0 / working_set, and input errors naming the argument. Run by ctest (python_qp).
"""

import math

import numpy as np
import pytest

import cpwalk
import cpwalk.qp

cvxopt = pytest.importorskip("cvxopt")
from cvxopt import solvers  # noqa: E402

solvers.options.update({"show_progress": False, "maxiters": 200})


def random_problem(rng, n, m, n_eq=0, n_fixed=0):
    """A strictly convex QP that is feasible by construction (around a random point x_f)."""
    M = rng.standard_normal((n, n))
    H = M @ M.T + 0.1 * n * np.eye(n)
    H = 0.5 * (H + H.T)
    g = 5.0 * rng.standard_normal(n)
    x_f = rng.standard_normal(n)
    A = rng.standard_normal((m, n))
    ax = A @ x_f
    lbA = ax - rng.uniform(0.05, 1.0, m)
    ubA = ax + rng.uniform(0.05, 1.0, m)
    kinds = rng.integers(0, 3, m)  # 0: two-sided, 1: lower only, 2: upper only
    lbA[kinds == 2] = -np.inf
    ubA[kinds == 1] = np.inf
    lbA[:n_eq] = ubA[:n_eq] = ax[:n_eq]  # equality rows
    lb = x_f - rng.uniform(0.05, 0.5, n)
    ub = x_f + rng.uniform(0.05, 0.5, n)
    lb[rng.random(n) < 0.2] = -np.inf
    ub[rng.random(n) < 0.2] = np.inf
    lb[:n_fixed] = ub[:n_fixed] = x_f[:n_fixed]  # fixed variables
    return H, g, A, lbA, ubA, lb, ub


def cvxopt_solve(H, g, A, lbA, ubA, lb, ub):
    n = len(g)
    G, h, E, e = [], [], [], []
    for rows, lo, hi in ((np.eye(n), lb, ub), (A, lbA, ubA)):
        for a, l, u in zip(rows, lo, hi):
            if l == u:
                E.append(a)
                e.append(l)
                continue
            if np.isfinite(u):
                G.append(a)
                h.append(u)
            if np.isfinite(l):
                G.append(-a)
                h.append(-l)
    args = [cvxopt.matrix(H), cvxopt.matrix(g)]
    args += [cvxopt.matrix(np.array(G)), cvxopt.matrix(np.array(h))] if G else [None, None]
    if E:
        args += [cvxopt.matrix(np.array(E)), cvxopt.matrix(np.array(e))]
    # Interior point: at 1e-9 it sometimes stops short ("unknown"); then retry looser.
    for tol in (1e-9, 1e-8, 1e-7):
        solvers.options.update({"abstol": tol, "reltol": tol, "feastol": tol})
        sol = solvers.qp(*args)
        if sol["status"] == "optimal":
            return np.array(sol["x"]).ravel(), tol
    raise AssertionError(f"cvxopt: {sol['status']}")


def objective(H, g, x):
    return 0.5 * x @ H @ x + g @ x


def check_kkt(H, g, A, lbA, ubA, lb, ub, x, info, tol=1e-7):
    n, m = len(g), A.shape[0]
    yb, yr = info["y_bounds"], info["y_rows"]
    assert yb.shape == (n,) and yr.shape == (m,)
    scale = 1.0 + np.abs(H).max() * np.abs(x).max() + np.abs(g).max()
    assert np.abs(H @ x + g + yb + A.T @ yr).max() <= tol * scale
    ax = A @ x
    assert np.all(x >= lb - 1e-7) and np.all(x <= ub + 1e-7)
    assert np.all(ax >= lbA - 1e-7) and np.all(ax <= ubA + 1e-7)
    # y > 0: upper side active; y < 0: lower side active; 0 when inactive.
    for y, v, lo, hi in ((yb, x, lb, ub), (yr, ax, lbA, ubA)):
        for yi, vi, li, ui in zip(y, v, lo, hi):
            if yi > 1e-9:
                assert abs(vi - ui) <= 1e-7 * (1 + abs(ui))
            elif yi < -1e-9:
                assert abs(vi - li) <= 1e-7 * (1 + abs(li))
    # The reported working set is made of active constraints, on the side it says.
    for index, upper in info["active_set"]:
        assert 0 <= index < n + m
        v, lo, hi = (x[index], lb[index], ub[index]) if index < n else (
            ax[index - n], lbA[index - n], ubA[index - n])
        bound = hi if upper else lo
        assert math.isfinite(bound) and abs(v - bound) <= 1e-7 * (1 + abs(bound))


@pytest.mark.parametrize("seed", range(40))
def test_random_problems_match_cvxopt(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 25))
    m = int(rng.integers(0, 2 * n))
    n_eq = int(rng.integers(0, min(m, n // 2) + 1))
    n_fixed = int(rng.integers(0, 2)) if n - n_eq > 2 else 0
    H, g, A, lbA, ubA, lb, ub = random_problem(rng, n, m, n_eq, n_fixed)
    x, info = cpwalk.qp.solve(H, g, A, lbA, ubA, lb, ub)
    assert info["status"] == "optimal", info
    x_ref, tol = cvxopt_solve(H, g, A, lbA, ubA, lb, ub)
    # cvxopt is an interior-point method stopped at `tol`: its x is accurate to about 1e4 * tol
    # on degenerate problems (tests/oracle accepts 1e-5 at 1e-12); the objective and the KKT
    # conditions below are the tight checks.
    assert np.abs(x - x_ref).max() <= 1e4 * tol * (1 + np.abs(x_ref).max())
    f, f_ref = objective(H, g, x), objective(H, g, x_ref)
    assert f == pytest.approx(info["objective"], rel=1e-9, abs=1e-9)
    assert f <= f_ref + 100 * tol * (1 + abs(f_ref))  # no worse than the interior-point optimum
    assert f == pytest.approx(f_ref, rel=100 * tol, abs=100 * tol)
    check_kkt(H, g, A, lbA, ubA, lb, ub, x, info)
    assert info["iterations"] >= 0 and info["solve_time"] >= 0
    assert info["stationarity_residual"] < 1e-9 and info["primal_residual"] < 1e-9


@pytest.mark.parametrize("seed", [2, 3])
def test_default_cap_solves_problems_beyond_500_iterations(seed):
    """120 variables with bounds, 140 rows, H = I, a far-away unconstrained minimum: 700+ active-set
    changes. The default max_iterations = 0 (automatic, 20 (n + m) = 5200 here) solves it; an
    explicit cap of 500 (the controller's) still stops with "max_iterations"."""
    rng = np.random.default_rng(seed)
    _, g, A, lbA, ubA, lb, ub = random_problem(rng, 120, 140)
    H, g = np.eye(120), 100.0 * g
    x, info = cpwalk.qp.solve(H, g, A, lbA, ubA, lb, ub)
    assert info["status"] == "optimal", info["status"]
    assert info["iterations"] > 500
    x_ref, tol = cvxopt_solve(H, g, A, lbA, ubA, lb, ub)
    assert np.abs(x - x_ref).max() <= 1e4 * tol * (1 + np.abs(x_ref).max())
    f, f_ref = objective(H, g, x), objective(H, g, x_ref)
    assert f <= f_ref + 100 * tol * (1 + abs(f_ref))
    assert f == pytest.approx(f_ref, rel=100 * tol, abs=100 * tol)
    check_kkt(H, g, A, lbA, ubA, lb, ub, x, info)
    _, capped = cpwalk.qp.solve(H, g, A, lbA, ubA, lb, ub,
                                settings=cpwalk.QpSettings(max_iterations=500))
    assert capped["status"] == "max_iterations"


def test_bounds_only_and_unconstrained():
    rng = np.random.default_rng(100)
    H, g, A, lbA, ubA, lb, ub = random_problem(rng, 8, 0)
    x, info = cpwalk.qp.solve(H, g)
    assert info["status"] == "optimal" and info["active_set"] == []
    np.testing.assert_allclose(x, np.linalg.solve(H, -g), rtol=1e-10, atol=1e-12)
    x, info = cpwalk.qp.solve(H, g, lb=lb, ub=ub)
    np.testing.assert_allclose(x, cvxopt_solve(H, g, np.zeros((0, 8)), [], [], lb, ub)[0], atol=1e-5)
    assert info["y_rows"].shape == (0,)


def test_warm_start_from_x0_and_working_set():
    rng = np.random.default_rng(7)
    for _ in range(10):
        H, g, A, lbA, ubA, lb, ub = random_problem(rng, 15, 20)
        x, info = cpwalk.qp.solve(H, g, A, lbA, ubA, lb, ub)
        assert info["status"] == "optimal"
        for kwargs in ({"x0": x}, {"working_set": info["active_set"]}):
            x2, info2 = cpwalk.qp.solve(H, g, A, lbA, ubA, lb, ub, **kwargs)
            assert info2["status"] == "optimal"
            np.testing.assert_allclose(x2, x, atol=1e-9)
            assert sorted(info2["active_set"]) == sorted(info["active_set"])
        # A nonsense guess costs time, never correctness.
        x3, info3 = cpwalk.qp.solve(H, g, A, lbA, ubA, lb, ub, x0=rng.standard_normal(15),
                                    working_set=[(i, bool(i % 2)) for i in range(0, 35, 3)])
        np.testing.assert_allclose(x3, x, atol=1e-9)


def test_statuses_are_reported_not_raised():
    # x1 + x2 >= 2 with x in [-0.5, 0.5]^2: infeasible.
    x, info = cpwalk.qp.solve(np.eye(2), [0.0, 0.0], [[1.0, 1.0]], lbA=[2.0], lb=[-0.5, -0.5],
                              ub=[0.5, 0.5])
    assert info["status"] == "infeasible"
    # Inconsistent equalities: infeasible.
    _, info = cpwalk.qp.solve(np.eye(2), [0.0, 0.0], [[1.0, 1.0], [1.0, 1.0]], lbA=[1.0, 2.0],
                              ubA=[1.0, 2.0])
    assert info["status"] == "infeasible"
    # Not positive definite, lb > ub: invalid input, x is NaN.
    x, info = cpwalk.qp.solve(-np.eye(2), [0.0, 0.0])
    assert info["status"] == "invalid_input" and np.all(np.isnan(x))
    _, info = cpwalk.qp.solve(np.eye(2), [0.0, 0.0], lb=[1.0, 0.0], ub=[0.0, 1.0])
    assert info["status"] == "invalid_input"
    # An iteration cap below what the problem needs.
    rng = np.random.default_rng(3)
    H, g, A, lbA, ubA, lb, ub = random_problem(rng, 20, 30)
    _, full = cpwalk.qp.solve(H, g, A, lbA, ubA, lb, ub)
    assert full["iterations"] > 1
    _, info = cpwalk.qp.solve(H, g, A, lbA, ubA, lb, ub,
                              settings=cpwalk.QpSettings(max_iterations=1))
    assert info["status"] == "max_iterations" and info["iterations"] == 1


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(H=np.eye(2), g=[0.0, math.nan]), r"g\[1\] = nan"),
        (dict(H=[[1.0, math.inf], [math.inf, 1.0]], g=[0.0, 0.0]), r"H\[0, 1\] = inf"),
        (dict(H=[[1.0, 0.5], [0.0, 1.0]], g=[0.0, 0.0]), "H: expected a symmetric matrix"),
        (dict(H=np.eye(3)[:2], g=[0.0, 0.0]), "H: expected a square matrix"),
        (dict(H=np.zeros((0, 0)), g=[]), "H: expected at least one variable"),
        (dict(H="abc", g=[0.0]), "H: expected a 2-D array"),
        (dict(H=np.eye(2), g=[0.0, 0.0, 0.0]), r"g: expected a 1-D array of 2 numbers, got shape \(3,\)"),
        (dict(H=np.eye(2), g=[0.0, 0.0], A=np.ones((1, 3))), r"A: expected a 2-D array of shape \(k, 2\)"),
        (dict(H=np.eye(2), g=[0.0, 0.0], A=np.ones((1, 2)), lbA=[0.0, 1.0]), "lbA: expected a 1-D array of 1 numbers"),
        (dict(H=np.eye(2), g=[0.0, 0.0], A=np.ones((1, 2)), ubA=[math.nan]), r"ubA\[0\] = nan"),
        (dict(H=np.eye(2), g=[0.0, 0.0], lbA=[0.0]), "lbA/ubA: given without A"),
        (dict(H=np.eye(2), g=[0.0, 0.0], lb=[0.0, math.nan]), r"lb\[1\] = nan"),
        (dict(H=np.eye(2), g=[0.0, 0.0], ub=[0.0]), "ub: expected a 1-D array of 2 numbers"),
        (dict(H=np.eye(2), g=[0.0, 0.0], x0=[0.0, math.inf]), r"x0\[1\] = inf"),
        (dict(H=np.eye(2), g=[0.0, 0.0], working_set=[(2, True)]), r"working_set\[0\]: index 2 out of range"),
        (dict(H=np.eye(2), g=[0.0, 0.0], working_set=[("a", 1)]), r"working_set\[0\] = .*\(index, upper\)"),
    ],
)
def test_bad_input_raises_naming_the_argument(kwargs, message):
    with pytest.raises(ValueError, match=message):
        cpwalk.qp.solve(**kwargs)


def test_infinite_bounds_are_allowed_and_settings_are_checked():
    x, info = cpwalk.qp.solve(np.eye(2), [1.0, -1.0], lb=[-np.inf, 0.5], ub=[np.inf, np.inf])
    assert info["status"] == "optimal"
    np.testing.assert_allclose(x, [-1.0, 1.0])
    x, info = cpwalk.qp.solve(np.eye(2), [1.0, -1.0], lb=[-np.inf, 1.5])
    np.testing.assert_allclose(x, [-1.0, 1.5])
    assert info["active_set"] == [(1, False)] and info["y_bounds"][1] < 0  # lower side: y < 0
    with pytest.raises(cpwalk.ConfigError, match="max_iterations"):
        cpwalk.qp.solve(np.eye(2), [0.0, 0.0], settings=cpwalk.QpSettings(max_iterations=-1))
