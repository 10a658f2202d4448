"""``vibcalc freq -q`` without sympy: the numeric route, for the problems where it gives the general route's
answer to the last digit, and None (the general route answers) everywhere else.

It takes, by a rule on the problem read (:mod:`~vibcalc.numeric.reader`) alone: point masses at 2-D or 3-D
points whose positions hold the coordinates only inside ``sin`` and ``cos`` of whole multiples of them (an
N-link pendulum), ``gravity g`` down, no springs, every parameter read and positive, the masses and g exact
numbers, more than :data:`SYMBOLIC_DOF_LIMIT` and at most :data:`ROUTE_DOF_LIMIT` coordinates (the general route
seeks no closed form there, so it writes no note of one). Then it searches the equilibria as the general
route does (:mod:`~vibcalc.numeric.multistart`: the same starts and MINPACK calls on the reader's ∇V and ∇²V),
snaps each to 0, π or ±π/2, classifies each from M⁻¹K, chooses as :mod:`vibcalc.analysis.equilibria.search`
chooses, forms M and K at the chosen one exactly (fractions: sin and cos of a multiple of π/2 are 0 or ±1) and
rounds each entry once, as the general route's exact matrices are rounded, and solves them with the same
:func:`~vibcalc.numeric.eigen.undamped_modes`; the digits of each ω come from the same bound by the same
rule (:func:`~vibcalc.numeric.digits.quiet_number`). Wherever a step meets what it cannot vouch for — a root
that does not snap, an eigenvalue near the threshold of a label, M nearly singular, two roots a whole turn
apart — it gives None rather than a number that might differ.

A problem that rule leaves goes to the second, :mod:`~vibcalc.numeric.linear`'s: linear lumped problems
(masses, rotors, springs, gravity, constraints ``q = expression`` linear in the coordinates, every value an
exact number), 1 to :data:`ROUTE_DOF_LIMIT` coordinates kept, M and K exact in fractions.

>>> from vibcalc.errors import Source
>>> from vibcalc.lang.syntax import parse
>>> text = "coordinates: a, b, c, d\\nparameters: l = 1, g = 1\\n" + "".join(
...     f"point P{i} = {'O' if i == 1 else f'P{i - 1}'} + (l*sin({q}), -l*cos({q}))\\nmass 1 at P{i}\\n"
...     for i, q in enumerate("abcd", start=1)) + "gravity g"
>>> frequencies(parse(Source("p", text)), {}, "p").quiet("rad/s")[0]
'0.567932821397'
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any

from vibcalc.lang import nodes as syn
from vibcalc.numeric.answer import ROUTE_DOF_LIMIT as ROUTE_DOF_LIMIT
from vibcalc.numeric.answer import SYMBOLIC_DOF_LIMIT as SYMBOLIC_DOF_LIMIT
from vibcalc.numeric.answer import Note, NumericFrequencies, label, oscillating_modes
from vibcalc.numeric.exact import Doubt, exact_matrices, linear
from vibcalc.numeric.reader import Expr, NumericProblem, OutsideSubset, held, read

_HALF_TURNS = ((0, 0.0), (0, 0.0), (2, math.pi), (1, math.pi / 2), (-1, -math.pi / 2))  # 0, the start (0), π, ±π/2
_LIMIT_NOTE = "the numeric search for equilibria stops at {} of them: others may exist"


def frequencies(program: syn.Program, overrides: dict, file: str) -> NumericFrequencies | None:
    """The answer of ``freq -q`` by the numeric route, or None where the general route must answer."""
    from vibcalc.numeric import linear

    try:
        problem = read(program, overrides)
    except (OutsideSubset, ArithmeticError, ValueError):
        return None
    try:
        _admitted(problem)
        return _answer(problem, file, program.title or "")
    except (OutsideSubset, Doubt, ArithmeticError, ValueError):
        pass
    try:
        return linear.frequencies(problem, program, file)
    except (OutsideSubset, Doubt, ArithmeticError, ValueError):
        return None


# ---- the rule ------------------------------------------------------------------------------------


def _admitted(problem: NumericProblem) -> None:
    """Doubt unless the problem is one the route answers as the general route does (the module's rule)."""
    n = len(problem.coordinates)
    if not SYMBOLIC_DOF_LIMIT < n <= ROUTE_DOF_LIMIT:
        raise Doubt("the number of coordinates")
    if problem.springs or problem.gravity is None or problem.unused:
        raise Doubt("springs, no gravity or an unused parameter")
    if problem.rotors or problem.constraints or problem.gravity_along is not None:
        raise Doubt("rotors, constraints or gravity along a name")
    given: list[Any] = [*problem.exact_masses, problem.exact_gravity, *(v for _, v in problem.parameters)]
    if not all(isinstance(v, Fraction) for v in given) or not all(v > 0 for v in given[: len(problem.masses) + 1]):
        raise Doubt("a mass or g not an exact positive number")
    heights: set[int] = set()
    for _, position, is_vector in problem.masses:
        if not is_vector or len(position) not in (2, 3):
            raise Doubt("a mass not at a point")
        for component in position:
            _check_trigonometric(component, False)
            _terms(component)
        heights |= held(position[-1])
    if heights != set(range(n)):
        raise Doubt("a coordinate the heights do not hold")


def _check_trigonometric(e: Expr, inside: bool) -> None:
    """Doubt unless every coordinate in ``e`` stands inside sin or cos of a whole multiple of coordinates."""
    kind = e[0]
    if kind == "c":
        if not isinstance(e[1], Fraction):
            raise Doubt("an inexact number")
        return
    if kind == "q":
        if not inside:
            raise Doubt("a coordinate outside sin and cos")
        return
    if kind in ("+", "*"):
        _check_trigonometric(e[1], inside)
        _check_trigonometric(e[2], inside)
        return
    if kind == "f" and e[1] in ("sin", "cos") and not inside:
        coefficients, offset = linear(e[2])
        if offset != 0 or not coefficients or any(c.denominator != 1 for c in coefficients.values()):
            raise Doubt("sin or cos of what is not a whole multiple of coordinates")
        return
    raise Doubt("an operation outside sums and products of sin and cos")


def _terms(e: Expr) -> list[tuple[Fraction, str, dict[int, Fraction]]]:
    """``e`` as Σ a·f(Σ c_j q_j) (f sin or cos, a constant dropped: no derivative holds it), or Doubt."""
    kind = e[0]
    if kind == "c":
        return []
    if kind == "+":
        return _terms(e[1]) + _terms(e[2])
    if kind == "*":
        for one, other in ((e[1], e[2]), (e[2], e[1])):
            if one[0] == "c":
                return [(one[1] * a, f, c) for a, f, c in _terms(other)]
        raise Doubt("a product of two functions of the coordinates")
    if kind == "f" and e[1] in ("sin", "cos"):
        return [(Fraction(1), e[1], linear(e[2])[0])]
    raise Doubt("not a sum of sines and cosines")


# ---- the answer ----------------------------------------------------------------------------------


def _answer(problem: NumericProblem, file: str, title: str) -> NumericFrequencies:
    import numpy as np

    from vibcalc.numeric.multistart import EQUILIBRIA_LIMIT
    from vibcalc.runtime.blas import one_thread

    one_thread()  # as the general route's Analysis: the same LAPACK arithmetic
    system = _Statics(problem)
    roots = system.roots()
    found = [_snapped(system, u) for u in roots]
    spectra = [system.spectrum(point) for point in found]
    scale = max([1.0] + [float(max(abs(x) for x in lam)) for lam in spectra if len(lam)])
    labels = [label(lam, scale) for lam in spectra]
    if "stable" not in labels:
        raise Doubt("no stable equilibrium: the general route's notes say why")
    # among equals the equilibrium whose coordinates are not negative (-π/2 is), in the order found
    ordered = sorted(range(len(found)), key=lambda i: sum(k < 0 for k in found[i]))
    chosen = next(i for i in ordered if labels[i] == "stable")
    M, K, exact = exact_matrices(problem, found[chosen])
    modes = oscillating_modes(M, K, exact)
    del np
    notes = (Note(_LIMIT_NOTE.format(EQUILIBRIA_LIMIT)),) if len(found) >= EQUILIBRIA_LIMIT else ()
    return NumericFrequencies(file, title, tuple(modes), notes)


def _snapped(system: _Statics, u: Any) -> tuple[int, ...]:
    """Each coordinate of the root ``u`` as its multiple of π/2 (the general route's snapping), or Doubt."""
    out = []
    for x in (float(v) for v in u[: system.n]):
        for k, cx in _HALF_TURNS:
            if abs(cx - x) <= 1e-9 * (1.0 + abs(x)):
                out.append(k)
                break
        else:
            raise Doubt("a root that is not a multiple of π/2")
    return tuple(out)


class _Statics:
    """∇V and ∇²V of the reader's problem as the search's system (every coordinate an angle, none free), with
    M for the labels: every position a sum of a·sin(c·q) and a·cos(c·q) (the rule), evaluated for all terms at
    once."""

    def __init__(self, problem: NumericProblem):
        import numpy as np

        self.problem = problem
        self.n = n = len(problem.coordinates)
        self.angles = list(range(n))
        self.free: list[int] = []
        self.turning: list[int] = []
        self._last: tuple | None = None
        rows, weights, amplitudes, sines, slopes, up = [], [], [], [], [], []
        g = float(problem.exact_gravity or 0)
        for mass, (_, position, _) in zip(problem.exact_masses, problem.masses, strict=True):
            for axis, component in enumerate(position):
                weights.append(float(mass))
                for amplitude, function, coefficients in _terms(component):
                    rows.append(len(weights) - 1)
                    amplitudes.append(float(amplitude))
                    sines.append(function == "sin")
                    slopes.append([float(coefficients.get(j, 0)) for j in range(n)])
                    up.append(float(mass) * g if axis == len(position) - 1 else 0.0)
        self._rows = np.array(rows, dtype=int)
        self._weights = np.array(weights)
        self._amplitudes = np.array(amplitudes)
        self._sines = np.array(sines, dtype=bool)
        self._slopes = np.array(slopes).reshape(len(rows), n)
        self._up = np.array(up) * self._amplitudes  # m g a of each term of a height

    def _at(self, u: Any) -> tuple[Any, Any, Any]:
        """M, ∇V, ∇²V at ``u``; the last point's kept, as the search asks for ∇V and then ∇²V there."""
        import numpy as np

        point = tuple(float(x) for x in u)
        if self._last is None or self._last[0] != point:
            args = self._slopes @ np.array(point)
            s, c = np.sin(args), np.cos(args)
            first = np.where(self._sines, c, -s)
            second = np.where(self._sines, -s, -c)
            gradient = self._slopes.T @ (self._up * first)
            hessian = self._slopes.T @ ((self._up * second)[:, None] * self._slopes)
            J = np.zeros((len(self._weights), self.n))
            np.add.at(J, self._rows, (self._amplitudes * first)[:, None] * self._slopes)
            M = J.T @ (self._weights[:, None] * J)
            self._last = (point, (M, gradient, hessian))
        return self._last[1]

    def f(self, u: Any) -> Any:
        return self._at(u)[1].copy()

    def jac(self, u: Any) -> Any:
        return self._at(u)[2].copy()

    def residual(self, u: Any) -> float:
        from vibcalc.numeric.multistart import residual

        return residual(self.f, u)

    def wrapped(self, u: Any) -> Any:
        from vibcalc.numeric.multistart import wrapped

        return wrapped(self.angles, u)

    def roots(self) -> list:
        import numpy as np

        from vibcalc.numeric.multistart import roots_from, spread

        magnitudes = {abs(float(v)) for _, v in self.problem.parameters if float(v) != 0}
        starts = spread(self, np.zeros(self.n), magnitudes)
        return roots_from(self, starts, 0, self._same)

    def _same(self, r: Any, w: Any) -> bool:
        """The general route's whole-turn test (configuration.same_configuration) finds no turn between two
        wrapped roots here unless one sits within round-off of −π: that one is left to the general route."""
        import numpy as np

        turns = (w[: self.n] - r[: self.n]) / (2 * math.pi)
        whole = np.round(turns)
        if not np.any(whole) or float(np.max(np.abs(turns - whole))) > 1e-7 * (1.0 + float(np.max(np.abs(w)))):
            return False
        raise Doubt("two roots a whole turn apart")

    def spectrum(self, half_turns: tuple[int, ...]) -> Any:
        """The real parts of the eigenvalues of M⁻¹K at the snapped root (the general route's floats, there),
        or Doubt where M is near singular (the general route decides that from its exact matrices)."""
        import numpy as np

        M, _, K = self._at([dict((k, x) for k, x in _HALF_TURNS)[k] for k in half_turns])
        if not (np.all(np.isfinite(M)) and np.all(np.isfinite(K))) or np.linalg.cond(M) > 1e10:
            raise Doubt("M near singular")
        return np.linalg.eigvals(np.linalg.solve(M, K)).real
