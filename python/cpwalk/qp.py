"""cpwalk.qp: cpwalk's dense strictly convex QP solver (Goldfarb-Idnani dual active set).

``solve(H, g, A=None, lbA=None, ubA=None, lb=None, ub=None, x0=None, *, working_set=None,
settings=QpSettings()) -> (x, info)``; see ``help(cpwalk.qp.solve)`` and docs/qp.md.

Iteration cap: ``QpSettings().max_iterations`` is 0, "automatic": each solve may take up to
20 (n + m) active-set changes (n variables, m rows of A), which random problems never came near
(at most about 6 (n + m); docs/qp.md, "Iteration cap"). Set a positive ``max_iterations`` for a
fixed cap; the walking controller's own settings (``WalkingControllerSettings().qp``) keep 500,
tuned for its real-time loop.
"""

from ._cpwalk import qp as _qp

solve = _qp.solve
QpSettings = _qp.QpSettings

__all__ = ["solve", "QpSettings"]
