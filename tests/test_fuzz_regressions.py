"""Minimal reproducers of the crash classes the generative fuzzer found
(tests/fuzz/FINDINGS.md). Each runs in the fuzzer's forked, time-limited
child and asserts the fuzz property: a result or a clean VibcalcError (under
the runner's short deadline a slow case is a clean E301). A test that checks
an answer gives it ANSWER_SECONDS instead. How long a case took
decides nothing here: the runner's CPU watchdog only stops a case that never
ends. Those that fail today are strict xfails: a fix flips them to XPASS,
which fails the run until the marker is removed.
"""

from __future__ import annotations

import pytest
from fuzz import runner

# A test that checks an answer (a number, or the reason named in a refusal) gives the command this many
# seconds of CPU, not the fuzz property's 1.5 s: on a slower or loaded machine the short budget turns the
# answer into a deadline error, and what the test sees would depend on the machine's speed (CI's run of
# c75926e failed so). The runner's CPU watchdog (CPU_HANG, 20 s) still stops a case that never ends.
ANSWER_SECONDS = 15.0


def _assert_clean(text: str, command: str) -> None:
    [outcome] = runner.run(text, (command,))
    assert outcome.kind in ("ok", "clean"), f"{outcome.kind}: {outcome.type}: {outcome.message} at {outcome.where}"


def _case(text, command, reason=None):
    marks = [pytest.mark.xfail(strict=True, reason=reason)] if reason else []
    return pytest.param(text, command, marks=marks, id=f"{command}:{text.splitlines()[-1][:40]}")


SCALAR_END_ZERO = "coordinates: x\nmass 1 at x\nspring 3 between 0 and x\n"
EXP_STRETCH = "coordinates: psi\nmass 1 at psi\nspring 1 stretch exp(psi) - 4\npotential psi^2/2\n"

VERTICAL_SPRING = "coordinates: y\nmass 1 at (0, y)\nspring 2 between (0, 0) and (0, y) length 1\n"
ABS_STRETCH = "coordinates: x\nmass 1 at x\nspring 2 stretch abs(x)\n"
CABLE_THROUGH_O = "coordinates: x\nmass 1 at (x, 0)\ncable 2 between O and (x, 0)\nspring 1 stretch x - 1\n"
SYMBOLIC_PENDULUM_SPRING = (
    "coordinates: theta, phi\nparameters: m1, m2, l1, l2, g\n"
    "point P1 = (l1*sin(theta), -l1*cos(theta))\npoint P2 = P1 + (l2*sin(phi), -l2*cos(phi))\n"
    "mass m1 at P1\nmass m2 at P2\nspring 1 between (1, 0) and P2\ngravity g\n"
)

NUMERIC_THREE_SPRINGS = (
    "coordinates: psi, theta, r\n"
    "mass 9.81 at 2*psi\n"
    "point P1 = (9.81*sin(theta), -9.81*cos(theta))\n"
    "spring 4 between (r, 0) and P1 length 0.5\n"
    "rotor 4 angle theta/9.81\n"
    "spring 1.5 stretch 1.5*r\n"
    "spring 2 between (9.81, -0.25) and (4*sin(psi), -4*cos(psi))\n"
    "kinetic 3*r'^2/2\n"
    "gravity 1.5\n"
    "about theta = -1\n"
)

NAN_STIFFNESS = (
    "coordinates: s, alpha1, phi\nparameters: m1 = 9.81, L2 = 0.25, k3\n"
    "point P1 = (s, s)\nmass m1 at P1\nconstraint phi + phi = L2\nspring k3 stretch sin(alpha1) - (1)\n"
)
TWO_CABLES = (
    "coordinates: phi, y\nmass 1000 at y + 2.5e2\nspring 9.81 stretch y - 1000\n"
    "point P2 = (10*sin(phi), -10*cos(phi))\ncable 10 between (phi, phi) and P2\nmass 1 at P2\n"
    "kinetic 2*y'^2/2\ncable 1.5 between P2 and (0, y)\n"
)
NO_DEGREE_OF_FREEDOM = "coordinates: x\nmass 1 at x\nconstraint x = x/2\nspring 1 stretch x\n"
NOT_A_FLOAT = (
    "coordinates: beta, psi\nparameters: m1, F2 = 3, m3 = 9.81, Tn4\npoint P1 = O\nmass m1 at P1\n"
    "spring 9.81 between (psi, 1000) and P1\nforce F2 on beta\nmass m3 at P1\n"
    "point P2 = (beta*sin(psi), -beta*cos(psi))\ncable Tn4 between P1 and P2\npotential 1e-9*beta^2/2\n"
)
HANG = (
    "coordinates: x, phi\nparameters: m1 = 3, L2 = 1e3, k3 = 3, k4 = 0.5, k5 = 0.1, F6 = 10\n"
    "mass m1 at (x*sin(phi), -x*cos(phi))\ntorsion 1000 angle phi\npoint P1 = (x, x)\n"
    "spring 2.5e2 between P1 and P1 length 1e9\nconstraint phi + x = L2\npotential k3*(x^2 + x^4)\n"
    "spring k4 between O and phi + 2.5e2\nspring k5 between x and x + 2 length 4\nforce -F6*phi' on phi\n"
)

CASES = [
    # F1: a literal number as an end of a `between` spring on a line
    _case(SCALAR_END_ZERO, "check"),
    *[_case(SCALAR_END_ZERO, c) for c in ("freq", "modes", "derive", "verify")],
    # F2: a transcendental stretch whose equilibrium sympy cannot solve (the core now falls back on numbers)
    _case(EXP_STRETCH, "check"),
    _case(EXP_STRETCH, "derive"),
    *[_case(EXP_STRETCH, c) for c in ("freq", "modes", "verify")],
    # F3: a vertical spring between points: |y| becomes a Piecewise that solve refuses
    _case(VERTICAL_SPRING, "check"),
    _case(VERTICAL_SPRING, "derive"),
    *[_case(VERTICAL_SPRING, c) for c in ("freq", "modes", "verify")],
    # F4: abs() in a stretch: the simulation cannot print Derivative(Abs)
    _case(ABS_STRETCH, "freq"),
    _case(ABS_STRETCH, "verify"),
    # F5: a cable whose length |x| has a kink at the equilibrium search: DiracDelta in lambdified code
    _case(CABLE_THROUGH_O, "derive"),
    _case(CABLE_THROUGH_O, "freq"),
    # F6: a symbolic double pendulum with one spring between a fixed point and the bob: > 2 s of CPU
    _case(SYMBOLIC_PENDULUM_SPRING, "freq"),
    # F7: every value given, three coordinates, two springs between pendulum points: 8.5 s of CPU
    _case(NUMERIC_THREE_SPRINGS, "freq"),
    # F8: a symbolic stretch of a coordinate without inertia, next to an eliminated one
    _case(NAN_STIFFNESS, "check"),
    _case(NAN_STIFFNESS, "freq"),
    # F9: two cables and a pendulum: verify's simulation takes 4.5 s of CPU
    _case(TWO_CABLES, "verify"),
    # F11: a symbolic cable tension to a polar point: a symbolic value reaches float()
    _case(NOT_A_FLOAT, "check"),
    _case(NOT_A_FLOAT, "freq"),
    # F12: more than 20 s of CPU in freq (stopped here at 3 s)
    _case(HANG, "check"),
    _case(HANG, "freq"),
    # F10: a constraint that pins the only coordinate (x = x/2 means x = 0): no DOF left
    _case(NO_DEGREE_OF_FREEDOM, "freq"),
    _case(NO_DEGREE_OF_FREEDOM, "verify"),
]


@pytest.mark.parametrize("text, command", CASES)
def test_fuzz_reproducer(text, command):
    _assert_clean(text, command)


def test_abs_stretch_frequency_is_the_smooth_one():
    # |x|^2 = x^2: V = 2 x^2 / 2 with m = 1, so omega^2 = 2 by hand (and verify's simulation agrees)
    [freq, verify] = runner.run(ABS_STRETCH, ("freq", "verify"), seconds=ANSWER_SECONDS)
    assert freq.kind == "ok" and abs(freq.json["modes"][0]["omega_rad_s"] - 2**0.5) < 1e-9
    assert verify.kind == "ok"


@pytest.mark.parametrize("text, coordinate", [(NAN_STIFFNESS, "alpha1"), (NOT_A_FLOAT, "beta")])
def test_a_coordinate_without_inertia_is_named_not_given_a_nan_frequency(text, coordinate, monkeypatch):
    # alpha1 (F8) and beta (F11) appear in no mass: their row of M is zero, so K/M is no frequency.
    # The symbolic solve must finish to get there: a symbolic step is also stopped after 3x its share in
    # wall time, capped by what is left of the run, so on a loaded machine (load 13 on 2 cores) the
    # runner's 1.5 s ended it after ~0.3 s of CPU ("could not find an equilibrium symbolically").
    monkeypatch.setattr(runner, "RUN_SECONDS", 30.0)
    [outcome] = runner.run(text, ("freq",), seconds=ANSWER_SECONDS)
    assert outcome.kind == "clean", outcome
    # named as a missing inertia (condensed or refused), never a frequency of nan
    assert "inertia" in outcome.message and "nan" not in outcome.message


# Found by the long run (tests/fuzz/bulk.py): a damper of coefficient 1 has D = v²/2, whose ∂D/∂v is the
# bare symbol v; xreplace({v: 0}) on a bare symbol returns the Python int 0, and the next xreplace failed.
UNIT_DAMPER = "coordinates: x\nmass 1 at x\nspring 1 stretch x\ndamper 1 rate x'\n"
UNIT_DAMPER_TWO_DOF = "coordinates: alpha1, phi\ndamper 2 between O and phi\ndamper 1 rate alpha1'\n"


@pytest.mark.parametrize("command", ["freq", "modes", "derive", "verify"])
def test_a_unit_damper_is_no_internal_error(command):
    _assert_clean(UNIT_DAMPER, command)
    _assert_clean(UNIT_DAMPER_TWO_DOF, command)


def test_a_unit_damper_has_the_textbook_damped_frequency():
    import numpy as np

    # m x'' + c x' + k x = 0 with m = c = k = 1: the roots of s² + s + 1 (numpy), ζ = c / (2 √(k m)) = 1/2
    roots = np.roots([1.0, 1.0, 1.0])
    [freq] = runner.run(UNIT_DAMPER, ("freq",), seconds=ANSWER_SECONDS)
    assert freq.kind == "ok", freq
    [mode] = freq.json["modes"]
    assert abs(mode["omega_d_rad_s"] - abs(roots[0].imag)) < 1e-9
    assert abs(mode["zeta"] - 0.5) < 1e-9
    assert abs(mode["omega_n_rad_s"] - abs(roots[0])) < 1e-9


# Found by the long run: two cables between the same two points, one coordinate without inertia. At the
# equilibrium the cables have zero length, and the stiffness of T·|θ − φ| there is T·δ(0): not a number.
# It reached float() in the static condensation; the expectation is a clean refusal naming the kink.
CABLES_AT_THEIR_KINK = (
    "coordinates: phi, theta, alpha1\nparameters: m1\nmass m1 at theta + 2\npoint P1 = (alpha1, phi)\n"
    "point P2 = (alpha1, theta)\ncable 4 between P1 and P2\ncable 3 between P1 and P2\n"
)


@pytest.mark.parametrize("command", ["freq", "modes", "verify"])
def test_a_stiffness_at_a_kink_is_a_clean_refusal(command):
    from fuzz import bulk

    from vibcalc.errors import VibcalcError

    [outcome] = runner.run(CABLES_AT_THEIR_KINK, (command,), seconds=ANSWER_SECONDS)
    assert outcome.kind == "clean", outcome
    if command != "verify":  # verify first asks for m1's value
        assert "kink" in outcome.message, outcome.message
    # and with the long run's short deadline, where the symbolic null space gives up and numbers are used
    with pytest.raises(VibcalcError):
        bulk.compute(command, CABLES_AT_THEIR_KINK)


# Found by the long run (input 4775): an end point at (1e3, 1e-9) puts the exact integer 10^24 + 1 under a
# square root in the lambdified static equations; numpy has no sqrt of a Python int past 64 bits.
HUGE_EXACT_NUMBER = "coordinates: beta\nkinetic beta'^2/2\nspring 1 between (1e3, 1e-9) and (beta, beta)\n"


def test_an_exact_number_past_64_bits_reaches_numpy_as_a_float():
    import numpy as np

    # by hand: L(β) = |(β − 1000, β − 1e-9)|, rest length L(0), m = k = 1, so ω² = L'(0)² at β = 0
    a, b = 1e3, 1e-9
    omega2 = ((a + b) / np.hypot(a, b)) ** 2
    [freq] = runner.run(HUGE_EXACT_NUMBER, ("freq",), seconds=ANSWER_SECONDS)
    assert freq.kind == "ok", freq
    assert freq.json["equilibrium"]["values"]["beta"]["value"] == 0.0
    [mode] = freq.json["modes"]
    assert abs(mode["omega_rad_s"] ** 2 - omega2) < 1e-9
    from fuzz import bulk

    bulk.compute("freq", HUGE_EXACT_NUMBER)  # the long run's short deadline takes the numeric path


# Found by the long run (input 71675): k3 = 0 makes sympy's root x = -sqrt(-1/k3) of 2 k3 x³ + 2 x = 0
# the complex infinity zoo, which was kept as "maybe real" and reached float(). Nothing carries inertia.
ROOT_AT_ZOO = (
    "coordinates: x, phi, alpha1\nparameters: m1, k3 = 0\nconstraint alpha1 = x/3\n"
    "spring k3 stretch x^2\nspring 2 stretch x\npotential phi^2/2\n"
)


@pytest.mark.parametrize("command", ["freq", "modes"])
def test_a_root_at_complex_infinity_is_no_equilibrium(command):
    from fuzz import bulk

    from vibcalc.errors import VibcalcError

    with pytest.raises(VibcalcError, match="inertia"):
        bulk.compute(command, ROOT_AT_ZOO)
    [outcome] = runner.run(ROOT_AT_ZOO, (command,), seconds=ANSWER_SECONDS)
    assert outcome.kind == "clean" and "inertia" in outcome.message, outcome


def test_verify_simulates_with_an_exact_number_past_64_bits():
    # input 42502 of the long run: the same sqrt(10^24 + 1) reached the simulation's right-hand side
    [outcome] = runner.run(HUGE_EXACT_NUMBER, ("verify",), seconds=ANSWER_SECONDS)
    assert outcome.kind == "ok", outcome


# Found by the long run's oracle (input 99995), a wrong answer: gravity along x on a mass nothing holds in
# x, with g a parameter, was reported as an equilibrium at x = 0 with a rigid-body mode. By hand the
# equation of x is 3 x'' = 3 g: x accelerates, there is no equilibrium (as with the literal 0.5, or with x
# alone). sympy's solve dropped -3·g = 0 as a condition on g.
UNRESISTED_LOAD = "coordinates: x, beta\nparameters: g = 0.5\nmass 3 at x\nspring 100 stretch beta\ngravity g along x\n"


@pytest.mark.parametrize("parameters", ["parameters: g = 0.5\n", "parameters: g\n"])
@pytest.mark.parametrize("command", ["freq", "modes"])
def test_a_load_nothing_resists_has_no_equilibrium(parameters, command):
    text = UNRESISTED_LOAD.replace("parameters: g = 0.5\n", parameters)
    [outcome] = runner.run(text, (command,), seconds=ANSWER_SECONDS)
    assert outcome.kind == "clean" and "no static equilibrium" in outcome.message, outcome


# Found by the re-run of the long run (input 85550): V = ½k(R·φ − x/2 − 2)² + ½kt(φ − x)², quadratic, so
# linear statics; its Hessian is regular for a generic R but singular at the file's R = 1/2, where the
# symbolic solution x = φ = −4/(2R − 1) is 4/0. It reached float(zoo) in the classification.
SINGULAR_ONLY_AT_THE_VALUES = (
    "coordinates: x2, phi\nparameters: m1 = 10, k2 = 10, R3 = 0.5, kt4 = 3, m5 = 1.5\nkinetic m1*phi'^2/2\n"
    "spring k2 between R3*phi and 0.5*x2 length 2\ntorsion kt4 angle phi - (x2)\nkinetic m5*x2'^2/2\n"
)


def test_statics_singular_only_at_the_values_are_solved_at_the_values():
    import numpy as np

    # the answer is checked, not the time it takes (≈ 1 s of CPU alone, over the fuzz's 1.5 s under load)
    [freq] = runner.run(SINGULAR_ONLY_AT_THE_VALUES, ("freq",), seconds=ANSWER_SECONDS)
    assert freq.kind == "ok", freq
    # by hand, with u = x2 − φ: V = 5(u/2 − 2)² + 1.5u², V'(u) = 5.5u − 10 = 0 at u = 20/11, V'' = 5.5;
    # K = 5.5·[[1, −1], [−1, 1]], M = diag(m5, m1): one rigid-body mode along x2 = φ, one oscillation
    equilibrium = freq.json["equilibrium"]["values"]
    assert abs(equilibrium["x2"]["value"] - equilibrium["phi"]["value"] - 20 / 11) < 1e-9
    K = 5.5 * np.array([[1.0, -1.0], [-1.0, 1.0]])
    M = np.diag([1.5, 10.0])
    expected = np.sqrt(np.clip(np.sort(np.linalg.eigvals(np.linalg.solve(M, K)).real), 0, None))
    got = [mode["omega_rad_s"] for mode in freq.json["modes"]]
    assert np.allclose(got, expected, atol=1e-9)


# Fifth session, inputs 219813 and 243301: sympy's solve gave a Piecewise whose condition compares zoo, and
# choosing its branch at the file's values raised TypeError; once that was fixed the equilibrium it analysed
# sat on the kink of |α|, where K holds δ(0), and was refused by name. Since session 18 the kink is left out
# (V is not differentiable there: no equilibrium to linearize about) and the smooth rests are analysed:
# V = ¾(|α| − 1.5)² + ¾α² rests at α = ±0.75, where nothing has inertia (a clean refusal saying so); the
# second rests at x = ±k₁L₂/(k₁ + 1) = ±0.5 (V' = k₁(|x| − L₂)sign x + x = 0 by hand), s = 1, with
# ω² = (k₁ + 1)/2 = 1 and 1/m₃ = 1/2 (K = diag(k₁ + 1, 1), M = diag(2, m₃)).
KINK_PIECEWISE = (
    "coordinates: alpha1\nparameters: k1 = 1.5\nspring k1 stretch abs(alpha1) - (1.5)\nspring 1.5 stretch alpha1\n"
)
KINK_GRAVITY = (
    "coordinates: x, s\nparameters: k1 = 1, L2 = 1, m3 = 2\nspring k1 between O and (x, 0) length L2\n"
    "mass 1 at (3, -3)\nmass 1 at O\npotential 1*x^2/2\nforce 1 on s\nkinetic 2*x'^2/2\nkinetic m3*s'^2/2\n"
    "spring 1 stretch s\ngravity 1 along x\n"
)


@pytest.mark.parametrize("command", ["freq", "modes"])
def test_rests_off_a_kink_without_inertia_are_refused_for_that(command):
    [outcome] = runner.run(KINK_PIECEWISE, (command,), seconds=ANSWER_SECONDS)
    assert outcome.kind == "clean" and "inertia" in outcome.message, outcome


def test_the_kink_is_left_out_and_the_rests_beside_it_analysed():
    import vibcalc

    d = vibcalc.parse(KINK_GRAVITY).freq().to_dict()
    assert sorted(e["values"]["x"]["value"] for e in d["equilibria"]) == pytest.approx([-0.5, 0.5], rel=1e-12)
    assert all(e["values"]["s"]["value"] == pytest.approx(1.0, rel=1e-12) for e in d["equilibria"])
    assert sorted(md["omega_rad_s"] ** 2 for md in d["modes"]) == pytest.approx([0.5, 1.0], rel=1e-12)
    assert any("kink" in note for note in d["notes"])


# Fifth session, input 234325: a force F3 on u, whose only spring has k6 = 0. The statics are linear and
# their generic rank is 2 of 3 (y has no stiffness at all), but at k6 = 0 it is 1: the generic solution
# u = F3/k6 reached float(zoo). Nothing resists the load along u, so there is no equilibrium (by hand).
LOAD_ON_A_ZERO_SPRING = (
    "coordinates: u, y, z1\nparameters: m1 = 100, F3 = 9.81, m5 = 1e-9, k6 = 0, m7 = 1e-3, k8 = 9.81\n"
    "mass m1 at (3*sin(y), -3*cos(y))\nforce F3 on u\nkinetic m5*u'^2/2\nspring k6 stretch u\n"
    "kinetic m7*z1'^2/2\nspring k8 stretch z1\nabout y = -1\n"
)


@pytest.mark.parametrize("command", ["freq", "modes"])
def test_statics_whose_rank_drops_further_at_the_values_are_solved_there(command):
    [outcome] = runner.run(LOAD_ON_A_ZERO_SPRING, (command,), seconds=ANSWER_SECONDS)
    assert outcome.kind == "clean" and "no static equilibrium" in outcome.message, outcome


# ---- the hostile families of the long run (issue 27, point 7; tests/fuzz/hostile.py) -------------------

# Family "signals", input 849: a SIGTERM 1 ms into an --export of a 60-mass chain to a new .csv left its
# .vibcalc-export-*.csv behind. The temporary file was registered for removal only after mkstemp had made
# it; a signal landing between the two ended the process (the console script's handler, os._exit) with the
# file on disk. Here the signal is sent at that very moment, each time: from inside mkstemp, once it has
# made the file.
SIGNAL_AFTER_MKSTEMP = """
import os, signal, sys, tempfile
from vibcalc.__main__ import _interrupted
from vibcalc.answers import frequencies
from vibcalc.lang.build import load
from vibcalc.render.export import write_export

system = frequencies(load("coordinates: x\\nmass 1 at x\\nspring 4 stretch x\\n"), export=True).linear_system
signal.signal(signal.SIGTERM, _interrupted)
signal.signal(signal.SIGINT, _interrupted)
opened = os.open

def made(path, *args, **kwargs):
    handle = opened(path, *args, **kwargs)
    if ".vibcalc-export-" in os.fspath(path):
        os.kill(os.getpid(), getattr(signal, sys.argv[2]))  # the handler runs at the next bytecode
    return handle

os.open = made

write_export(system, sys.argv[1], "one mass", "")
"""


@pytest.mark.parametrize("suffix", [".csv", ".npz"])
@pytest.mark.parametrize("signame", ["SIGTERM", "SIGINT"])
def test_a_signal_just_after_the_temporary_file_is_made_leaves_nothing_behind(tmp_path, suffix, signame):
    import subprocess
    import sys

    target = tmp_path / f"system{suffix}"
    done = subprocess.run(
        [sys.executable, "-c", SIGNAL_AFTER_MKSTEMP, str(target), signame],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 128 + getattr(__import__("signal"), signame), done.stderr
    assert "Traceback" not in done.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == []  # neither the temporary file nor a half export


SIGNAL_AFTER_ANIMATION_FILE = """
import os, signal, sys
from pathlib import Path
from vibcalc.__main__ import _interrupted
from vibcalc.figure import Animation, MovingPanel, Series
from vibcalc.render.gif import write_gif
from vibcalc.render.svg import write_animation

line = Series("mass", (0.0, 1.0), (0.0, 0.0))
animation = Animation("a mode", (MovingPanel("mode 1", "x", "y", (), ((line,), (line,))),), 1.0)
signal.signal(signal.SIGTERM, _interrupted)
signal.signal(signal.SIGINT, _interrupted)
opened = os.open

def made(path, *args, **kwargs):
    handle = opened(path, *args, **kwargs)
    if ".part" in os.fspath(path):
        os.kill(os.getpid(), getattr(signal, sys.argv[2]))  # the handler runs at the next bytecode
    return handle

os.open = made
target = Path(sys.argv[1])
(write_gif if target.suffix == ".gif" else write_animation)(animation, target)
"""


# The --animate writers (issue 25's page) made their temporary file with mkstemp, not registered for removal:
# a signal while a GIF was drawn (a minute for a big one) left `.modes.gif.*.part.gif` behind. They now write
# through render/files.write_atomically, as --plot and --export do.
@pytest.mark.parametrize("suffix", [".svg", ".gif"])
def test_a_signal_while_an_animation_is_written_leaves_nothing_behind(tmp_path, suffix):
    import subprocess
    import sys

    target = tmp_path / f"modes{suffix}"
    done = subprocess.run(
        [sys.executable, "-c", SIGNAL_AFTER_ANIMATION_FILE, str(target), "SIGTERM"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 128 + 15, done.stderr
    assert "Traceback" not in done.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == []


# Family "names", input 534: a coordinate named Float (the generator's theta renamed) made derive an internal
# error: sympy's printers choose how to print by the class's name, and a coordinate x(t) is a function whose
# class is named as the coordinate, so Float(t) was printed as a sympy Float (its sign asked of a function:
# TypeError), Integer(t) as an Integer ('no attribute p'). Such a name is refused where it is declared,
# with the place; the parameters (symbols, printed as symbols) may keep any name that is not a function's.
@pytest.mark.parametrize("name", ["Float", "Integer", "Rational", "PolyElement", "Mul", "int", "tuple"])
@pytest.mark.parametrize("command", ["check", "derive", "freq"])
def test_a_coordinate_named_as_a_kind_of_sympy_expression_is_refused_at_its_name(name, command):
    text = f"coordinates: psi, {name}\nmass 2 at psi\nmass 1 at {name}\nspring 1 stretch psi\nspring 1 stretch {name}\n"
    [outcome] = runner.run(text, (command,), seconds=ANSWER_SECONDS)
    assert outcome.kind == "clean", outcome
    assert f"'{name}'" in outcome.message and "sympy" in outcome.message, outcome.message


def test_a_parameter_may_be_named_as_a_kind_of_sympy_expression():
    # ω = √(k/m) = 2 by hand, whatever the names of k and m
    text = "coordinates: x\nparameters: Float = 4, Integer = 1\nmass Integer at x\nspring Float stretch x\n"
    [outcome] = runner.run(text, ("freq",), seconds=ANSWER_SECONDS)
    assert outcome.kind == "ok", outcome
    assert abs(outcome.json["modes"][0]["omega_rad_s"] - 2.0) < 1e-12


def test_verify_of_a_linear_spring_far_from_zero_is_clean():
    """F22, long-run input 6602: verify took the backbone's period at its small amplitude about β = 9.81,
    where the turning point's root bracket had one sign (ValueError in brentq)."""
    text = "coordinates: beta\nparameters: m1 = 10\nmass m1 at (beta, beta)\nspring 4 stretch beta - (9.81)\n"
    [outcome] = runner.run(text, ("verify",), seconds=ANSWER_SECONDS)
    assert outcome.kind == "ok", f"{outcome.kind}: {outcome.type}: {outcome.message} at {outcome.where}"


# Long run on e9858fc (tests/fuzz/FINDINGS.md F27-F29): a parameter of 1e308 made the equilibrium search's
# random spread ±1e308 (numpy's OverflowError); verify's backbone across a cable's kink, where W and the
# integral of W' disagree (brentq's bracket of one sign); a kink's δ(0) in the time-variation check of a
# forced system (float() of DiracDelta). Each now ends with a result or a located refusal.
LONG_RUN_ON_E9858FC = [
    pytest.param(
        (
            "title: generated (between, cable, chain, collinear point, edge numbers, scalar between, "
            "scalar mass, vertical point)\n"
            "coordinates: y, alpha1\n"
            "parameters: m1 = 0.5, l2 = 1000, I3 = 1.5, Tn4 = 0.5, m5 = 1.5, k6 = 3, k7 = (10^308)\n"
            "mass m1 at 1000*y\n"
            "spring 0 between 4*alpha1 and alpha1 + 1e-9 length 4\n"
            "point P1 = (0, alpha1)\n"
            "point P2 = P1 + (l2*sin(alpha1), -l2*cos(alpha1))\n"
            "cable 1000 between P1 and P2\n"
            "cable 9.81 between P1 and (alpha1, alpha1)\n"
            "rotor I3 angle alpha1\n"
            "cable Tn4 between P2 and P2\n"
            "mass m5 at P1\n"
            "point P3 = (y, 9.81)\n"
            "spring k6 between P3 and (y, y) length 1e9\n"
            "spring k7 stretch alpha1\n"
        ),
        "freq",
        id="input-46639",
    ),
    pytest.param(
        (
            "title: generated (between, cable, edge numbers, point at O, point of two coordinates)\n"
            "coordinates: s\n"
            "parameters: m1 = 1e-3, I2 = 1e-3, k3 = 1, l4 = 4, k5 = 1e3\n"
            "point P1 = (s, s)\n"
            "mass m1 at P1\n"
            "spring 100 stretch s\n"
            "rotor I2 angle s/2\n"
            "spring 0.5 stretch s - (10)\n"
            "point P2 = O\n"
            "cable 1 between P1 and P2\n"
            "spring k3 between P2 and (l4*sin(s), -l4*cos(s))\n"
            "spring k5 stretch 3*s\n"
            "about s = pi\n"
        ),
        "verify",
        id="input-59402",
    ),
    pytest.param(
        (
            "title: généré ∂ (cable, force, kinetic, point at O, symbolic)\n"
            "coordinates: theta, phi, z1\n"
            "parameters: Tn1\n"
            "point P1 = (theta, 0)\n"
            "mass 9.81 at P1\n"
            "spring 4 stretch phi - (z1)\n"
            "kinetic 1.5*z1'^2/2\n"
            "force 2*cos(100*t) on z1\n"
            "cable 1 between (theta, 0) and O\n"
            "cable 1 between O and (z1, 0)\n"
            "cable Tn1 between P1 and O\n"
            "torsion 1 angle theta\n"
        ),
        "freq",
        id="input-72504",
    ),
]


@pytest.mark.parametrize("text, command", LONG_RUN_ON_E9858FC)
def test_long_run_inputs_end_cleanly(text, command):
    _assert_clean(text, command)
