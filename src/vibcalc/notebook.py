"""The notebook view of a result: its page as ``--format html`` draws it (:func:`html_view`), a short HTML
summary of its JSON object (``to_dict()``), and display math.

>>> html_summary({"title": "t", "file": "f", "command": "freq", "dof": 1, "generalized_coordinates": ["x"],
...               "warnings": []})
"<div class='vibcalc'><p><b>t</b> (f, freq): 1 degree of freedom in x</p></div>"
"""

from __future__ import annotations

import html


def _number(value: float | None) -> str:
    return "–" if value is None else f"{value:.6g}"


def html_view(answer) -> str:
    """An answer's page as ``--format html`` draws it (render/html.py: MathML, no script), as one
    ``<div class="vibcalc">`` for a notebook's output cell."""
    from vibcalc.render.html import render_html
    from vibcalc.render.options import RenderOptions

    return render_html(answer.document(), RenderOptions(), fragment=True)


def html_summary(data: dict) -> str:
    """An HTML summary: the problem, the modes, the matrices (for notebooks)."""
    e = html.escape
    parts = [
        f"<div class='vibcalc'><p><b>{e(data['title'])}</b> ({e(data['file'])}, {e(data['command'])}): "
        f"{data['dof']} degree{'s' if data['dof'] != 1 else ''} of freedom in "
        f"{e(', '.join(data['generalized_coordinates']) or '–')}</p>"
    ]
    if data.get("modes"):
        rows = "".join(
            f"<tr><td>{m['index']}</td><td>{e(m['kind'])}</td><td>{_number(m['omega_rad_s'])}</td>"
            f"<td>{_number(m['f_hz'])}</td><td>{_number(m['zeta'])}</td>"
            f"<td>{_inline(m['closed_form'])}</td></tr>"
            for m in data["modes"]
        )
        parts.append(
            "<table><thead><tr><th>mode</th><th>kind</th><th>ω [rad/s]</th><th>f [Hz]</th><th>ζ</th>"
            f"<th>closed form</th></tr></thead><tbody>{rows}</tbody></table>"
        )
    verification = data.get("verification")
    if verification:
        rows = "".join(
            f"<tr><td>{c['index']}</td><td>{e(c['quantity'])}</td><td>{_number(c['predicted'])}</td>"
            f"<td>{_number(c['simulated'])}</td><td>{_number(c['relative_error'])}</td>"
            f"<td>{'–' if c['passed'] is None else ('yes' if c['passed'] else 'NO')}</td></tr>"
            for c in verification["modes"]
        )
        parts.append(
            "<table><thead><tr><th>mode</th><th>quantity</th><th>predicted</th><th>simulated</th>"
            f"<th>relative error</th><th>passed</th></tr></thead><tbody>{rows}</tbody></table>"
        )
    for warning in data["warnings"]:
        parts.append(f"<p>warning: {e(warning['message'])}</p>")
    parts.append("</div>")
    return "".join(parts)


def _inline(expression: dict | None) -> str:
    return "" if expression is None else "\\(" + html.escape(expression["latex"]) + "\\)"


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
