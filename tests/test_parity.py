"""Parity: every number and every verdict of the JSON appears in every human and tabular format.

One report per problem and command is computed once (cached) and drawn in
all formats from the same object, so the cost is the analysis, not the
rendering. The full cross product is ``slow``; a representative subset
(oscillatory, damped, unstable, rigid-body, constrained, 3-DOF) runs by default.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import re

import pytest
from conftest import PROBLEMS, load

from vibcalc import answers as rp
from vibcalc.errors import VibcalcError
from vibcalc.render import RenderOptions, render

FORMATS = ("table", "plain", "tsv", "markdown", "latex", "html")
COMMANDS = ("check", "freq", "modes", "verify", "derive", "simulate")
DEFAULT = {
    "pulley",
    "spring-pendulum",
    "damped-oscillator",
    "damped-two-dof",
    "two-mass-three-springs",
    "inverted-pendulum",
    "free-shaft",
    "point-on-circle",
    "three-mass-chain",
    "torsional-damper",
}
NUMBER = re.compile(r"[-−]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
VERDICTS = {True: "pass", False: "FAIL"}


@functools.cache
def _report(name: str, command: str):
    problem = load(next(p for p in PROBLEMS if p.stem == name))
    try:
        if command == "check":
            return rp.check(problem)
        if command == "modes" and problem.members:
            return rp.mode_shapes(problem)  # a continuous member's modes question is refused, with its reason
        if command in ("freq", "modes"):
            base = _report(name, "analysis")
            if isinstance(base, VibcalcError) or command == "freq":
                return base
            # the same findings, asked as the modes question
            return rp.ModeShapes(**{f.name: getattr(base, f.name) for f in dataclasses.fields(base)})
        if command == "analysis":
            return rp.frequencies(problem)
        if command == "derive":
            return rp.derivation(problem, show_steps=True)
        if command == "simulate":
            return rp.simulation(problem, until=1.0, every=0.1)
        from vibcalc.answers import verification

        return verification(problem)
    except VibcalcError as refusal:
        return refusal  # refused before any format is drawn: the refusal is checked instead


def _refuses_for_people(refusal: VibcalcError) -> None:
    """A command that refuses a problem does so with a coded, worded reason (the same in every format,
    since no format is reached)."""
    assert re.fullmatch(r"E\d{3}", refusal.code or ""), refusal
    assert str(refusal).strip(), refusal.code


def _numbers(text: str) -> list[float]:
    return [float(x.replace("−", "-")) for x in NUMBER.findall(text)]


class Rough(float):
    """A number shown to 3 significant digits."""


def _appears(value: float, found: list[float]) -> bool:
    tol = 5e-3 if isinstance(value, Rough) else 1e-5
    return any(math.isclose(value, x, rel_tol=tol, abs_tol=1e-12) for x in found)


def expected(data: dict, tables_only: bool = False) -> tuple[list[float], list[str]]:
    """The JSON's numbers and words a reader must find in every format
    (``tables_only``: in TSV, which carries the tables and nothing else)."""
    finite = data["dof"] is not None  # a member's DOF is infinite: null in JSON, "inf" in the formats
    numbers: list[float] = [data["dof"]] if finite and not tables_only else []
    words: list[str] = [] if finite or tables_only else ["inf"]
    if data["command"] == "check":
        numbers += [p["value"] for p in data["parameters"].values() if p["value"] is not None]
    for mode in data.get("modes", []):
        words.append(mode["kind"])
        for key in ("period_s", "zeta", "omega_d_rad_s", "growth_rate_per_s"):
            if mode[key] is not None:
                numbers.append(mode[key])
        if mode["frequency"]["value"] is not None:
            numbers.append(mode["frequency"]["value"])
        if mode["f_hz"] is not None:
            numbers.append(mode["f_hz"])
        if data["command"] == "modes":
            for key in ("shape", "shape_mass_normalised"):
                numbers += [x for x in mode[key] or [] if x is not None]
    if "equilibrium" in data and data["command"] != "derive" and not tables_only:
        words.append(data["equilibrium"]["stability"])
    verification = data.get("verification")
    if verification:
        for check in verification["modes"]:
            for key in ("predicted", "simulated", "zeta_predicted", "zeta_simulated"):
                if check[key] is not None:
                    numbers.append(check[key])
            if check["relative_error"] is not None:  # shown to 3 digits
                numbers.append(Rough(check["relative_error"]))
            if check["passed"] is not None:
                words.append(VERDICTS[check["passed"]])
    simulation = data.get("simulation")
    if simulation:
        numbers += [t for t in simulation["times_s"]]
        numbers += [x for row in simulation["positions"] for x in row]
        numbers += list(simulation["initial_positions"].values()) + list(simulation["initial_velocities"].values())
        if simulation["energy_drift"] is not None and not tables_only:  # shown to 3 digits
            numbers.append(Rough(simulation["energy_drift"]))
    expectation = data.get("expectation")
    if expectation:  # --expect: every answer's verdict and numbers, and the verdict of all
        for row in expectation["frequencies"]:
            words.append(row["verdict"])
            numbers += [row[key] for key in ("omega_rad_s", "value_rad_s") if row[key] is not None]
        words += [row["verdict"] for row in expectation["energies"]]
        if not tables_only:  # the verdict's sentence
            words.append("every answer agrees" if expectation["passed"] else "differ")
    return numbers, words


def _cases(names):
    return [(name, command) for name in names for command in COMMANDS]


ALL = sorted(p.stem for p in PROBLEMS)


def _check(name: str, command: str) -> None:
    report = _report(name, command)
    if isinstance(report, VibcalcError):
        return _refuses_for_people(report)
    data = report.to_dict()
    for fmt in FORMATS:
        numbers, words = expected(data, tables_only=fmt == "tsv")
        text = render(report, fmt, RenderOptions(width=400))
        found = _numbers(text)
        missing = [x for x in numbers if not _appears(x, found)]
        assert not missing, f"{name} {command} -f {fmt}: missing {missing}"
        absent = [w for w in words if w not in text and w.replace(" ", "_") not in text]
        assert not absent, f"{name} {command} -f {fmt}: missing {absent}"
        if report.command == "verify" and fmt != "tsv":
            assert ("all modes agree" in text or "passed" in text) == bool(report.passed), fmt


@pytest.mark.parametrize("name, command", _cases(sorted(DEFAULT)))
def test_every_format_shows_every_result(name, command):
    _check(name, command)


@pytest.mark.slow
@pytest.mark.parametrize("name, command", _cases([n for n in ALL if n not in DEFAULT]))
def test_every_format_shows_every_result_for_every_problem(name, command):
    _check(name, command)


EXPECT_CASES = {
    "pulley-right": ("pulley", ["sqrt(k/(m + I_c/a^2))"], "m*x'^2/2 + I_c*theta'^2/2", "-m*g*x + k*y^2/2"),
    "pulley-wrong": ("pulley", ["sqrt(k/m)"], "m*x'^2/2", None),
    "spring-pendulum": ("spring-pendulum", ["sqrt(k/m)", "sqrt(g/l0)"], None, None),
    "two-mass": ("two-mass-three-springs", ["10.00", "sqrt(3*k/m)"], None, None),
}


@pytest.mark.parametrize("case", sorted(EXPECT_CASES))
def test_every_format_shows_every_answer_checked(case, tmp_path):
    from vibcalc.answers import expected as expected_report

    name, answers, kinetic, potential = EXPECT_CASES[case]
    problem = load(next(p for p in PROBLEMS if p.stem == name))
    report = expected_report(problem, answers, kinetic, potential)
    data = report.to_dict()
    assert data["expectation"]["passed"] is report.passed
    for fmt in FORMATS:
        numbers, words = expected(data, tables_only=fmt == "tsv")
        text = render(report, fmt, RenderOptions(width=400))
        missing = [x for x in numbers if not _appears(x, _numbers(text))]
        assert not missing, f"{case} -f {fmt}: missing {missing}"
        absent = [w for w in words if w not in text and w.replace(" ", "_") not in text]
        assert not absent, f"{case} -f {fmt}: missing {absent}"
    _compile(render(report, "latex", RenderOptions()), tmp_path, case)


def test_the_parity_check_can_fail():
    """A format that drops ζ is caught (the check is not vacuous)."""
    report = _report("damped-oscillator", "freq")
    numbers, _ = expected(report.to_dict())
    zeta = report.modes[0].zeta
    assert zeta in numbers
    text = render(report, "markdown", RenderOptions()).replace(f"{zeta:.6g}", "")
    assert not _appears(zeta, _numbers(text))


# ---- the LaTeX of every problem compiles, with no undefined control sequence --------------------


def _compile(text: str, tmp_path, stem: str) -> str:
    import shutil
    import subprocess

    engine = shutil.which("pdflatex")
    if engine is None:
        import os

        assert not os.environ.get("CI"), "CI must install a TeX engine (see .ci/run)"
        pytest.skip("no TeX engine on this machine; .ci/run installs one")
    (tmp_path / f"{stem}.tex").write_text(text, encoding="utf-8")
    done = subprocess.run(
        [engine, "-interaction=nonstopmode", "-halt-on-error", f"{stem}.tex"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    log = (tmp_path / f"{stem}.log").read_text(encoding="utf-8", errors="replace")
    assert done.returncode == 0, done.stdout[-2000:]
    assert "Undefined control sequence" not in log, log[-2000:]
    assert "Missing $ inserted" not in log, log[-2000:]
    return log


OVERFULL = re.compile(r"Overfull \\[hv]box \((\d+(?:\.\d+)?)pt too (?:wide|high)\)[^\n]*")


def overfull_boxes(log: str, tolerance: float = 10.0) -> list[str]:
    """The log's lines that report a box wider than the page (``\\hbox``) or taller (``\\vbox``: a
    display that cannot break runs off the bottom) by more than ``tolerance`` points."""
    return [m.group(0) for m in OVERFULL.finditer(log) if float(m.group(1)) > tolerance]


def _latex_cases(names):
    return [(name, command) for name in names for command in ("derive", "modes", "verify", "check", "simulate")]


@pytest.mark.parametrize("name, command", _latex_cases(sorted(DEFAULT)))
def test_latex_of_every_command_compiles(name, command, tmp_path):
    report = _report(name, command)
    if isinstance(report, VibcalcError):
        return _refuses_for_people(report)
    _compile(render(report, "latex", RenderOptions()), tmp_path, f"{name}-{command}")


@pytest.mark.slow
@pytest.mark.parametrize("name, command", _latex_cases([n for n in ALL if n not in DEFAULT]))
def test_latex_of_every_problem_compiles(name, command, tmp_path):
    report = _report(name, command)
    if isinstance(report, VibcalcError):
        return _refuses_for_people(report)
    _compile(render(report, "latex", RenderOptions()), tmp_path, f"{name}-{command}")


@functools.cache
def _working(name: str, command: str):
    problem = load(next(p for p in PROBLEMS if p.stem == name))
    try:
        if command == "derive":
            return rp.derivation(problem, show_steps=True)
        return rp.mode_shapes(problem, show_steps=True)
    except VibcalcError as refusal:
        return refusal


@pytest.mark.slow
@pytest.mark.parametrize("name, command", [(n, c) for n in ALL for c in ("derive", "modes")])
def test_latex_of_every_problem_fits_the_page(name, command, tmp_path):
    """Issue 25, point 5: `derive --show-steps` and `modes --show-steps` of every bundled problem compile
    with no box wider or taller than the page by more than 10 pt (pdflatex's "Overfull \\hbox (X pt too wide)",
    "Overfull \\vbox (X pt too high)")."""
    report = _working(name, command)
    if isinstance(report, VibcalcError):
        return _refuses_for_people(report)
    log = _compile(render(report, "latex", RenderOptions()), tmp_path, f"{name}-{command}")
    assert overfull_boxes(log) == []


def test_the_overfull_check_can_fail():
    """The log's report of a box 241 pt too wide is caught; one of 4 pt is within the tolerance."""
    log = "Overfull \\hbox (241.2pt too wide) in alignment at lines 5--9\nOverfull \\hbox (4.1pt too wide) in paragraph"
    assert overfull_boxes(log) == ["Overfull \\hbox (241.2pt too wide) in alignment at lines 5--9"]
    high = "Overfull \\vbox (213.90659pt too high) has occurred while \\output is active []"
    assert overfull_boxes(high) == [high]


def test_a_display_longer_than_the_page_breaks_across_pages(tmp_path):
    """A pinned Timoshenko beam's derive ends with one display of six closed forms, each over five lines,
    taller than a page: it went 214 pt below the page's bottom (Overfull \\vbox) until displays may break."""
    text = (
        "title: Timoshenko pp\nparameters: EI = 2, rhoA = 1.5, L = 1.3, rhoI = 0.02, kGA = 60\n"
        "beam b length L EI=EI rhoA=rhoA kGA=kGA rhoI=rhoI ends pinned pinned\n"
    )
    report = rp.derivation(load(text, "timo-pp.txt"), show_steps=True)
    log = _compile(render(report, "latex", RenderOptions()), tmp_path, "timo-pp")
    assert overfull_boxes(log) == []


# ---- vibcalc response: every number of the JSON's response in every format ------------------------

RESPONSE = ("forced-oscillator", "vibration-absorber", "base-excited-oscillator")


@functools.cache
def _response(name: str):
    problem = load(next(p for p in PROBLEMS if p.stem == name))
    return rp.forced_response(problem, points=40)


def response_expected(data: dict) -> tuple[list[float], list[str]]:
    """The response's numbers and words a reader must find in every format."""
    numbers, words = expected(data, tables_only=True)
    r = data["response"]
    numbers += r["omega_rad_s"] + r["f_hz"]
    for curve in r["curves"].values():
        numbers += [
            x for x in curve["amplitude"] + curve["phase_deg"] + (curve["transmissibility"] or []) if x is not None
        ]
    for peak in r["peaks"]:
        numbers += [
            x for x in (peak["omega_rad_s"], peak["f_hz"], peak["amplitude"], peak["phase_deg"]) if x is not None
        ]
        words.append(peak["kind"])
        if peak["unbounded"]:
            words.append("unbounded")
    at = r["at_forcing"]
    if at is not None:
        numbers.append(at["omega_rad_s"])
        for part in ("amplitude", "phase_deg", "transmissibility"):
            numbers += [x for x in (at[part] or {}).values() if x is not None]
    return numbers, words


@pytest.mark.parametrize("name", RESPONSE)
def test_response_shows_every_result_in_every_format(name):
    report = _response(name)
    data = report.to_dict()
    assert data["command"] == "response" and data["response"]["peaks"]
    numbers, words = response_expected(data)
    for fmt in FORMATS:
        text = render(report, fmt, RenderOptions(width=400))
        found = _numbers(text)
        missing = [x for x in numbers if not _appears(x, found)]
        assert not missing, f"{name} response -f {fmt}: missing {missing[:5]}"
        absent = [w for w in words if w not in text and w.replace(" ", "_") not in text]
        assert not absent, f"{name} response -f {fmt}: missing {absent}"


# ---- sweep: every grid point's numbers and every refined crossing, in every format --------------

SWEEPS = {  # problem → ranges: a Campbell diagram with a divergence range, damping, two parameters
    "gyroscopic-stabilised": ("Omega=0:2:0.25",),
    "damped-two-dof": None,
    "two-mass-three-springs": None,
}


@functools.cache
def _sweep_report(name: str):
    from vibcalc.analysis.sweep import load_swept, parse_axis

    path = next(p for p in PROBLEMS if p.stem == name)
    text = path.read_text(encoding="utf-8")
    ranges = SWEEPS[name]
    if ranges is None:  # the first two parameters with values, each over a small range around it
        problem = load(path)
        named = [(p.name, float(p.value)) for p in problem.parameters if p.value is not None][:2]
        ranges = tuple(f"{n}={v / 2!r}:{2 * v!r}:4n" for n, v in named)
    axes = [parse_axis(r) for r in ranges]
    return rp.parameter_sweep(load_swept(text, name, {}, {}, axes), axes)


def sweep_expected(data: dict) -> tuple[list[float], list[str]]:
    """The sweep's numbers a reader must find: each grid value, every ω, ζ and positive growth rate,
    and every refined crossing with its ω."""
    sweep = data["sweep"]
    points = sweep["points"]
    numbers = [x for values in points["parameters"].values() for x in values]
    numbers += [x for row in points["omega_rad_s"] for x in row if x is not None]
    if not sweep["undamped"]:
        numbers += [x for row in points["zeta"] for x in row if x is not None]
    numbers += [x for row in points["growth_rate_per_s"] for x in row if x is not None and x > 0]
    for c in sweep["crossings"]:
        numbers.append(c["value"])
        if c["omega_rad_s"] is not None:
            numbers.append(c["omega_rad_s"])
    words = sorted(
        {c["kind"] for c in sweep["crossings"]} | {c["how"] for c in sweep["crossings"] if c["order"] is None}
    )
    return numbers, words


@pytest.mark.parametrize("name", sorted(SWEEPS))
@pytest.mark.parametrize("fmt", FORMATS)
def test_every_format_shows_every_sweep_result(name, fmt):
    report = _sweep_report(name)
    numbers, words = sweep_expected(report.to_dict())
    text = render(report, fmt, RenderOptions(width=400))
    found = _numbers(text)
    missing = [x for x in numbers if not _appears(x, found)]
    assert not missing, f"{name} sweep -f {fmt}: missing {missing[:10]}"
    absent = [w for w in words if w not in text and w.replace(" ", "_") not in text]
    assert not absent, f"{name} sweep -f {fmt}: missing {absent}"


def test_the_sweep_latex_compiles(tmp_path):
    _compile(render(_sweep_report("gyroscopic-stabilised"), "latex", RenderOptions()), tmp_path, "sweep")
