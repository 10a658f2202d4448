"""The renderers' own copy of sympy's vector printers (render/text.py) prints as sympy's does, without
importing sympy.physics."""

from __future__ import annotations

import subprocess
import sys

import sympy as sp
from conftest import PROBLEMS_DIR
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from vibcalc.render.text import _vector_printing

t, x = sp.symbols("t x")
m, l, g = sp.symbols("m l g", positive=True)
q1, q2 = sp.Function("q1")(t), sp.Function("q2")(t)
w = sp.Function("w")(x, t)
LEAVES = [m, l, g, sp.Integer(2), sp.Rational(-1, 3), q1, q2, w, q1.diff(t), q2.diff(t, 2), w.diff(t), w.diff(t, 2)]


def _combine(children):
    return st.one_of(
        st.tuples(children, children).map(lambda p: p[0] + p[1]),
        st.tuples(children, children).map(lambda p: p[0] * p[1]),
        st.tuples(children, st.sampled_from([-1, 2, 3])).map(lambda p: p[0] ** p[1]),
        children.map(sp.sin),
        children.map(sp.cos),
        children.map(lambda e: sp.Function("f")(e, t)),
    )


EXPRESSIONS = st.recursive(st.sampled_from(LEAVES), _combine, max_leaves=8)


def _own_copy():
    """The copy render/text.py loads when sympy.physics is not (yet) imported: made here whatever this process
    imported before."""
    import sympy.physics.vector.printing as sympys

    names = ("sympy.physics.vector.printing", "vibcalc.render._vector_printing")
    saved = {name: sys.modules.pop(name, None) for name in names}
    try:
        return _vector_printing(), sympys
    finally:
        for name, module in saved.items():
            sys.modules.pop(name, None)
            if module is not None:
                sys.modules[name] = module


OURS, SYMPYS = _own_copy()
SLOW = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@SLOW
@given(EXPRESSIONS)
def test_the_copy_prints_every_form_as_sympy_physics_does(expr):
    ours, sympys = OURS, SYMPYS
    assert ours is not sympys and ours.__name__ == "vibcalc.render._vector_printing"
    assert ours.VectorStrPrinter().doprint(expr) == sympys.VectorStrPrinter().doprint(expr)
    assert ours.VectorLatexPrinter().doprint(expr) == sympys.VectorLatexPrinter().doprint(expr)
    settings_ = {"use_unicode": True, "wrap_line": False}
    assert ours.VectorPrettyPrinter(settings_).doprint(expr) == sympys.VectorPrettyPrinter(settings_).doprint(expr)


def test_printing_a_derivation_loads_no_sympy_physics_vector():
    """Printing sin(q) or q̇ once imported sympy.physics.vector.functions (for ``dynamicsymbols._t``), and with it
    sympy.physics.vector and sympy.physics with its units: 0.45 s of CPU outside the console script (which
    stands in for the units), 0.05 s inside it. (sympy's simplify still imports the units.)"""
    path = str(PROBLEMS_DIR / "double-pendulum.txt")
    code = (
        "import sys, contextlib, io\n"
        "from vibcalc.cli import main\n"
        "forms = (['--show-steps'], ['--json', '--show-steps'], ['--format', 'latex', '--show-steps'])\n"
        "for args in (['derive', *form] for form in forms):\n"
        "    with contextlib.redirect_stdout(io.StringIO()) as out:\n"
        f"        assert main(args + [{path!r}]) == 0\n"
        "    assert \"θ₁\" in out.getvalue() or 'theta' in out.getvalue()\n"
        "print(sorted(m for m in sys.modules if m.startswith('sympy.physics.vector')))\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "[]"
