"""The benchmark bicycle (Meijaard, Papadopoulos, Ruina & Schwab 2007) from its four bodies, linearized with
numbers put in early, without vibcalc: what vibcalc's whipple-bicycle.txt must reproduce.

The recipe (sympy for the derivatives of the positions and rotation matrices only, then numpy):

1. about the straight upright run (q = 0, x' = v, spins v/rR, v/rF) the Lagrangian's coefficients do not
   depend on the coordinates that move, so the linearized Lagrange equations are those of L's second-order
   Taylor polynomial: M = ∂²L/∂q̇², G = ∂²L/∂q̇∂q − (∂²L/∂q∂q̇), K = −∂²L/∂q²; with v_G = J(q) q̇ and ω = W(q) q̇
   these need J, W and their first and second derivatives at the reference only;
2. the constraint forces there, E* = −∂L/∂q = Φ_qᵀ μ + Aᵀ λ (μ the front wheel's normal force, here 309.3 N),
   add −μ ∂²Φ/∂q² − ∂(Aᵀλ)/∂q to K;
3. the contact Φ(q) = 0 makes the pitch dependent (δq = T δz), the four rolling rows A δq̇ + ∂(A q̇*)/∂q δq = 0
   make the speeds δż = B̃ δu + W̃ δz, u = (φ', δ', θ_R'); multiplying by (T B̃)ᵀ removes the multipliers.

Beside it, for ``simulate`` of the bicycle: the paper's own linear model M q̈ + v C1 q̇ + (g K0 + v² K2) q = 0 in
(lean, steer) with its published matrices, integrated with scipy (:func:`paper_lean_and_steer`), and T + V of
the same four bodies (:func:`benchmark_bicycle_energy`).
"""

from __future__ import annotations

import numpy as np
import sympy as sp

NAMES = ("x", "y", "psi", "phi", "theta", "delta", "thR", "thF")
TABLE_1 = dict(
    g=9.81, w=1.02, c=0.08, rR=0.3, mR=2, IRxx=0.0603, IRyy=0.12, xB=0.3, zB=0.9, mB=85, IBxx=9.2, IByy=11,
    IBzz=2.8, IBxz=-2.4, xH=0.9, zH=0.7, mH=4, IHxx=0.05892, IHyy=0.06, IHzz=0.00708, IHxz=0.00756, rF=0.35,
    mF=3, IFxx=0.1405, IFyy=0.28,
)  # fmt: skip


def _rotation(axis: int, a):
    c, s = sp.cos(a), sp.sin(a)
    if axis == 0:
        return sp.Matrix([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == 1:
        return sp.Matrix([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return sp.Matrix([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def _bodies():
    """q, Table 1's numbers, the four bodies (mass, centre, rotation matrix, inertia about the centre in the
    body's axes) and the front wheel's centre and rotation, built from the paper's geometry (z up)."""
    q = sp.symbols(NAMES, real=True)
    x, y, psi, phi, theta, delta, thR, thF = q
    P = {k: sp.Float(val, 30) for k, val in TABLE_1.items()}
    lam = sp.pi.evalf(30) / 10
    L = _rotation(2, psi) * _rotation(0, phi)
    R, B = L * _rotation(1, thR), L * _rotation(1, theta)
    H = B * _rotation(1, -lam) * _rotation(2, delta) * _rotation(1, lam)
    F = H * _rotation(1, thF)
    GR = sp.Matrix([x, y, 0]) + P["rR"] * L[:, 2]
    S = GR + (P["w"] + P["c"]) * B[:, 0] - P["rR"] * B[:, 2]  # where the steer axis meets the ground, upright
    GB = GR + P["xB"] * B[:, 0] + (P["zB"] - P["rR"]) * B[:, 2]
    GH = S + (P["xH"] - P["w"] - P["c"]) * H[:, 0] + P["zH"] * H[:, 2]
    GF = S - P["c"] * H[:, 0] + P["rF"] * H[:, 2]
    IB = sp.Matrix([[P["IBxx"], 0, P["IBxz"]], [0, P["IByy"], 0], [P["IBxz"], 0, P["IBzz"]]])
    IH = sp.Matrix([[P["IHxx"], 0, P["IHxz"]], [0, P["IHyy"], 0], [P["IHxz"], 0, P["IHzz"]]])
    bodies = [
        (P["mR"], GR, R, sp.diag(P["IRxx"], P["IRyy"], P["IRxx"])),
        (P["mB"], GB, B, IB),
        (P["mH"], GH, H, IH),
        (P["mF"], GF, F, sp.diag(P["IFxx"], P["IFyy"], P["IFxx"])),
    ]
    return q, P, bodies, GF, F


def _body_rates(q, Rm):
    """Columns: the body-axes angular velocity per unit rate of each coordinate (ω = Rᵀ Ṙ)."""
    columns = []
    for qi in q:
        Wm = Rm.T * Rm.diff(qi)
        columns.append(sp.Matrix([Wm[2, 1], Wm[0, 2], Wm[1, 0]]))
    return sp.Matrix.hstack(*columns)


def benchmark_bicycle_energy():
    """T + V of the four bodies as a function of (q, q̇) (numpy arrays in NAMES' order): ½ m v_G·v_G +
    ½ ωᵀIω per body, V = Σ m g z_G."""
    q, P, bodies, _, _ = _bodies()
    qv, qd = sp.Matrix(q), sp.Matrix(sp.symbols([f"{name}_d" for name in NAMES], real=True))
    total = sp.Integer(0)
    for mass, G, Rm, inertia in bodies:
        v, w = G.jacobian(qv) * qd, _body_rates(q, Rm) * qd
        total += mass * (v.dot(v)) / 2 + (w.T * inertia * w)[0] / 2 + mass * P["g"] * G[2]
    f = sp.lambdify([list(q), list(qd)], total, "numpy")
    return lambda position, rate: float(f(list(position), list(rate)))


def benchmark_bicycle_contact():
    """The front wheel's contact Φ(q) = z of its lowest point (0 on the ground) as a function of q."""
    q, P, _, GF, F = _bodies()
    f = sp.lambdify([list(q)], GF[2] - P["rF"] * sp.sqrt(1 - F[2, 1] ** 2), "numpy")
    return lambda position: float(f(list(position)))


# The paper's linearized equations with its benchmark's numbers (M, C1, K0, K2 to 14 digits):
# M q̈ + v C1 q̇ + (g K0 + v² K2) q = 0, q = (φ, δ) with its z down: positive lean and steer to the right.
# Here z is up and the steer turns about an upward axis, so vibcalc's δ is the paper's −δ (its φ the same):
# PAPER_SIGNS maps one to the other.
PAPER_M = np.array([[80.81722, 2.31941332208709], [2.31941332208709, 0.29784188199686]])
PAPER_C1 = np.array([[0.0, 33.86641391492494], [-0.85035641456978, 1.68540397397560]])
PAPER_K0 = np.array([[-80.95, -2.59951685249872], [-2.59951685249872, -0.80329488458618]])
PAPER_K2 = np.array([[0.0, 76.59734589573222], [0.0, 2.65431523794604]])
PAPER_SIGNS = np.diag([1.0, -1.0])


def paper_state_matrix(v: float, g: float = 9.81) -> np.ndarray:
    """ẋ = A x for x = (φ, δ, φ', δ') of the paper's linear model (its signs)."""
    M = PAPER_M
    return np.block(
        [
            [np.zeros((2, 2)), np.eye(2)],
            [-np.linalg.solve(M, g * PAPER_K0 + v**2 * PAPER_K2), -np.linalg.solve(M, v * PAPER_C1)],
        ]
    )


def paper_lean_and_steer(v: float, start, times) -> np.ndarray:
    """(φ, δ) at ``times`` of the paper's linear model from ``start`` = (φ, δ, φ', δ'), both in vibcalc's signs
    (z up); integrated with scipy (rtol 1e-12)."""
    from scipy.integrate import solve_ivp

    S = np.kron(np.eye(2), PAPER_SIGNS)
    A = paper_state_matrix(v)
    times = np.asarray(times, dtype=float)
    solution = solve_ivp(lambda t, x: A @ x, (0, times[-1]), S @ np.asarray(start, dtype=float), t_eval=times,
                         rtol=1e-12, atol=1e-15)  # fmt: skip
    return (S @ solution.y)[:2].T


def benchmark_bicycle_eigenvalues(v: float = 5.0) -> np.ndarray:
    """The six roots of the straight run at speed v: weave, capsize, castering and two zeros (Table 2)."""
    q, P, bodies, GF, F = _bodies()
    _, GR, R, _ = bodies[0]
    n = len(q)
    qv = sp.Matrix(q)
    rates = np.array([v, 0, 0, 0, 0, 0, v / TABLE_1["rR"], v / TABLE_1["rF"]])
    upright = dict.fromkeys(q, 0)

    def at(e) -> float:
        return float(e.xreplace(upright)) if isinstance(e, sp.Basic) else float(e)

    def body_rates(Rm):
        return _body_rates(q, Rm)

    Hvv, Hqv, Hqq, Lq = (np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, n)), np.zeros(n))
    for mass, G, Rm, inertia in bodies:
        m = at(mass)
        for J, weight in ((G.jacobian(qv), m * np.eye(3)), (body_rates(Rm), np.array(inertia, dtype=float))):
            J0 = np.array([[at(e) for e in row] for row in J.tolist()])
            dJ = np.array([[[at(J[a, j].diff(ql)) for ql in q] for j in range(n)] for a in range(3)])
            moving = J * sp.Matrix(rates)
            d2 = np.array([[[at(moving[a].diff(ql, qk)) for qk in q] for ql in q] for a in range(3)])
            w0, dv = J0 @ rates, np.einsum("ajl,j->al", dJ, rates)
            Hvv += J0.T @ weight @ J0
            Hqv += dv.T @ weight @ J0 + np.einsum("a,ab,bjl->lj", w0, weight, dJ)
            Hqq += dv.T @ weight @ dv + np.einsum("a,ab,blk->lk", w0, weight, d2)
            Lq += w0 @ weight @ dv
        Lq -= np.array([at(m * P["g"] * G[2].diff(ql)) for ql in q])
        Hqq -= np.array([[at(m * P["g"] * G[2].diff(ql, qk)) for qk in q] for ql in q])

    def rolling(G, Rm, r, s):  # s v_P horizontal, per unit rate: s J − r (ω × (e_z − a_z a))
        a = Rm[:, 1]
        up = sp.Matrix([0, 0, 1]) - a[2] * a
        Wg = Rm * body_rates(Rm)
        J = G.jacobian(qv)
        turning = sp.Matrix.hstack(*[Wg[:, j].cross(up) for j in range(n)])
        return [s * J[i, :] - r * turning[i, :] for i in (0, 1)]

    contact = GF[2] - P["rF"] * sp.sqrt(1 - F[2, 1] ** 2)
    rows = rolling(GR, R, P["rR"], GR[2] / P["rR"]) + rolling(GF, F, P["rF"], sp.sqrt(1 - F[2, 1] ** 2))
    A0 = np.array([[at(e) for e in row] for row in rows])
    A_rates = np.array([[at(sum(row[j] * rates[j] for j in range(n)).diff(ql)) for ql in q] for row in rows])
    Phi_q = np.array([at(contact.diff(ql)) for ql in q])
    Phi_qq = np.array([[at(contact.diff(ql, qk)) for qk in q] for ql in q])
    N = np.vstack([Phi_q[None, :], A0])
    forces, *_ = np.linalg.lstsq(N.T, -Lq, rcond=None)
    assert np.linalg.norm(N.T @ forces + Lq) < 1e-9 * max(1.0, np.linalg.norm(Lq)), "not a steady motion"
    mu, lam_rows = forces[0], forces[1:]
    dAT = np.zeros((n, n))
    for k, row in enumerate(rows):
        dAT += lam_rows[k] * np.array([[at(row[i].diff(ql)) for ql in q] for i in range(n)])
    M, G_, K = Hvv, Hqv.T - Hqv, -Hqq - mu * Phi_qq - dAT
    pitch = NAMES.index("theta")
    kept = [i for i in range(n) if i != pitch]
    T = np.zeros((n, n - 1))
    for j, i in enumerate(kept):
        T[i, j] = 1
    T[pitch, :] = -Phi_q[kept] / Phi_q[pitch]
    At, Ht = A0 @ T, A_rates @ T
    z = [NAMES[i] for i in kept]
    free = [z.index(s) for s in ("phi", "delta", "thR")]
    bound = [j for j in range(n - 1) if j not in free]
    Bt, Wt = np.zeros((n - 1, 3)), np.zeros((n - 1, n - 1))
    for k, j in enumerate(free):
        Bt[j, k] = 1
    Bt[bound, :] = -np.linalg.solve(At[:, bound], At[:, free])
    Wt[bound, :] = -np.linalg.solve(At[:, bound], Ht)
    TB = T @ Bt
    Mr, Cr, Kr = TB.T @ M @ T, TB.T @ G_ @ T, TB.T @ K @ T
    Ml, Dl, Kz = Mr @ Bt, (Mr @ Wt + Cr) @ Bt, (Mr @ Wt + Cr) @ Wt + Kr
    others = [j for j in range(n - 1) if j not in free]
    assert np.max(np.abs(Kz[:, others])) < 1e-9 * np.max(np.abs(Kz)), "an ignorable coordinate appears"
    Kl = Kz[:, free]
    state = np.block([[np.zeros((3, 3)), np.eye(3)], [-np.linalg.solve(Ml, Kl), -np.linalg.solve(Ml, Dl)]])
    return np.linalg.eigvals(state)
