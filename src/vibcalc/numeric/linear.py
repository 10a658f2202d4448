"""``freq -q`` of a linear lumped problem without sympy: the numeric route's second rule (beside the
N-link pendulum's, :mod:`vibcalc.numeric.freq`), for the problems where it gives the general route's answer to
the last digit, and :class:`~vibcalc.numeric.exact.Doubt` (the general route answers) everywhere else.

The rule, on the problem read (:mod:`~vibcalc.numeric.reader`) alone: every parameter an exact number, each
mass, rotor inertia and stiffness an exact positive one; masses at positions (scalar, or points) and rotor
angles, spring stretches and torsion angles linear in the coordinates with exact coefficients, each of them
moving; ``constraint q = expression`` whose left side is a coordinate's name as written, that no
constraint's right side names (so that the general route eliminates that very coordinate, by substitution,
as :func:`vibcalc.mechanics.constraints.reduce_constraints` does: its first rule); gravity along a name with
every mass on a line, or down with every mass at a point (it then moves the equilibrium and no entry of K);
no exact 0 that multiplied a coordinate away (the reader's ``annihilated``: sympy keeps a zero parameter's
product, and with it a coordinate); and 1 to :data:`~vibcalc.numeric.answer.ROUTE_DOF_LIMIT` coordinates kept.

Then M = Σ m aᵀa (a mass's or a rotor's velocity coefficients in the kept coordinates) and
K = Σ k aᵀa (a spring's stretch coefficients) are exact in fractions: V is quadratic, so its equilibrium is
K q = F (linear statics, one equilibrium, stable where K is positive definite) and K and M do not depend on
it; both are checked positive definite exactly, each entry is rounded once (as the general route rounds its
exact matrices) and the eigenproblem is the general route's own (:func:`~vibcalc.numeric.eigen.unit_mass`,
:func:`~vibcalc.numeric.eigen.undamped_modes`). Where the general route would write a note the rule cannot
foresee, it doubts: three coordinates coupled (the cubic's closed form, or its absence, is sympy's to find),
two coupled in a file too large for the limit on the characteristic polynomial's size, an eigenvalue near
the threshold of a label.

>>> from vibcalc.errors import Source
>>> from vibcalc.lang.syntax import parse
>>> from vibcalc.numeric.reader import read
>>> text = "coordinates: x, theta\\nparameters: a = 1/2\\nmass 2 at x\\nrotor 1 angle theta\\n" \\
...     "spring 24 stretch x\\nconstraint theta = x/a"  # M = 2 + 1/a² = 6, K = 24: ω = 2
>>> program = parse(Source("p", text))
>>> frequencies(read(program), program, "p").quiet("rad/s")
['2.00000000000']
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from vibcalc.lang import nodes as syn
from vibcalc.numeric.exact import Doubt, linear
from vibcalc.numeric.reader import NumericProblem, held

CHARACTERISTIC_OPS = 60  # syntax nodes of a coupled 2-DOF file: far below the general route's roots_ops (400)

Row = dict[int, Fraction]  # the coefficients of a linear form by kept coordinate


def frequencies(problem: NumericProblem, program: syn.Program, file: str) -> Any:
    """``freq -q``'s answer (:class:`~vibcalc.numeric.answer.NumericFrequencies`) by the linear rule, or Doubt."""
    from vibcalc.numeric.answer import ROUTE_DOF_LIMIT, NumericFrequencies

    _check_values(problem)
    rows = _reduction(problem)
    kept = [j for j in range(len(problem.coordinates)) if j not in rows]
    if not 1 <= len(kept) <= ROUTE_DOF_LIMIT:
        raise Doubt("the number of coordinates kept")
    index = {j: i for i, j in enumerate(kept)}
    masses = [
        (m, position if is_vector else (position,))
        for m, (_, position, is_vector) in zip(problem.exact_masses, problem.masses, strict=True)
    ]
    inertia = [(m, _moving(parts, rows, index)) for m, parts in [*masses, *((i, (a,)) for i, a in problem.rotors)]]
    stiffness = [(k, _moving((s,), rows, index)) for k, (_, s) in zip(problem.exact_stiffness, problem.springs)]
    M, K = _assembled(inertia, len(kept)), _assembled(stiffness, len(kept))
    _check_closed_forms(len(kept), (M, inertia), (K, stiffness), program=program)
    if not (_positive_definite(M) and _positive_definite(K)):
        raise Doubt("M or K not positive definite: a massless direction or no stable equilibrium")
    return NumericFrequencies(file, program.title or "", tuple(_modes(M, K)))


def _check_values(problem: NumericProblem) -> None:
    """Doubt unless every value is exact and every mass, inertia and stiffness positive (anything else is
    the general route's to refuse or warn of), nothing unused, and gravity where it acts as the rule says."""
    if problem.unused or problem.annihilated:
        raise Doubt("an unused parameter, or an exact 0 that took a coordinate away")
    if not all(isinstance(v, Fraction) for _, v in problem.parameters):
        raise Doubt("a parameter that is not an exact number")
    positive = [*problem.exact_masses, *(i for i, _ in problem.rotors), *problem.exact_stiffness]
    if not all(isinstance(v, Fraction) and v > 0 for v in positive):
        raise Doubt("a mass, inertia or stiffness not an exact positive number")
    if len(problem.exact_stiffness) != len(problem.springs):
        raise Doubt("a spring whose stiffness was not read")
    if problem.gravity is None:
        return
    if not problem.masses or not isinstance(problem.exact_gravity, Fraction):
        raise Doubt("gravity on no mass, or not exact")
    on_lines = [not is_vector for _, _, is_vector in problem.masses]
    if problem.gravity_along is None:
        dimensions = {len(position) for _, position, is_vector in problem.masses if is_vector}
        if any(on_lines) or len(dimensions) != 1:
            raise Doubt("gravity down, with a mass on a line or points of two dimensions")
    elif problem.gravity_along not in ("x", *problem.coordinates) or not all(on_lines):
        raise Doubt("gravity along a name, with a mass at a point")


def _reduction(problem: NumericProblem) -> dict[int, tuple[Row, set[int]]]:
    """Each eliminated coordinate's linear form in the kept ones, with the coordinates its right side holds
    (as the graph holds them: what sympy's expression holds, or more); Doubt unless each constraint is
    ``q = expression`` that eliminates q by the general route's first rule, and no right side names a
    coordinate some constraint eliminates."""
    targets = []
    for lhs, _ in problem.constraints:
        if lhs[0] != "q" or lhs[1] in targets:
            raise Doubt("a constraint whose left side is not a coordinate of its own")
        targets.append(lhs[1])
    rows: dict[int, tuple[Row, set[int]]] = {}
    for target, (_, rhs) in zip(targets, problem.constraints, strict=True):
        names = held(rhs)
        if names & set(targets) or not names:
            raise Doubt("a right side that names an eliminated coordinate, or none")
        coefficients, _ = linear(rhs)
        if set(coefficients) != names:
            raise Doubt("a right side whose coefficients cancel")
        rows[target] = (coefficients, names)
    return rows


def _moving(parts: tuple, rows: dict, index: dict[int, int]) -> list[tuple[Row, set[int]]]:
    """Each component's (Row, the kept coordinates its graph holds after the substitution): a position's
    or one stretch's; Doubt unless linear, and moving with some coordinate."""
    out = []
    for component in parts:
        coefficients, _ = linear(component)
        row: Row = {}
        for j, c in coefficients.items():
            for i, d in (rows[j][0] if j in rows else {j: Fraction(1)}).items():
                row[index[i]] = row.get(index[i], Fraction(0)) + c * d
        names = {index[i] for j in held(component) for i in (rows[j][1] if j in rows else {j})}
        out.append(({i: c for i, c in row.items() if c != 0}, names))
    if not any(row for row, _ in out):
        raise Doubt("an element that does not move")
    return out


def _assembled(elements: list, n: int) -> list[list[Fraction]]:
    """Σ c aᵀa over the elements' components, exactly."""
    A = [[Fraction(0)] * n for _ in range(n)]
    for c, parts in elements:
        for row, _ in parts:
            for i, x in row.items():
                for j, y in row.items():
                    A[i][j] += c * x * y
    return A


def _check_closed_forms(n: int, *matrices: tuple, program: syn.Program | None = None) -> None:
    """Doubt where the general route's closed forms could write a note: it seeks them up to three
    coordinates, and writes none where M and K are diagonal in sympy's hands (the product of the diagonal's
    factors) nor for two coordinates whose characteristic polynomial is within its size limit (a quadratic
    in ω² has its roots). Sympy's entry is 0 where no element holds both coordinates, and not 0 where the
    number is not: an element that holds both where the number is 0 is doubted."""
    from vibcalc.numeric.answer import SYMBOLIC_DOF_LIMIT

    if n > SYMBOLIC_DOF_LIMIT:
        return
    coupled = False
    for A, elements in matrices:
        for i in range(n):
            for j in range(i + 1, n):
                both = any(i in h and j in h for _, parts in elements for _, h in parts)
                if both and A[i][j] == 0:
                    raise Doubt("an entry that is 0 in numbers and perhaps not in sympy's hands")
                coupled = coupled or both
    if coupled and (n == 3 or program is None or _size(program) > CHARACTERISTIC_OPS):
        raise Doubt("coupled coordinates whose closed forms sympy decides")


def _size(program: syn.Program) -> int:
    """The syntax nodes of the statements that build T and V (inf with a loop): a bound on the size of
    sympy's M and K."""
    total = 0
    for st in program.statements:
        if isinstance(st, syn.ForLoop):
            return 10**9
        if not isinstance(st, syn.Parameters | syn.Coordinates):
            total += _nodes(st)
    return total


def _nodes(item: Any) -> int:
    if isinstance(item, list | tuple):
        return sum(_nodes(x) for x in item)
    fields = getattr(item, "__dataclass_fields__", None)
    if fields is None or not isinstance(item, syn.Node | syn._Statement):
        return 0
    own = 1 if isinstance(item, syn.Node) else 0
    return own + sum(_nodes(getattr(item, name)) for name in fields if name != "span")


def _positive_definite(A: list[list[Fraction]]) -> bool:
    """Whether the symmetric A is positive definite, exactly (every pivot of its LDLᵀ positive)."""
    n = len(A)
    B = [row[:] for row in A]
    for k in range(n):
        if B[k][k] <= 0:
            return False
        for i in range(k + 1, n):
            if B[i][k]:
                f = B[i][k] / B[k][k]
                for j in range(k, n):
                    B[i][j] -= f * B[k][j]
    return True


def _modes(M: list, K: list) -> list:
    """The general route's eigenproblem of M and K, each entry rounded once; Doubt where a label is near
    its threshold (:func:`vibcalc.numeric.answer.label`) or a mode does not oscillate."""
    import numpy as np

    from vibcalc.numeric.answer import label, oscillating_modes
    from vibcalc.numeric.exact import rounded_matrices
    from vibcalc.runtime.blas import one_thread

    one_thread()  # as the general route's Analysis: the same LAPACK arithmetic
    (Mf, Kf), exact = rounded_matrices(M, K)
    lam = np.linalg.eigvals(np.linalg.solve(Mf, Kf)).real
    if label(lam, max(1.0, float(np.max(np.abs(lam))))) != "stable":
        raise Doubt("not stable by the general route's label")
    return oscillating_modes(Mf, Kf, exact)
