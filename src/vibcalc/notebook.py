r"""The notebook view of a result: its page as ``--format html`` draws it (:func:`html_view`), and its
equations, matrices and working as display math (:func:`latex_summary`, from its JSON object).

>>> latex_summary({"equations": [{"latex": "x = 0"}]})
'$$\\begin{aligned}& x = 0\\end{aligned}$$'
"""

from __future__ import annotations


def html_view(answer) -> str:
    """An answer's page as ``--format html`` draws it (render/html.py: MathML, no script), as one
    ``<div class="vibcalc">`` for a notebook's output cell."""
    from vibcalc.render.html import render_html
    from vibcalc.render.options import RenderOptions

    return render_html(answer.document(), RenderOptions(), fragment=True)


def latex_summary(data: dict) -> str | None:
    """The equations, matrices and working as display math (for notebooks)."""
    lines: list[str] = []
    for equation in data.get("equations", []):
        lines.append(equation["latex"])
    matrices = data.get("matrices")
    if matrices:
        for name, symbol in (("mass", "M"), ("damping", "C"), ("gyroscopic", "G"), ("stiffness", "K")):
            lines.append(f"{symbol} = {matrices[name]['latex']}")
    for mode in data.get("modes", []):
        if mode["closed_form"]:
            lines.append(f"\\omega_{{{mode['index']}}} = {mode['closed_form']['latex']}")
        if mode.get("growth_rate_closed_form"):  # an unstable mode's growth rate, never written as ω
            lines.append(f"\\sigma_{{{mode['index']}}} = {mode['growth_rate_closed_form']['latex']}")

    def formulas(formula) -> list[str]:
        if isinstance(formula, list):
            return [line for item in formula for line in formulas(item)]
        label = formula.get("label_latex")
        return [f"{label} = {formula['latex']}" if label else formula["latex"]]

    for step in data.get("steps", []):
        lines.append(f"\\text{{{_latex_text(step['title'])}}}")
        lines.extend(formulas(step["formula"]))
    if not lines:
        return None
    return "$$\\begin{aligned}" + " \\\\ ".join(f"& {line}" for line in lines) + "\\end{aligned}$$"


def _latex_text(text: str) -> str:
    specials = {"\\": r"\textbackslash{}", "{": r"\{", "}": r"\}", "$": r"\$", "&": r"\&", "#": r"\#", "_": r"\_"}
    specials |= {"%": r"\%", "^": r"\^{}", "~": r"\~{}"}
    return "".join(specials.get(char, char) for char in text)
