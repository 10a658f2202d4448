"""Reference answers computed from first principles, one function per system.

Each function states its source. None of them reads vibcalc: the matrices are
built by hand, by sympy.physics.mechanics (LagrangesMethod with forces and
``linearize``), from a textbook closed form, or by integrating with scipy.
"""

from __future__ import annotations

import math

import numpy as np

# --------------------------------------------------------------------------
# linear algebra shared by every system
# --------------------------------------------------------------------------


def state_space_eigenvalues(M, C, K):
    """Eigenvalues s of M q'' + C q' + K q = 0 (K may be non-symmetric).

    First-order form x = (q, q'), A = [[0, I], [-M^-1 K, -M^-1 C]]
    (Meirovitch, Fundamentals of Vibrations, sec. 7.x); numpy.linalg.eigvals.
    """
    M = np.asarray(M, dtype=float)
    n = M.shape[0]
    C = np.zeros((n, n)) if C is None else np.asarray(C, dtype=float)
    K = np.asarray(K, dtype=float)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    return np.linalg.eigvals(A)


def undamped_frequencies(M, K):
    """Natural frequencies from det(K - w^2 M) = 0 (symmetric M > 0, K): scipy eigh."""
    from scipy.linalg import eigh

    w2 = eigh(np.asarray(K, float), np.asarray(M, float), eigvals_only=True)
    return np.sqrt(np.clip(w2, 0.0, None))


def modal_summary(s):
    """Per conjugate pair of eigenvalues: (|s|, zeta = -Re s/|s|, omega_d = |Im s|), by |s|."""
    s = np.asarray(s, dtype=complex)
    upper = sorted((x for x in s if x.imag > 1e-12 * max(1.0, abs(x))), key=abs)
    return [(abs(x), -x.real / abs(x), x.imag) for x in upper]


# --------------------------------------------------------------------------
# item 1 and capability 9: constant horizontal force on a pendulum
# --------------------------------------------------------------------------


def pendulum_horizontal_force(m=1.0, l=1.0, g=9.81, F=5.0):
    """(theta0, omega) of a pendulum pushed by a constant horizontal force F.

    sympy.physics.mechanics: a particle on a massless rod, gravity and the
    force (F, 0) applied at the bob through LagrangesMethod's forcelist; the
    equilibrium from the linearized equations' constant term, then K.
    Closed form (statics + small oscillations): tan(theta0) = F/(m g),
    omega^2 = sqrt(g^2 + (F/m)^2)/l.
    """
    import sympy as sp
    import sympy.physics.mechanics as me

    th = me.dynamicsymbols("theta")
    N = me.ReferenceFrame("N")
    O = me.Point("O")
    O.set_vel(N, 0)
    P = O.locatenew("P", l * sp.sin(th) * N.x - l * sp.cos(th) * N.y)
    P.set_vel(N, P.pos_from(O).dt(N))
    bob = me.Particle("bob", P, m)
    bob.potential_energy = m * g * P.pos_from(O).dot(N.y)
    L = me.Lagrangian(N, bob)
    lm = me.LagrangesMethod(L, [th], forcelist=[(P, F * N.x)], frame=N)
    lm.form_lagranges_equations()
    # static equation: the EOM with theta' = theta'' = 0
    static = (
        lm.eom[0]
        .subs([(th.diff(me.dynamicsymbols._t, 2), 0), (th.diff(me.dynamicsymbols._t), 0)])
        .subs(th, sp.Symbol("x"))
    )
    x = sp.Symbol("x")
    theta0 = float(sp.nsolve(static, x, math.atan2(F, m * g)))
    Mlin = lm.mass_matrix[0, 0].subs(th, theta0)
    # K = d(EOM residual)/d theta at the equilibrium (forcing sits in eom)
    residual = lm.eom[0].subs([(th.diff(me.dynamicsymbols._t, 2), 0), (th.diff(me.dynamicsymbols._t), 0)])
    Klin = sp.diff(residual.subs(th, x), x).subs(x, theta0)
    omega = math.sqrt(float(Klin / Mlin))
    closed = math.sqrt(math.hypot(g, F / m) / l)
    assert abs(omega - closed) < 1e-12 * closed
    return theta0, omega


def pendulum_constant_moment(m=1.0, l=1.0, g=9.81, M0=3.0):
    """(theta0, omega) of a pendulum under a constant moment M0.

    sympy.physics.mechanics: the bob's frame B is rotated by theta about N.z
    and carries the torque M0 N.z (LagrangesMethod forcelist). Closed form:
    m g l sin(theta0) = M0, omega^2 = g cos(theta0)/l.
    """
    import sympy as sp
    import sympy.physics.mechanics as me

    th = me.dynamicsymbols("theta")
    N = me.ReferenceFrame("N")
    B = N.orientnew("B", "Axis", [th, N.z])
    O = me.Point("O")
    O.set_vel(N, 0)
    P = O.locatenew("P", -l * B.y)
    P.v2pt_theory(O, N, B)
    bob = me.Particle("bob", P, m)
    bob.potential_energy = m * g * P.pos_from(O).dot(N.y)
    lm = me.LagrangesMethod(me.Lagrangian(N, bob), [th], forcelist=[(B, M0 * N.z)], frame=N)
    lm.form_lagranges_equations()
    x = sp.Symbol("x")
    residual = lm.eom[0].subs([(th.diff(me.dynamicsymbols._t, 2), 0), (th.diff(me.dynamicsymbols._t), 0)]).subs(th, x)
    theta0 = float(sp.nsolve(residual, x, 0.1))
    omega = math.sqrt(float(sp.diff(residual, x).subs(x, theta0) / lm.mass_matrix[0, 0].subs(th, theta0)))
    closed_theta = math.asin(M0 / (m * g * l))
    assert abs(theta0 - closed_theta) < 1e-10
    assert abs(omega - math.sqrt(g * math.cos(closed_theta) / l)) < 1e-10
    return theta0, omega


# --------------------------------------------------------------------------
# item 2: Ziegler's follower-force double pendulum
# --------------------------------------------------------------------------


def ziegler_matrices(P=None, m=None, l=None, k=None):
    """Linearized (M, K) of Ziegler's double pendulum about the upright position.

    Ziegler, Principles of Structural Stability (1968): links l, torsion
    springs k at the base and the middle joint, masses 2m (middle joint) and m
    (tip), a compressive follower force P at the tip along the upper link.
    Built with sympy.physics.mechanics.LagrangesMethod (absolute link angles,
    the force in the forcelist), linearized with ``linearize`` about 0.
    Symbols where an argument is None. K is non-symmetric (circulatory).
    """
    import sympy as sp
    import sympy.physics.mechanics as me

    P_, m_, l_, k_ = sp.symbols("P m l k", positive=True)
    q1, q2 = me.dynamicsymbols("theta1 theta2")
    N = me.ReferenceFrame("N")
    O = me.Point("O")
    O.set_vel(N, 0)
    A = O.locatenew("A", l_ * sp.sin(q1) * N.x + l_ * sp.cos(q1) * N.y)
    A.set_vel(N, A.pos_from(O).dt(N))
    B = A.locatenew("B", l_ * sp.sin(q2) * N.x + l_ * sp.cos(q2) * N.y)
    B.set_vel(N, B.pos_from(O).dt(N))
    pa = me.Particle("pa", A, 2 * m_)
    pb = me.Particle("pb", B, m_)
    pa.potential_energy = k_ / 2 * q1**2
    pb.potential_energy = k_ / 2 * (q2 - q1) ** 2
    direction = -(B.pos_from(A)) / l_  # from the tip towards the middle joint
    lm = me.LagrangesMethod(me.Lagrangian(N, pa, pb), [q1, q2], forcelist=[(B, P_ * direction)], frame=N)
    lm.form_lagranges_equations()
    tt = me.dynamicsymbols._t
    op = {q1: 0, q2: 0, q1.diff(tt): 0, q2.diff(tt): 0, q1.diff(tt, 2): 0, q2.diff(tt, 2): 0}
    A_lin, _, _ = lm.linearize(
        q_ind=[q1, q2], qd_ind=[q1.diff(tt), q2.diff(tt)], op_point=op, A_and_B=True, simplify=True
    )
    # x' = A_lin x with x = (q, q'), so q'' = A_lin[2:, :2] q and K = -M A_lin[2:, :2]
    Mq = lm.mass_matrix.subs(op)
    Kq = -Mq * A_lin[2:, :2]
    assert A_lin[2:, 2:] == sp.zeros(2, 2)
    subs = {s: v for s, v in ((P_, P), (m_, m), (l_, l), (k_, k)) if v is not None}
    return sp.simplify(Mq.subs(subs)), sp.simplify(Kq.subs(subs))


def ziegler_pendulum(P, m=1.0, l=1.0, k=10.0):
    """State-space eigenvalues s of Ziegler's pendulum (see ziegler_matrices)."""
    Mq, Kq = ziegler_matrices(P, m, l, k)
    return state_space_eigenvalues(np.array(Mq, float), None, np.array(Kq, float))


def ziegler_flutter_onset():
    """P l/k at which Ziegler's pendulum starts to flutter: 7/2 - sqrt(2).

    det(K - w M) = 0 is quadratic in w = omega^2; flutter starts where its
    discriminant vanishes (the two real roots w merge and turn complex). Exact
    with sympy from ziegler_matrices.
    """
    import sympy as sp

    Mq, Kq = ziegler_matrices()
    P, k, l, w = sp.symbols("P k l w", positive=True)
    p = sp.Symbol("p", positive=True)
    poly = sp.Poly(sp.expand((Kq - w * Mq).det().subs(P, p * k / l)), w)
    disc = sp.simplify(sp.discriminant(poly.as_expr(), w))
    roots = [r for r in sp.solve(disc, p) if r.is_positive]
    return min(roots, key=lambda r: float(r))


# --------------------------------------------------------------------------
# item 3: asymmetric shaft with stationary dampers
# --------------------------------------------------------------------------


def shaft_stationary_dampers(m=1.0, kx=4.0, ky=1.0, c=0.2, Omega=0.5):
    """(M, C, K) in the turning frame and the state-space eigenvalues.

    A mass m at P = R(Omega t) (x, y); springs kx, ky act on the turning-frame
    coordinates; two dampers c stand still in the inertial frame:
    T = m/2 |P'|^2, V = kx x^2/2 + ky y^2/2, D = c/2 (P'.x^2 + P'.y^2).
    Lagrange's equations with Rayleigh's D (Meirovitch, Methods of Analytical
    Dynamics, ch. 4), formed with sympy and linearized by taking Jacobians in
    q'', q', q at 0; the coefficients come out independent of t. Expected:
    C = c I + 2 m Omega J, K = diag(kx, ky) - m Omega^2 I + c Omega J with
    J = [[0, -1], [1, 0]] (c Omega J is the circulatory part).
    """
    import sympy as sp

    t = sp.Symbol("t")
    x, y = sp.Function("x")(t), sp.Function("y")(t)
    W = sp.nsimplify(Omega)
    R = sp.Matrix([[sp.cos(W * t), -sp.sin(W * t)], [sp.sin(W * t), sp.cos(W * t)]])
    P = R * sp.Matrix([x, y])
    v = P.diff(t)
    T = sp.nsimplify(m) / 2 * (v.T * v)[0]
    V = sp.nsimplify(kx) / 2 * x**2 + sp.nsimplify(ky) / 2 * y**2
    D = sp.nsimplify(c) / 2 * (v[0] ** 2 + v[1] ** 2)
    q = [x, y]
    qd = [a.diff(t) for a in q]
    qdd = [a.diff(t, 2) for a in q]
    eqs = [sp.diff(T.diff(qd[i]), t) - T.diff(q[i]) + V.diff(q[i]) + D.diff(qd[i]) for i in range(2)]
    zero = {a: 0 for a in qdd + qd + q}

    def jac(wrt):
        return sp.Matrix([[sp.simplify(sp.diff(e, s).subs(zero)) for s in wrt] for e in eqs])

    Mm, Cm, Km = jac(qdd), jac(qd), jac(q)
    for mat in (Mm, Cm, Km):
        assert not mat.has(t), "the linearized coefficients should not depend on t"
    Mn, Cn, Kn = (np.array(mat, dtype=float) for mat in (Mm, Cm, Km))
    return Mn, Cn, Kn, state_space_eigenvalues(Mn, Cn, Kn)


# --------------------------------------------------------------------------
# item 4: pendulum with a vertically shaken pivot (Floquet)
# --------------------------------------------------------------------------


def shaken_pendulum_floquet(l=1.0, g=9.81, a=0.1, W=60.0, upright=True):
    """Floquet multipliers of the pendulum whose pivot moves as y = a cos(W t).

    Linearized equation from the Lagrangian (sympy): with the pivot
    acceleration y_S'' = -a W^2 cos(W t), about theta = pi:
    psi'' = (g - a W^2 cos(W t))/l psi, about theta = 0 the sign flips
    (Mathieu's equation; Landau & Lifshitz, Mechanics, sec. 27 and 30). The
    monodromy matrix is integrated over one period 2 pi/W with scipy's
    solve_ivp; returns (multipliers, characteristic exponents Re log(mu)/T,
    stable). Kapitza's approximate threshold for the upright position:
    a^2 W^2 > 2 g l.
    """
    import sympy as sp
    from scipy.integrate import solve_ivp

    t = sp.Symbol("t")
    th = sp.Function("theta")(t)
    yS = a * sp.cos(W * t)
    Px, Py = l * sp.sin(th), yS - l * sp.cos(th)
    T = (Px.diff(t) ** 2 + Py.diff(t) ** 2) / 2
    V = g * Py
    eq = sp.diff(T.diff(th.diff(t)), t) - T.diff(th) + V.diff(th)
    theta0 = sp.pi if upright else 0
    e = sp.Symbol("e")
    lin = sp.series(eq.subs(th, theta0 + e * sp.Function("u")(t)).doit(), e, 0, 2).removeO().coeff(e)
    u = sp.Function("u")(t)
    m_coef = sp.simplify(lin.coeff(u.diff(t, 2)))
    rest = sp.expand(lin - m_coef * u.diff(t, 2))
    assert not rest.has(u.diff(t))
    k_coef = sp.simplify(rest.coeff(u))
    kfun = sp.lambdify(t, k_coef / m_coef, "math")

    period = 2 * math.pi / W

    def rhs(time, z):
        return [z[1], -kfun(time) * z[0]]

    cols = []
    for z0 in ([1.0, 0.0], [0.0, 1.0]):
        sol = solve_ivp(rhs, (0.0, period), z0, rtol=1e-11, atol=1e-13, method="DOP853")
        cols.append(sol.y[:, -1])
    monodromy = np.array(cols).T
    mu = np.linalg.eigvals(monodromy)
    exponents = np.log(np.abs(mu)) / period
    stable = bool(np.all(np.abs(mu) <= 1 + 1e-6))
    return mu, exponents, stable


# --------------------------------------------------------------------------
# item 5, 6, 8, 9a, 10, 11: hand-built matrices and closed forms
# --------------------------------------------------------------------------


def swinging_atwood(M=1.0, m=1.0, g=9.81, r=1.0):
    """Frequencies of the swinging Atwood machine about theta = 0 at radius r, M = m.

    Tufillaro et al., Am. J. Phys. 52 (1984): T = (M + m) r'^2/2 + m r^2 theta'^2/2,
    V = g r (M - m cos theta). With M = m every r is an equilibrium: the
    Hessian is diag(0, m g r), so omega = 0 and sqrt(g/r).
    """
    assert M == m
    Mm = np.diag([M + m, m * r * r])
    Km = np.diag([0.0, m * g * r])
    return undamped_frequencies(Mm, Km)


def rolling_cylinder_spring_at_top(m=1.0, k=100.0):
    """omega of a rolling cylinder with a spring at the top of its rim.

    Energy method (Rao, Mechanical Vibrations, ch. 2): T = 3/4 m x'^2 (solid
    cylinder rolling), the rim's top moves 2x, V = k (2x)^2/2: omega^2 = 8k/(3m).
    """
    return math.sqrt(8 * k / (3 * m))


def quarter_car(ms=250.0, mu=40.0, ks=16000.0, cs=1000.0, kt=160000.0):
    """(undamped omega_n, damped eigenvalues) of the quarter-car model.

    Gillespie, Fundamentals of Vehicle Dynamics, ch. 5: M = diag(ms, mu),
    K = [[ks, -ks], [-ks, ks + kt]], C = [[cs, -cs], [-cs, cs]].
    """
    M = np.diag([ms, mu])
    K = np.array([[ks, -ks], [-ks, ks + kt]])
    C = np.array([[cs, -cs], [-cs, cs]])
    return undamped_frequencies(M, K), state_space_eigenvalues(M, C, K)


def cartesian_spring_pendulum(m=1.0, k=100.0, L=1.0, g=9.81):
    """(y0, omegas) of the spring pendulum in Cartesian coordinates, hanging.

    V = k/2 (r - L)^2 + m g y with r = sqrt(x^2 + y^2): the hanging
    equilibrium is x = 0, y0 = -(L + m g/k); the Hessian there is
    diag(k (1 - L/r0), k) with r0 = |y0| (checked here with sympy).
    """
    import sympy as sp

    x, y = sp.symbols("x y", real=True)
    V = sp.nsimplify(k) / 2 * (sp.sqrt(x**2 + y**2) - sp.nsimplify(L)) ** 2 + sp.nsimplify(m * g) * y
    y0 = -(L + m * g / k)
    at = {x: 0, y: sp.nsimplify(y0)}
    assert abs(float(sp.diff(V, y).subs(at))) < 1e-12
    H = np.array(sp.hessian(V, (x, y)).subs(at), dtype=float)
    return y0, undamped_frequencies(m * np.eye(2), H)


def rotating_frame_oscillator(m=1.0, kx=1.0, ky=2.0, Omega=3.0):
    """State-space eigenvalues of a mass on springs kx, ky in a frame turning at Omega.

    Meirovitch, Methods of Analytical Dynamics (gyroscopic systems):
    M = m I, G = 2 m Omega J, K = diag(kx, ky) - m Omega^2 I. When kx, ky <
    m Omega^2 it is gyroscopically stabilised (all s imaginary) for Omega
    large enough.
    """
    J = np.array([[0.0, -1.0], [1.0, 0.0]])
    M = m * np.eye(2)
    G = 2 * m * Omega * J
    K = np.diag([kx, ky]) - m * Omega**2 * np.eye(2)
    return state_space_eigenvalues(M, G, K)


def massless_slider_pendulum(m=0.5, l=0.8, k=50.0, g=9.81):
    """omega of a pendulum hanging from a massless slider held by a spring k.

    M = m [[1, l], [l, l^2]] (singular), K = diag(k, m g l); the one finite
    root of det(K - w^2 M) = 0 (scipy.linalg.eig) equals the springs-in-series
    closed form omega^2 = k g/(m g + k l).
    """
    from scipy.linalg import eig

    M = m * np.array([[1.0, l], [l, l * l]])
    K = np.diag([k, m * g * l])
    w2 = eig(K, M, right=False)
    finite = [v.real for v in w2 if np.isfinite(v) and abs(v) < 1e12]
    assert len(finite) == 1
    omega = math.sqrt(finite[0])
    closed = math.sqrt(k * g / (m * g + k * l))
    assert abs(omega - closed) < 1e-9 * closed
    return omega


def spherical_pendulum_steady(l=1.0, g=9.81, theta0=0.6):
    """omega of small oscillations about the steady conical motion at theta0.

    Routh's procedure (Goldstein, Classical Mechanics, sec. 3.x; Greenwood,
    Principles of Dynamics): phi is cyclic, p = m l^2 sin^2(theta) phi'
    is conserved; V_eff = p^2/(2 m l^2 sin^2 theta) - m g l cos theta with p
    chosen so that V_eff'(theta0) = 0; omega^2 = V_eff''(theta0)/(m l^2).
    Closed form: omega^2 = (g/l)(1 + 3 cos^2 theta0)/cos theta0.
    """
    import sympy as sp

    th, p = sp.symbols("theta p", positive=True)
    m = 1
    Veff = p**2 / (2 * m * l**2 * sp.sin(th) ** 2) - m * g * l * sp.cos(th)
    p2 = sp.solve(sp.diff(Veff, th).subs(th, theta0), p**2)
    p2 = [v for v in p2 if v.is_positive]
    if not p2:
        p_val = sp.solve(sp.diff(Veff, th).subs(th, theta0), p)
        p_val = [v for v in p_val if v.is_positive][0]
    else:
        p_val = sp.sqrt(p2[0])
    omega = math.sqrt(float(sp.diff(Veff, th, 2).subs({th: theta0, p: p_val}) / (m * l**2)))
    c = math.cos(theta0)
    closed = math.sqrt(g / l * (1 + 3 * c * c) / c)
    assert abs(omega - closed) < 1e-9 * closed
    return omega
