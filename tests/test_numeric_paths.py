"""Exact numbers past 64 bits reach every numeric path as floats (issue 27, point 4).

``W = log(1e26)`` is read exactly, as log(10**26); printed into lambdify's code that is numpy.log of a
Python int too large for any numpy type, which raised a TypeError ("loop of ufunc does not support
argument 0 of type int") on the Floquet path, in verify and in simulate. The fix is of the class: vibcalc
calls lambdify in one place, ``analysis.support.lambdify_numeric``, which makes such numbers floats.
"""

from __future__ import annotations

import ast
import json
import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from vibcalc.cli import app

SRC = Path(__file__).resolve().parent.parent / "src" / "vibcalc"
KAPITZA = """\
title: Kapitza's pendulum, its frequency written as a logarithm of a big number
coordinates: theta
parameters: m = 1, l = 1, g = 9.81, a = 0.1, W = {W}
point S = (0, a*cos(W*t))
point P = S + (l*sin(theta), -l*cos(theta))
mass m at P
gravity g
about theta = pi
"""


def _run(tmp_path: Path, text: str, *args: str):
    path = tmp_path / "problem.txt"
    path.write_text(text, encoding="utf-8")
    return CliRunner().invoke(app, [*args, str(path)])


def test_lambdify_is_called_in_one_place():
    callers = []
    for path in sorted(SRC.rglob("*.py")):
        if path.name.startswith("_lark") or path.name.startswith("_grammar"):
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Attribute) and node.attr == "lambdify":
                callers.append(str(path.relative_to(SRC)))
    assert set(callers) <= {str(Path("analysis") / "support.py")}, callers


def _monodromy_multipliers(W: float, g: float = 9.81, l: float = 1.0, a: float = 0.1) -> np.ndarray:
    """By hand: about the upright, φ'' = (g − a W² cos Wt)/l · φ (the pivot's acceleration −a W² cos Wt
    added to gravity); the multipliers are the eigenvalues of the monodromy matrix over T = 2π/W."""
    from scipy.integrate import solve_ivp

    def rhs(t, y):
        return [y[1], (g - a * W**2 * math.cos(W * t)) / l * y[0]]

    period = 2 * math.pi / W
    columns = [solve_ivp(rhs, (0, period), e, rtol=1e-12, atol=1e-14).y[:, -1] for e in ([1, 0], [0, 1])]
    return np.linalg.eigvals(np.array(columns).T)


@pytest.mark.parametrize("written", ["log(1e26)", "60*atan(1e30)*2/pi"])
def test_a_big_number_inside_a_function_gives_the_floquet_multipliers(tmp_path, written):
    done = _run(tmp_path, KAPITZA.format(W=written), "freq", "--json")
    assert done.exit_code == 0, done.output
    floquet = json.loads(done.stdout)["floquet"]
    W = {"log(1e26)": 26 * math.log(10), "60*atan(1e30)*2/pi": 60.0}[written]
    expected = sorted(_monodromy_multipliers(W), key=lambda z: z.imag)
    found = sorted((complex(m["re"], m["im"]) for m in floquet["multipliers"]), key=lambda z: z.imag)
    assert np.allclose(found, expected, rtol=0, atol=1e-7)
    assert floquet["stability"] == "stable"


@pytest.mark.parametrize("command", [["verify"], ["simulate", "--until", "0.5"]])
def test_a_big_number_inside_a_function_is_simulated(tmp_path, command):
    done = _run(tmp_path, KAPITZA.format(W="log(1e26)"), *command)
    assert done.exit_code == 0, done.output
    assert "internal error" not in done.output
