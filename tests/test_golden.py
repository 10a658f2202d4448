"""Golden renderings of the lecture note's two tutorials.

Regenerate with `uv run python tests/golden/regenerate.py` after a deliberate
change, and read the diff before committing it.
"""

from __future__ import annotations

import importlib.util
import subprocess
from pathlib import Path

import pytest

HERE = Path(__file__).parent / "golden"
spec = importlib.util.spec_from_file_location("regenerate", HERE / "regenerate.py")
regenerate = importlib.util.module_from_spec(spec)
spec.loader.exec_module(regenerate)

CASES = [(name, view) for name in regenerate.TUTORIALS for view in regenerate.VIEWS]


@pytest.mark.parametrize("name, view", CASES, ids=[f"{n}-{v[2]}" for n, v in CASES])
def test_rendering_matches_golden(name, view):
    command, fmt, suffix = view
    expected = (HERE / f"{name}.{suffix}").read_text(encoding="utf-8")
    assert regenerate.render(name, command, fmt) == expected


def test_latex_is_balanced():
    for name in regenerate.TUTORIALS:
        text = (HERE / f"{name}.steps.tex").read_text(encoding="utf-8")
        body = "\n".join(line for line in text.splitlines() if not line.startswith("%"))
        depth = 0
        for char in body.replace(r"\{", "").replace(r"\}", ""):
            depth += char == "{"
            depth -= char == "}"
            assert depth >= 0
        assert depth == 0
        assert body.count(r"\begin{align}") == body.count(r"\end{align}") > 0
        assert body.startswith(r"\documentclass") and body.rstrip().endswith(r"\end{document}")
        assert body.count(r"\left") == body.count(r"\right")


def _tex_engine():
    import shutil

    return shutil.which("pdflatex")


def test_latex_compiles(tmp_path):
    """With a TeX engine (CI installs texlive-latex-base), the document compiles as written."""
    engine = _tex_engine()
    if engine is None:
        import os

        assert not os.environ.get("CI"), "CI must install a TeX engine (see .ci/run)"
        pytest.skip("no TeX engine on this machine; .ci/run installs one")
    for name in regenerate.TUTORIALS:
        doc = tmp_path / f"{name}.tex"
        doc.write_text((HERE / f"{name}.steps.tex").read_text(encoding="utf-8"), encoding="utf-8")
        done = subprocess.run(
            [engine, "-interaction=nonstopmode", "-halt-on-error", doc.name],
            cwd=tmp_path,
            capture_output=True,
            text=True,
            timeout=120,
        )
        assert done.returncode == 0, done.stdout[-2000:]
        log = (tmp_path / f"{name}.log").read_text(encoding="utf-8", errors="replace")
        assert "Undefined control sequence" not in log
