"""A complex mode shape's reference entry — its largest — is exactly 1 at phase 0: a complex quotient z/z
rounds to 1 ± 1e-16i about one time in five, which printed a phase of −2.46e-16° (a new user's 3-mass chain
with non-proportional damping). Checked against the state matrix's eigenvectors built here in numpy."""

from __future__ import annotations

import json

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from typer.testing import CliRunner

from vibcalc.cli import app
from vibcalc.numeric.mode_numbers import complex_shape, signed_magnitudes

CHAIN = """coordinates: x1, x2, x3
parameters: m1 = 1, m2 = 2, m3 = 3, k1 = 100, k2 = 200, k3 = 300, k4 = 400, c1 = 2, c2 = 1
mass m1 at x1
mass m2 at x2
mass m3 at x3
spring k1 stretch x1
spring k2 stretch x2 - x1
spring k3 stretch x3 - x2
spring k4 stretch x3
damper c1 rate x1'
damper c2 rate x3' - x2'
"""

finite = st.floats(-1e3, 1e3, allow_nan=False).filter(lambda x: abs(x) > 1e-6)


@given(st.lists(st.tuples(finite, finite), min_size=2, max_size=6))
def test_the_largest_entry_is_exactly_one_at_phase_zero(parts):
    vector = np.array([complex(a, b) for a, b in parts])
    shape = complex_shape(vector)
    if shape is None:  # real to round-off: the real shape's rule applies
        return
    k = int(np.argmax(np.abs(vector)))
    magnitude, phase = signed_magnitudes(shape)
    assert shape[k] == 1 and magnitude[k] == 1.0 and phase[k] == 0.0


def test_the_chains_reference_entries_print_phase_zero(tmp_path):
    path = tmp_path / "chain.txt"
    path.write_text(CHAIN, encoding="utf-8")
    result = CliRunner().invoke(app, ["modes", "--json", str(path)])
    assert result.exit_code == 0, result.output
    modes = json.loads(result.stdout)["modes"]
    M = np.diag([1.0, 2.0, 3.0])
    K = np.array([[300.0, -200, 0], [-200, 500, -300], [0, -300, 700]])
    C = np.array([[2.0, 0, 0], [0, 1, -1], [0, -1, 1]])
    n = 3
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    values, vectors = np.linalg.eig(A)
    upper = [i for i in np.argsort(np.abs(values)) if values[i].imag > 0]
    assert len(modes) == len(upper) == 3
    for mode, i in zip(modes, upper):
        phi = vectors[:n, i]
        k = int(np.argmax(np.abs(phi)))  # numpy's largest entry is the reference
        assert mode["shape"][k] == 1.0 and mode["shape_phase_deg"][k] == 0.0, mode
        truth = np.degrees(np.angle(phi / phi[k]))
        truth = np.where(truth > 90, truth - 180, np.where(truth <= -90, truth + 180, truth))
        assert np.allclose(mode["shape_phase_deg"], truth, atol=1e-8), (mode["shape_phase_deg"], truth)
