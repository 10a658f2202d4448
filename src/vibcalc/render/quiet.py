"""``--quiet``: only the numbers, one a line (the answer's ``quiet()``; no document is built for them)."""

from __future__ import annotations

from vibcalc.render.options import RenderOptions


def render_quiet(answer, options: RenderOptions) -> str:
    """Only the numbers: the answer's lines (one frequency a line in the chosen unit, the equations
    of ``derive``, the DOF of ``check``)."""
    lines = answer.quiet(options.unit)
    return "\n".join(lines) + ("\n" if lines else "")
