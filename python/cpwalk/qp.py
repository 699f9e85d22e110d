"""cpwalk.qp: cpwalk's dense strictly convex QP solver (Goldfarb-Idnani dual active set).

``solve(H, g, A=None, lbA=None, ubA=None, lb=None, ub=None, x0=None, *, working_set=None,
settings=QpSettings()) -> (x, info)``; see ``help(cpwalk.qp.solve)`` and docs/qp.md.
"""

from ._cpwalk import qp as _qp

solve = _qp.solve
QpSettings = _qp.QpSettings

__all__ = ["solve", "QpSettings"]
