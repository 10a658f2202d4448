"""The printed digits of a member's mode shapes beside lumped elements, against the exact Euler–Bernoulli
boundary-value problem: the cantilever of problems/cantilever-spring-mass.txt (EI = ρA = L = 1, m = 1,
k = 10), whose spring-mass acts on the free end as the dynamic stiffness k m ω²/(k − m ω²):

    φ(x) = C₁(cosh βx − cos βx) + C₃(sinh βx − sin βx),  φ''(1) = 0,  φ'''(1) = −k m ω²/(k − m ω²) φ(1),
    z = k φ(1)/(k − m ω²),  ω = β²,

solved here by mpmath at 40 digits and normalised as the docs say (largest |φ| over the span = 1, that value
positive; mass-normalised: ∫ρA φ² dx + m z² = 1). Every number `modes` prints (φ both ways, z both ways,
the factor, the nodes) must be the exact one to its printed digits, and every JSON number within its bound.
"""

from __future__ import annotations

import json
from pathlib import Path

import mpmath as mp
import pytest
from typer.testing import CliRunner

from vibcalc.cli import app

PROBLEM = Path(__file__).resolve().parent.parent / "problems" / "cantilever-spring-mass.txt"
M, K = 1, 10


def _frequency(b):
    w2 = b**4
    return (K - M * w2) * (1 + mp.cos(b) * mp.cosh(b)) + M * K * b * (mp.cos(b) * mp.sinh(b) - mp.sin(b) * mp.cosh(b))


def _zeros(f, lo, hi, steps):
    out = []
    for i in range(steps):
        a, b = lo + (hi - lo) * mp.mpf(i) / steps, lo + (hi - lo) * mp.mpf(i + 1) / steps
        if mp.sign(f(a)) != mp.sign(f(b)):
            out.append(mp.findroot(f, (a, b), solver="anderson"))
    return out


def _exact_modes(count: int) -> list[dict]:
    """Each mode's exact φ at the 21 stations both ways, z both ways, the factor and the nodes (in x)."""
    with mp.workdps(40):
        betas = _zeros(_frequency, mp.mpf("0.01"), mp.mpf(15), 1500)[:count]
        assert len(betas) == count
        assert abs(betas[0] ** 2 - mp.mpf("1.41938337663819")) < 1e-13  # test_fe_digits' root
        out = []
        for b in betas:
            w2 = b**4
            tip = -K * M * w2 / (K - M * w2)
            # the moment row gives (C₁, C₃) ∝ (sinh β + sin β, −(cosh β + cos β)); the shear row must vanish
            c1, c3 = mp.sinh(b) + mp.sin(b), -(mp.cosh(b) + mp.cos(b))

            def phi(x, c1=c1, c3=c3, b=b):
                return c1 * (mp.cosh(b * x) - mp.cos(b * x)) + c3 * (mp.sinh(b * x) - mp.sin(b * x))

            shear = b**3 * (c1 * (mp.sinh(b) - mp.sin(b)) + c3 * (mp.cosh(b) + mp.cos(b))) - tip * phi(1)
            assert abs(shear) < mp.mpf(10) ** -25 * (abs(c1) + abs(c3)) * b**3  # a root: the shape is one
            z = K * phi(1) / (K - M * w2)
            slope = lambda x, phi=phi: mp.diff(phi, x)  # noqa: E731
            candidates = [mp.mpf(0), mp.mpf(1), *_zeros(slope, mp.mpf(0), mp.mpf(1), 400)]
            top = max(abs(phi(x)) for x in candidates)
            first = next(phi(x) for x in sorted(candidates) if abs(phi(x)) >= top * (1 - mp.mpf("1e-6")))
            peak = top if first > 0 else -top
            norm = mp.quad(lambda x, phi=phi: phi(x) ** 2, mp.linspace(0, 1, 9)) + M * z**2
            factor = abs(peak) / mp.sqrt(norm)
            values = [phi(mp.mpf(i) / 20) / peak for i in range(21)]
            out.append(
                {
                    "omega": float(w2**0.5),
                    "phi": values,
                    "phi_mass_normalised": [v * factor for v in values],
                    "z": z / peak,
                    "z_mass_normalised": z / peak * factor,
                    "factor": factor,
                    "nodes": _zeros(phi, mp.mpf("1e-9"), 1 - mp.mpf("1e-9"), 400),
                }
            )
        return out


@pytest.fixture(scope="module")
def exact():
    return _exact_modes(6)


def _right(text: str, truth) -> bool:
    """``text`` is ``truth`` to its printed digits: within half a unit of its last digit (a printed 0 is
    exact: a held end)."""
    value = mp.mpf(text)
    if value == 0:
        return abs(truth) < 1e-14
    decimals = len(text.split(".")[1]) if "." in text else 0
    return abs(value - truth) <= mp.mpf(10) ** -decimals / 2 * (1 + mp.mpf("1e-9"))


def _tables(stdout: str) -> dict[str, list[list[str]]]:
    """The plain output's tables by key (``# key columns...``): each row's cells."""
    out: dict[str, list[list[str]]] = {}
    key = None
    for line in stdout.splitlines():
        if line.startswith("# "):
            key = line[2:].split()[0]
            out[key] = []
        elif key is not None:
            out[key].append(line.split())
    return out


def test_modes_prints_only_right_digits_of_the_shapes(exact):
    # 7d0bf06 printed every value to 10 digits: mode 1's z 1.252293126 (exact 1.2522931319), mode 6's factor
    # 2.006329519 (exact 2.0063291039), the eigenvector of the assembled K kept only to ε·λ_max/gap
    out = CliRunner().invoke(app, ["modes", str(PROBLEM)])
    assert out.exit_code == 0, out.output
    tables = _tables(out.stdout)
    wrong = []
    for key, attribute in (("member-shapes", "phi"), ("member-shapes-mass-normalised", "phi_mass_normalised")):
        rows = tables[key]
        assert len(rows) == 21
        for i, row in enumerate(rows):
            for j, text in enumerate(row[2:]):
                if text != "-" and not _right(text, exact[j][attribute][i]):
                    wrong.append((key, i, j + 1, text, mp.nstr(exact[j][attribute][i], 15)))
    (largest, normalised) = tables["member-shapes-lumped"]
    for j, (a, c) in enumerate(zip(largest[2:], normalised[2:], strict=True)):
        for text, truth in ((a, exact[j]["z"]), (c, exact[j]["z_mass_normalised"])):
            if text == "-" or not _right(text, truth):
                wrong.append(("z", j + 1, text, mp.nstr(truth, 15)))
    for j, row in enumerate(tables["member-shape-constants"]):
        if not _right(row[2], exact[j]["factor"]):
            wrong.append(("factor", j + 1, row[2], mp.nstr(exact[j]["factor"], 15)))
        nodes = [] if row[1] == "none" else row[1].split(",_")
        assert len(nodes) == len(exact[j]["nodes"]), (j, row[1])
        wrong += [("node", j + 1, t, x) for t, x in zip(nodes, exact[j]["nodes"], strict=True) if not _right(t, x)]
    assert not wrong, wrong
    # and the digits are there: mode 1's shape to 7 digits or more at every station, z to 10
    assert all(len(row[2].replace("-", "").replace(".", "").lstrip("0")) >= 7 for row in tables["member-shapes"][1:-1])
    assert largest[2] == "1.252293132"


def test_json_keeps_every_digit_and_bounds_each(exact):
    out = CliRunner().invoke(app, ["modes", "--json", str(PROBLEM)])
    assert out.exit_code == 0, out.output
    modes = json.loads(out.stdout)["continuum"]["shapes"]["modes"]
    for mode, truth in zip(modes, exact, strict=True):
        bounds = mode["error_bounds"]
        for key in ("phi", "phi_mass_normalised"):
            for value, bound, x in zip(mode[key], bounds[key], truth[key], strict=True):
                assert abs(value - x) <= bound, (mode["index"], key, value, mp.nstr(x, 15), bound)
        for key, name in (("coordinates", "z"), ("coordinates_mass_normalised", "z_mass_normalised")):
            assert abs(mode[key]["z"] - truth[name]) <= bounds[key]["z"], (mode["index"], key)
        assert abs(mode["mass_normalisation_factor"] - truth["factor"]) <= bounds["mass_normalisation_factor"]
        for at, bound, x in zip(mode["nodes"], bounds["nodes"], truth["nodes"], strict=True):
            assert abs(at - x) <= bound, (mode["index"], at, x, bound)
        # the bounds are not vacuous: at most 1e-6 of the largest |φ| = 1 for these six modes
        assert max(bounds["phi"]) < 1e-6
