"""The working's and the answers' words: names that cannot be misread (the newcomer's "confusing output")."""

from __future__ import annotations

import re

import pytest
import sympy as sp
from conftest import PROBLEMS_DIR, load


def _steps(name, **kw):
    from vibcalc import answers as rp

    return rp.derivation(load(PROBLEMS_DIR / f"{name}.txt", **kw), show_steps=True).steps


def _words(step) -> str:
    """A step's explanation and the text of its formulas' labels and symbols."""
    parts = [step.title, step.explanation]
    for f in step.formula:
        parts.append(getattr(f, "label", "") or "")
        if isinstance(f, sp.Basic):
            parts.append(str(f))
    return " ".join(parts)


def test_the_constraint_function_is_not_named_like_gravity():
    """point-on-circle has gravity g: the constraint's letter must be another, in every step it appears in."""
    from vibcalc.working.model import constraint_name

    problem = load(PROBLEMS_DIR / "point-on-circle.txt")
    letter = constraint_name(problem)
    used = {p.name for p in problem.parameters} | {c.name for c in problem.coordinates}
    assert letter not in used and "g" in used
    steps = {s.title: s for s in _steps("point-on-circle")}
    equation = steps["Parametrization"].formula[2]
    assert str(equation.lhs) == letter and sp.Symbol("g") not in equation.free_symbols
    for title, needle in [
        ("Parametrization", f"λ ∂{letter}/∂q"),
        ("Lagrange's equations", f"λ ∂{letter}/∂q"),
        ("Tangent-space coordinates", f"∂{letter}/∂q"),
        ("Stiffness matrix", f"∂²(V_eff − λ·{letter})/∂q∂q"),
    ]:
        assert needle in steps[title].explanation, title
        assert "∂g/" not in steps[title].explanation and "∂²g/" not in steps[title].explanation
    latex = [f.latex for f in steps["Static equations"].formula if hasattr(f, "latex")]
    assert latex and all(rf"\lambda {letter})" in text and r"\lambda g)" not in text for text in latex)


def test_the_constraint_keeps_g_where_the_problem_has_no_g():
    from vibcalc.working.model import constraint_name

    text = (PROBLEMS_DIR / "point-on-circle.txt").read_text(encoding="utf-8")
    text = text.replace("parameters: m, R, g", "parameters: m, R, w").replace("gravity g", "gravity w")
    assert constraint_name(load(text)) == "g"
    clash = text.replace("parameters: m, R, w", "parameters: m, R, w, g, f, h, Phi")
    assert constraint_name(load(clash)) not in {"g", "f", "h", "Phi", "m", "R", "w"}


def test_a_bodys_two_kinetic_energy_terms_say_translation_and_rotation():
    """cylinder-on-wedge: ½ m v_G² = a²mφ̇²/2 and ½ I_G φ̇² = a²mφ̇²/4 (I_G = ma²/2, v_G = aφ̇) under two labels."""
    step = next(s for s in _steps("cylinder-on-wedge") if s.title == "Kinetic energy of each element")
    labels = [f.label for f in step.formula]
    assert len(set(labels)) == len(labels) == 2
    m, a = sp.symbols("m a", positive=True)
    phi_dot = sp.Function("phi")(sp.Symbol("t")).diff(sp.Symbol("t"))
    by_kind = {("translation" if "translation" in f.label else "rotation"): f.expr for f in step.formula}
    assert sp.simplify(by_kind["translation"] - m * (a * phi_dot) ** 2 / 2) == 0
    assert sp.simplify(by_kind["rotation"] - (m * a**2 / 2) * phi_dot**2 / 2) == 0
    assert "rotation: ½ I_G φ̇²" in next(f.label for f in step.formula if "rotation" in f.label)


def _generalized(name: str) -> str:
    return next(s for s in _steps(name) if s.title == "Generalized coordinates").explanation


def test_the_generalized_coordinates_heading_reads_right_for_0_2_and_velocity_constraints():
    none = _generalized("simple-pendulum")  # no constraint, 1 DOF
    assert "no holonomic constraint" in none and "the one degree of freedom" in none and "to each" not in none
    two = _generalized("pulley")  # x, θ, y with 2 constraints eliminating θ and y
    assert "the 2 holonomic constraints eliminated θ and y" in two and "to each" not in two
    rolling = _generalized("rolling-disc")  # 5 coordinates, 2 rolling rows: 3 independent speeds
    assert "no holonomic constraint" in rolling and "2 velocity-constraint rows" in rolling
    assert "3 independent speeds" in rolling


def test_below_the_threshold_the_top_lists_a_flutter_pair_without_a_damping_ratio():
    """heavy-top at w3 = 30: I1²s⁴ + (I3²w3² − 2 I1 m g l)s² + (m g l)² = 0 has s = ±a ± ib (nothing
    dissipates): one member grows (flutter), its mirror decays (flutter-decaying); neither has a ζ."""
    import json as json_module
    from pathlib import Path

    import jsonschema
    import numpy as np

    import vibcalc

    m, g, l, I1, I3, w3 = 1.0, 9.81, 0.1, 0.02, 0.008, 30.0
    s = np.roots([I1**2, 0, I3**2 * w3**2 - 2 * I1 * m * g * l, 0, (m * g * l) ** 2])
    a, b = float(np.max(s.real)), float(np.max(np.abs(s.imag)))
    assert a > 0
    result = vibcalc.load(PROBLEMS_DIR / "heavy-top.txt").freq(set={"w3": w3})
    pair = [md for md in result.modes if md.kind in ("flutter", "flutter-decaying", "oscillatory")]
    assert sorted(md.kind for md in pair) == ["flutter", "flutter-decaying"]
    for md in pair:
        assert md.zeta is None and abs(md.omega_d_rad_s - b) < 1e-9 * b
    grows = next(md for md in pair if md.kind == "flutter")
    decays = next(md for md in pair if md.kind == "flutter-decaying")
    assert abs(grows.growth_rate_per_s - a) < 1e-9 * a
    assert all(abs(e.real + a) < 1e-9 * a for e in decays.eigenvalues)
    data = result.to_dict()
    schema = json_module.loads((Path(vibcalc.__file__).parent / "schema.json").read_text(encoding="utf-8"))
    jsonschema.validate(data, schema)
    import subprocess
    import sys

    args = [sys.executable, "-m", "vibcalc", "freq", str(PROBLEMS_DIR / "heavy-top.txt"), "--set", "w3=30"]
    text = subprocess.run(args, capture_output=True, text=True, check=True).stdout
    assert "flutter-decaying" in text and "0.5158" not in text and "partner" in text


def test_freq_and_sweep_print_one_coordinate_header_and_say_what_a_critical_speed_is():
    """rolling-disc: freq said 'independent psi,theta,phi dependent x,y', sweep 'generalized …'; sweep's
    ω = Ω crossing (the lean mode at the spin rate) is
    a critical speed of a once-a-turn disturbance, and the note says so."""
    import subprocess
    import sys

    disc = str(PROBLEMS_DIR / "rolling-disc.txt")

    def run(*args):
        return subprocess.run([sys.executable, "-m", "vibcalc", *args], capture_output=True, text=True, check=True)

    freq = run("freq", disc).stdout.splitlines()[1]
    sweep = run("sweep", disc, "Omega=0.5:2:0.1")
    assert sweep.stdout.splitlines()[1] == freq and "independent psi,theta,phi dependent x,y" in freq
    # the lean of the upright disc (A = m r²/4, C = m r²/2, m = r = g = 1): (A + m r²) ω² = Ω² C (C + m r²)/A − m g r
    A, C = 0.25, 0.5
    crossing = (1 / (C * (C + 1) / A - (A + 1))) ** 0.5  # ω = Ω
    line = next(line for line in sweep.stdout.splitlines() if line.startswith("critical_speed"))
    assert abs(float(line.split()[2]) - crossing) < 1e-9
    assert "unbalance" in sweep.stdout and "resonates with that mode" in sweep.stdout


def test_the_campbell_figure_has_one_title_and_critical_speed_labels_that_do_not_overlap():
    """stodola-rotor over Ω = 0…100: critical speeds 100/√8 (ω = 2Ω) and 100/√3 (ω = Ω), labelled apart."""
    import matplotlib

    matplotlib.use("Agg")
    from vibcalc.analysis.sweep import parse_axis
    from vibcalc.analysis.sweep.plot import sweep_figure
    from vibcalc.answers.sweep import parameter_sweep
    from vibcalc.render.plot import matplotlib_figure

    problem = load(PROBLEMS_DIR / "stodola-rotor.txt")
    result = parameter_sweep(problem, [parse_axis("Omega=0:100:1")]).sweep
    speeds = sorted(c.value for c in result.crossings if c.kind == "critical speed")
    assert speeds == [pytest.approx(100 / 8**0.5, rel=1e-9), pytest.approx(100 / 3**0.5, rel=1e-9)]
    figure = sweep_figure(result)
    (panel,) = figure.panels
    assert problem.name not in panel.title and figure.title == result.problem
    mpl = matplotlib_figure(figure)
    mpl.canvas.draw()
    renderer = mpl.canvas.get_renderer()
    (ax,) = mpl.axes
    boxes = [t.get_window_extent(renderer) for t in ax.texts if "n = " in t.get_text()]
    assert len(boxes) == 2 and not boxes[0].overlaps(boxes[1])


@pytest.mark.parametrize("Omega", [50.0, -50.0, 200.0])
def test_the_stodola_rotor_names_its_forward_and_backward_whirl(Omega):
    """A disc (Id, Ip) on a shaft of tilt stiffness kt: the forward whirl is the higher root of
    Id ω² ∓ Ip Ω ω − kt = 0, ω_f,b = (±Ip|Ω| + √(Ip²Ω² + 4 Id kt))/(2 Id) (Genta, Dynamics of Rotating
    Systems, ch. 4), for either sense of the spin."""
    import subprocess
    import sys

    Id, Ip, kt = 0.01, 0.02, 100.0
    root = ((Ip * Omega) ** 2 + 4 * Id * kt) ** 0.5
    forward, backward = (Ip * abs(Omega) + root) / (2 * Id), (-Ip * abs(Omega) + root) / (2 * Id)
    args = [sys.executable, "-m", "vibcalc", "freq", str(PROBLEMS_DIR / "stodola-rotor.txt"), "--set"]
    done = subprocess.run([*args, f"Omega={Omega}"], capture_output=True, text=True, check=True)
    rows = {int(line.split()[0]): float(line.split()[2]) for line in done.stdout.splitlines() if line[:1].isdigit()}
    note = next(line for line in done.stderr.splitlines() if "whirls" in line)  # notes are talk: stderr
    senses = dict(re.findall(r"mode (\d) whirls (forward|backward)", note))
    assert len(senses) == 2
    for index, sense in senses.items():
        expected = forward if sense == "forward" else backward
        assert abs(rows[int(index)] - expected) < 1e-7 * expected


def test_whirl_sense_of_a_tilt_turning_with_the_spin():
    from vibcalc.analysis.whirl import whirl_sense

    # a = cos ωt, b = sin ωt: the axis' tip (b, −a) turns positively about z
    assert whirl_sense(1, -1j, 3.0) == "forward" and whirl_sense(1, -1j, -3.0) == "backward"
    assert whirl_sense(1, 1j, 3.0) == "backward" and whirl_sense(1, 0.5, 3.0) is None
