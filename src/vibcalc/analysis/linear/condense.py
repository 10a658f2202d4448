"""Static condensation of coordinates without inertia (massless sliders, springs in series).

Where the mass matrix at the equilibrium is singular, M Z = 0 for a basis Z
of the directions that carry no inertia, and the linearized equations
M q̈ + C q̇ + K q = 0 say along Z only Zᵀ K q = 0 (when no damper or
gyroscopic term acts along Z): an algebraic relation, not a vibration. It
fixes the massless coordinates in terms of the others, q = T u (Guyan's
static condensation), and the remaining equations are
Tᵀ M T ü + Tᵀ C T u̇ + Tᵀ K T u = 0. This is the limit of a vanishing mass:
the massless direction's own mode has an infinite frequency.

It needs Zᵀ K Z non-singular (a spring must hold each massless direction);
a truly massless coordinate with no stiffness is refused. So is a coordinate
singularity such as the pole of polar or spherical coordinates, where the
mass matrix is singular only at that configuration and the direction moves
nothing at all, even when a spring holds that coordinate (a torsion spring on
the polar angle at r = 0): the coordinates lose a direction of the motion there.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from dataclasses import replace
from typing import Any

import sympy as sp

from vibcalc.analysis import limits as lim
from vibcalc.analysis import support as su
from vibcalc.analysis.forms import StaticForms
from vibcalc.analysis.linear.linearize import Linearization, mass_matrix_at
from vibcalc.analysis.linear.lu import lu_solve
from vibcalc.analysis.modal.modes import Mode
from vibcalc.analysis.rational import rational_array
from vibcalc.errors import PhysicsError, Source, VibcalcError, codes
from vibcalc.records import frozen_record
from vibcalc.runtime.deadline import Deadline

RANK_TOLERANCE = 1e-10  # relative to the largest eigenvalue of M


@frozen_record
class Condensation:
    """The coordinates condensed out of a singular mass matrix, and the system that remains."""

    condensed: tuple[str, ...]  # the coordinates expressed through the others
    kept: tuple[str, ...]  # the coordinates of the reduced system
    relations: tuple  # sp.Eq(condensed coordinate, its expression in the kept ones)
    massless_directions: tuple  # columns of Z in every coordinate, largest entry 1
    everywhere: bool  # the mass matrix is singular at every configuration (not only here)
    reduced: Linearization  # Tᵀ M T, Tᵀ C T, Tᵀ G T, Tᵀ K T; tangent_basis maps u to every coordinate


def _numbers(matrix: sp.Matrix, values: dict, source: Source | None = None):
    import numpy as np

    if matrix.shape[0] == 0:
        return np.zeros((0, 0))
    if (numbers := rational_array(matrix)) is not None:  # numbers alone: float() of each, as below
        return numbers
    entries = matrix.todok()  # the nonzero entries only: a big system's matrices are mostly zeros
    point = su.test_values(sp.Tuple(*entries.values()), values)
    out = np.zeros(matrix.shape)
    try:
        for (i, j), e in entries.items():
            if e.is_Rational:  # float() rounds once, as evalf's 53 bits did: a 160-link M has 25,600 of them
                out[i, j] = float(e)
                continue
            if e.is_Float and e._prec <= 53:  # a double already: float() is exact, as evalf and complex() are
                out[i, j] = float(e)
                continue
            value = e.xreplace(point)  # a symbol alone becomes the test point's float
            out[i, j] = complex(value.evalf() if isinstance(value, sp.Basic) else value).real
        return out
    except TypeError:  # not a number: DiracDelta(0), the stiffness of a kink at the point itself
        kink = matrix.xreplace(point).has(sp.DiracDelta)
        raise PhysicsError(
            "the stiffness is not defined at the equilibrium: "
            + ("a kink (|x|, a cable through its end point) sits there" if kink else "it is not a number there"),
            hint="move the equilibrium off the kink (a cable or a spring whose two ends meet there)",
            source=source,
            code=codes.NOT_SMOOTH if kink else None,
        ) from None


def _nullity(matrix) -> int:
    import numpy as np

    if matrix.size == 0:
        return 0
    diagonal = np.diag(matrix)
    if not np.count_nonzero(matrix - np.diag(diagonal)):  # a chain's M: its eigenvalues, without an n³ solve
        eig = np.abs(diagonal)
    else:
        eig = np.abs(np.linalg.eigvalsh((matrix + matrix.T) / 2))
    scale = float(np.max(eig)) if eig.size else 0.0
    if scale == 0.0:
        return matrix.shape[0]
    return int(np.sum(eig <= RANK_TOLERANCE * scale))


def _generic_point(forms: StaticForms, point: dict) -> dict:
    """A configuration near ``point`` but not on any special angle."""
    return {q: point.get(q, 0) + sp.Rational(3, 10) + sp.Rational(1, 7) * i for i, q in enumerate(forms.q)}


def _singular_everywhere(
    forms: StaticForms, point: dict, tangent_basis: sp.Matrix | None, values: dict, deadline: Deadline, nullity: int
) -> bool:
    """Whether M (on the tangent space) is as singular at a configuration near ``point`` as it is there: a
    part without inertia at every configuration, not only at this one."""
    M_generic = mass_matrix_at(forms, _generic_point(forms, point), deadline)
    if tangent_basis is not None:
        M_generic = tangent_basis.T * M_generic * tangent_basis
    return _nullity(_numbers(M_generic, values)) >= nullity


def _moves_nothing(
    geometry: Callable[[], tuple] | None, forms: StaticForms, point: dict, direction: sp.Matrix, values: dict
) -> bool:
    """Whether ``direction`` (in every coordinate) moves no point and stretches no spring to first order."""
    import numpy as np

    exprs = geometry() if geometry is not None else ()
    if not exprs:
        return False
    J = sp.Matrix(list(exprs)).jacobian(list(forms.q)).xreplace(point)
    rates = _numbers(J * direction, values)
    scale = max(1.0, float(np.max(np.abs(_numbers(J, values)), initial=0.0)))
    return bool(np.all(np.isfinite(rates))) and float(np.max(np.abs(rates), initial=0.0)) <= 1e-9 * scale


def massless_limit(
    forms: StaticForms,
    point: dict,
    mass: sp.Matrix,
    stiffness: sp.Matrix,
    tangent_basis: sp.Matrix | None,
    values: dict,
    geometry: Callable[[], tuple] | None,
    deadline: Deadline,
) -> str | None:
    """Stable, unstable or neutral: an equilibrium where M (on the tangent space) is singular because a part
    carries no inertia, as in the limit of a vanishing mass on it; None where that does not decide.

    With M_ε = M + εI, M_ε⁻¹K is similar to M_ε^(-1/2) K M_ε^(-1/2), which has the signs of K's
    eigenvalues (Sylvester's law of inertia) for every ε > 0: K alone decides, as condensation finds (a
    massless direction at a maximum of V is refused there, unstable here). None for a coordinate
    singularity (the direction moves nothing and M is regular nearby: the pole of polar coordinates, where
    K says nothing about the motion), for circulatory forces (K not symmetric), or with symbols left."""
    import numpy as np

    if (mass.xreplace(values).free_symbols | stiffness.xreplace(values).free_symbols) or not mass.shape[0]:
        return None
    Mn, Kn = _numbers(mass, values), _numbers(stiffness, values)
    if not (np.all(np.isfinite(Mn)) and np.all(np.isfinite(Kn))):
        return None
    if np.max(np.abs(Kn - Kn.T), initial=0.0) > 1e-12 * max(1.0, float(np.max(np.abs(Kn), initial=0.0))):
        return None
    w, vectors = np.linalg.eigh((Mn + Mn.T) / 2)
    scale = max(float(np.max(np.abs(w))), 1e-300)
    Z = vectors[:, np.abs(w) <= RANK_TOLERANCE * scale]
    if not Z.shape[1]:
        return None
    everywhere = _singular_everywhere(forms, point, tangent_basis, values, deadline, Z.shape[1])
    direction = sp.Matrix(Z.tolist()).applyfunc(lambda x: sp.Float(float(x), 15))
    full = direction if tangent_basis is None else tangent_basis * direction
    if not everywhere and _moves_nothing(geometry, forms, point, full, values):
        return None
    k = np.linalg.eigvalsh(Kn)
    zero = 1e-9 * max(1.0, float(np.max(np.abs(k))))
    held = np.linalg.eigvalsh(Z.T @ Kn @ Z)
    if np.any(k < -zero) or np.any(held < -zero):
        return "unstable"
    if np.any(np.abs(held) <= zero):
        return None  # nothing holds the direction without inertia (condensation refuses it)
    return "neutral" if np.any(np.abs(k) <= zero) else "stable"


def model_geometry(mech: Any, forms: StaticForms) -> tuple:
    """Every point's coordinates and every spring's stretch, in the static symbols: what a direction
    without inertia moves, if anything (a slider's moves its point; the pole of polar coordinates' nothing)."""
    from vibcalc import model as m
    from vibcalc.analysis.forms import to_static

    problem = mech.problem
    exprs = [c for p in problem.points for c in p.position.components]
    exprs += [mech.spring_stretch(s) for s in problem.elements_of(m.Spring)]
    return tuple(to_static(mech, mech.substitute(e), forms.symbolic) for e in exprs if hasattr(e, "has"))


def condense(
    forms: StaticForms,
    point: dict,
    lin: Linearization,
    values: dict,
    source: Source | None,
    deadline: Deadline,
    geometry: Callable[[], tuple] | None = None,
) -> Condensation | None:
    """Condense the directions without inertia out of ``lin`` (None when M is not singular).

    ``geometry()``: the model's point coordinates and spring stretches (static symbols), to tell a
    massless part (a slider: its direction moves a point) from a coordinate singularity (moves nothing)."""
    import numpy as np

    M = lin.mass_matrix
    n = M.shape[0]
    nullity = _nullity(_numbers(M, values))
    if n == 0 or nullity == 0:
        return None
    # is M singular everywhere, or only at this configuration?
    everywhere = _singular_everywhere(forms, point, lin.tangent_basis, values, deadline, nullity)
    names = list(lin.coordinates)

    symbolic = lin
    Z_list, ok = lim.attempt_on_matrix(deadline, M, lambda: M.nullspace(simplify=True))
    if not ok or len(Z_list) != nullity:
        # singular only with the parameters' numbers (or too slow symbolically): work with numbers
        symbolic = replace(
            lin,
            mass_matrix=lin.mass_matrix.xreplace(values),
            damping_matrix=lin.damping_matrix.xreplace(values),
            gyroscopic_matrix=lin.gyroscopic_matrix.xreplace(values),
            stiffness_matrix=lin.stiffness_matrix.xreplace(values),
            potential_stiffness=lin.potential_stiffness.xreplace(values),
            circulatory=lin.circulatory.xreplace(values),
        )
        Mn = _numbers(symbolic.mass_matrix, values)
        w, vectors = np.linalg.eigh((Mn + Mn.T) / 2)
        order = np.argsort(np.abs(w))[:nullity]
        Z_list = [sp.Matrix([sp.Float(float(x), 15) for x in vectors[:, j]]) for j in order]
    Z = sp.Matrix.hstack(*Z_list)
    if nullity == n:
        raise VibcalcError(
            "no coordinate carries inertia: there is nothing to vibrate",
            hint="every vibration needs a mass, body, rotor or kinetic term",
            source=source,
        )
    K, C, G = symbolic.stiffness_matrix, symbolic.damping_matrix, symbolic.gyroscopic_matrix
    moving = ", ".join(names[i] for i in range(n) if any(Z[i, j] != 0 for j in range(nullity)))

    for name, matrix in (("a damper", C), ("a gyroscopic (velocity-coupling) term", G)):
        if np.max(np.abs(_numbers(Z.T * matrix, values)), initial=0.0) > 1e-12 * max(
            1.0, float(np.max(np.abs(_numbers(matrix, values)), initial=0.0))
        ):
            raise VibcalcError(
                f"{name} acts along the direction without inertia ({moving}): "
                "its motion is then of first order, which static condensation cannot describe",
                hint="give that coordinate a mass, or move the damper to a coordinate with inertia",
                source=source,
            )
    A = Z.T * K  # Zᵀ K q = 0: the massless directions' equations, static
    ZKZ = _numbers(A * Z, values, source)
    held = ZKZ.size and abs(np.linalg.det(ZKZ)) > 1e-10 * max(1.0, float(np.max(np.abs(ZKZ)))) ** nullity
    full = Z if lin.tangent_basis is None else lin.tangent_basis * Z
    if not everywhere and (not held or _moves_nothing(geometry, forms, point, full, values)):
        # inertia at every nearby configuration, and here the direction moves no point at all: not a massless
        # part (a slider, whose direction moves its point) but a direction the coordinates stop describing
        # (the pole of polar or spherical coordinates). A spring on that coordinate (a torsion spring on the
        # polar angle at r = 0) does not make condensation right: the linear equations lose a direction of
        # the motion, whatever holds the coordinate.
        raise VibcalcError(
            f"the mass matrix is singular only at this configuration, along {moving}"
            + ("" if held else ", and nothing holds that direction")
            + ": a coordinate singularity (like the pole of polar or spherical coordinates), "
            "where the coordinates do not describe the motion",
            hint="use coordinates that are regular at this configuration (e.g. Cartesian ones near the pole)",
            source=source,
        )
    if not held:
        raise VibcalcError(
            f"no inertia and no stiffness along {moving}: nothing fixes that motion"
            + ("" if everywhere else " (the mass matrix is singular only at this configuration)"),
            hint="give the coordinate a mass, or a spring that holds it (a massless coordinate "
            "is condensed out only when a spring acts on it)",
            source=source,
        )

    if np.min(np.linalg.eigvalsh((ZKZ + ZKZ.T) / 2)) < 0:
        raise VibcalcError(
            f"the direction without inertia ({moving}) sits at a maximum of the potential: "
            "with any small mass it would diverge at once",
            hint="the equilibrium is unstable; check the springs that hold the massless coordinate",
            source=source,
        )

    # which coordinates to condense: massless rows first, then lengths before angles, then the best-conditioned
    An = _numbers(A, values, source)
    Mn = _numbers(symbolic.mass_matrix, values)
    angles = {str(q) for q in forms.angle_coordinates}

    def preference(subset: tuple[int, ...]) -> tuple[int, int, float]:
        det = float(abs(np.linalg.det(An[:, list(subset)])))
        return (
            -sum(int(not np.any(Mn[i])) for i in subset),
            sum(int(names[i] in angles) for i in subset),
            -det,
        )

    candidates: list[tuple[int, ...]] = [
        s for s in itertools.combinations(range(n), nullity) if abs(np.linalg.det(An[:, list(s)])) > 1e-12
    ]
    elim = list(min(candidates, key=lambda subset: preference(tuple(subset))))
    kept = [i for i in range(n) if i not in elim]
    A_e = A.extract(list(range(nullity)), elim)
    A_k = A.extract(list(range(nullity)), kept)
    solved, ok = lim.attempt_on_matrix(deadline, A_e.row_join(A_k), lambda: -lu_solve(A_e, A_k))
    if not ok:
        raise VibcalcError("the static condensation is too large to do symbolically", hint="give the parameters values")
    solved = solved.applyfunc(lambda e: su.simplified(e, deadline) if e.free_symbols else e)
    T = sp.zeros(n, len(kept))
    for col, i in enumerate(kept):
        T[i, col] = 1
    for row, i in enumerate(elim):
        for col in range(len(kept)):
            T[i, col] = solved[row, col]

    def project(matrix: sp.Matrix) -> sp.Matrix:
        return (T.T * matrix * T).applyfunc(lambda e: su.simplified(e, deadline) if e.free_symbols else e)

    basis = T if lin.tangent_basis is None else lin.tangent_basis * T
    reduced = Linearization(
        coordinates=tuple(names[i] for i in kept),
        mass_matrix=project(symbolic.mass_matrix),
        damping_matrix=project(C),
        gyroscopic_matrix=project(G),
        stiffness_matrix=project(K),
        potential_stiffness=project(symbolic.potential_stiffness),
        circulatory=project(symbolic.circulatory),
        tangent_basis=basis,
        with_multipliers=lin.with_multipliers,
    )
    kept_symbols = [sp.Symbol(names[i]) for i in kept]
    relations = tuple(
        sp.Eq(sp.Symbol(names[i]), sum((T[i, c] * kept_symbols[c] for c in range(len(kept))), sp.Integer(0)))
        for i in elim
    )
    directions = []
    for j in range(nullity):
        column = Z[:, j] if lin.tangent_basis is None else lin.tangent_basis * Z[:, j]
        big = max(range(column.shape[0]), key=lambda i: abs(complex(_numbers(sp.Matrix([column[i]]), values)[0, 0])))
        directions.append(tuple((column / column[big]).applyfunc(lambda e: su.simplified(e, deadline))))
    return Condensation(
        condensed=tuple(names[i] for i in elim),
        kept=tuple(names[i] for i in kept),
        relations=relations,
        massless_directions=tuple(directions),
        everywhere=everywhere,
        reduced=reduced,
    )


def massless_modes(found: tuple[Mode, ...] | list[Mode], condensation: Condensation, values: dict) -> tuple[Mode, ...]:
    """The modes of the reduced system, then one entry per condensed direction (no vibration of its own)."""
    out = list(found)
    for direction in condensation.massless_directions:
        numbers = _numbers(sp.Matrix(direction), values)
        out.append(Mode(len(out) + 1, "massless", shape=[float(x) for x in numbers[:, 0]]))
    return tuple(replace(md, index=i + 1) for i, md in enumerate(out))
