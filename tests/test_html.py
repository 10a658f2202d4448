"""``--format html`` and ``modes --animate``: one self-contained page, checked as text and in a real browser.

The browser is the system's Chromium (Debian: ``apt-get install -y chromium chromium-driver``; ``.ci/run``
installs it when /usr/bin/chromium is missing). Without it these tests fail, saying how to install it: they
are part of the default suite, never skipped. Each page is loaded headless with a probe script appended
(the page itself has none); 700 ms of virtual time after the load, the probe writes what it measured into
the DOM, which ``--dump-dom`` prints: every formula a MathML element with a size, no TeX left in the text,
the SMIL animations playing, and, paused with their clock set to times of the cycle (never waited for), a
moving place where its frames put it at each of those times.
The browser's console (``--enable-logging=stderr``) must show nothing but the probe's own line.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import xml.etree.ElementTree as ET

import pytest
from conftest import PROBLEMS_DIR

from vibcalc.cli import app
from vibcalc.drawing import FRAMES

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
INSTALL = (
    "the HTML tests drive the system's Chromium, which is missing: install it with "
    "'apt-get install -y chromium chromium-driver' (Debian/Ubuntu; .ci/run does this), then run the tests again"
)

PROBE = """<script>
const FRAMES = __FRAMES__;
const errors = [];
window.addEventListener("error", (e) => errors.push(String(e.message)));
window.addEventListener("load", () => setTimeout(() => {
  const out = document.body;
  const maths = [...document.querySelectorAll("math")];
  out.setAttribute("data-math", String(maths.length));
  out.setAttribute("data-mathml", String(maths.filter((m) => m instanceof MathMLElement).length));
  out.setAttribute("data-drawn", String(maths.filter((m) => m.getBoundingClientRect().width > 0).length));
  const text = out.innerText;
  out.setAttribute("data-tex", String(/\\\\[A-Za-z]+|\\$/.test(text)));
  const moving = document.querySelector("svg.animation animate[attributeName=cx]");
  if (moving) {
    // the animation's own clock, set rather than waited for: what the page shows at a time of its cycle
    // does not depend on how fast the machine got there
    const circle = moving.parentElement, svg = circle.ownerSVGElement;
    out.setAttribute("data-running", String(!svg.animationsPaused()));
    svg.pauseAnimations();
    const dur = parseFloat(moving.getAttribute("dur"));
    const places = [0, 1, 2, 3, 4, 6, 12].map((k) => {
      svg.setCurrentTime((k / FRAMES) * dur);
      return `${k}:${circle.cx.animVal.value}`;
    });
    out.setAttribute("data-cx", places.join(" "));
    out.setAttribute("data-cx-values", moving.getAttribute("values"));
  }
  out.setAttribute("data-errors", String(errors.length));
  console.log("vibcalc probe done");
}, 700));
</script>""".replace("__FRAMES__", str(FRAMES))


def _page(runner, *args) -> str:
    result = runner.invoke(app, [*args, "--format", "html"])
    assert result.exit_code == 0, result.stderr
    return result.stdout


@pytest.fixture(scope="module")
def pages():
    from typer.testing import CliRunner

    runner = CliRunner()
    return {
        "derive": _page(runner, "derive", "--show-steps", str(PROBLEMS_DIR / "spring-pendulum.txt")),
        "modes": _page(runner, "modes", str(PROBLEMS_DIR / "coupled-pendulums.txt")),
        "response": _page(runner, "response", str(PROBLEMS_DIR / "vibration-absorber.txt"), "--points", "60"),
    }


@pytest.fixture(scope="module")
def browsed(pages, tmp_path_factory):
    """Each page as the browser found it, loaded once for the tests below."""
    return {name: _browse(page, tmp_path_factory.mktemp(name)) for name, page in pages.items()}


def _browse(page: str, tmp_path) -> tuple[dict[str, str], list[str]]:
    """Load ``page`` with the probe in headless Chromium: the probe's attributes and the console's lines."""
    if not os.path.exists(CHROMIUM):
        pytest.fail(INSTALL)
    path = tmp_path / "page.html"
    path.write_text(page.replace("</body>", PROBE + "</body>"), encoding="utf-8")
    try:
        done = _chromium(path, tmp_path)
    except subprocess.TimeoutExpired as exc:
        pytest.fail(f"Chromium did not finish loading the page in {exc.timeout} s: {exc.stderr!r:.2000}")
    body = re.search(r"<body([^>]*)>", done.stdout)
    assert body is not None, (done.returncode, done.stdout[-2000:], done.stderr[-3000:])
    found = dict(re.findall(r'data-([a-z-]+)="([^"]*)"', body.group(1)))
    console = [line for line in done.stderr.splitlines() if ":CONSOLE" in line]
    return found, console


def _chromium(path, tmp_path) -> subprocess.CompletedProcess:
    """One headless load of the page, the DOM on stdout once the virtual time is spent (a hang guard of
    10 minutes, not a measurement: the machine may be loaded)."""
    return subprocess.run(
        [
            CHROMIUM,
            "--headless",
            "--disable-gpu",
            "--no-sandbox",
            "--no-first-run",
            "--disable-dev-shm-usage",
            f"--user-data-dir={tmp_path / 'profile'}",
            "--enable-logging=stderr",
            "--v=0",
            "--virtual-time-budget=5000",
            "--dump-dom",
            path.as_uri(),
        ],
        capture_output=True,
        text=True,
        timeout=600,
    )


@pytest.mark.parametrize("name", ["derive", "modes", "response"])
def test_the_page_loads_in_a_browser_with_every_formula_in_mathml(pages, browsed, name):
    found, console = browsed[name]
    assert [line for line in console if "vibcalc probe done" not in line] == []  # no console error or warning
    assert len(console) == 1, "the probe did not run"
    assert found["errors"] == "0"
    count = pages[name].count("<math")
    assert count > 0
    assert found["math"] == found["mathml"] == found["drawn"] == str(count)  # each one MathML, drawn with a width
    assert found["tex"] == "false"  # no \frac or $ left in what a reader sees


def test_the_modes_animate_in_the_browser(browsed):
    found, _ = browsed["modes"]
    assert found["running"] == "true"  # the page's animations are not paused: they play on their own
    # with the animations paused and their clock set to k/FRAMES of a cycle, the place is the k-th frame's
    # (the times are set, not waited for: nothing here follows the machine's speed or load)
    frames = [float(x) for x in found["cx-values"].split(";")]
    assert len(frames) == FRAMES + 1
    shown = {int(k): float(x) for k, x in (pair.split(":") for pair in found["cx"].split())}
    for k, x in shown.items():
        assert x == pytest.approx(frames[k], abs=0.01), k
    # and it moves: a real mode's places pass through the equilibrium a quarter cycle on
    assert abs(shown[FRAMES // 4] - shown[0]) > 5  # pixels


def test_the_page_is_self_contained(pages):
    for page in pages.values():
        assert page.startswith("<!DOCTYPE html>")
        assert "<script" not in page and "<link" not in page and "<img" not in page and "@import" not in page
        addresses = set(re.findall(r"https?://[^\s\"'<>]+", page))
        assert addresses <= {"http://www.w3.org/2000/svg", "http://www.w3.org/1999/xlink"}, addresses
    assert pages["response"].count("<svg") == 1  # the Bode plot, inline
    assert pages["modes"].count('<svg xmlns="http://www.w3.org/2000/svg" class="animation"') == 1


def test_user_text_is_escaped(runner, tmp_path):
    problem = tmp_path / "p.txt"
    problem.write_text(
        'title: <script>alert("x")</script> & <b>bold</b>\ncoordinates: x\nparameters: m = 1, k = 4\n'
        "mass m at x\nspring k stretch x\n",
        encoding="utf-8",
    )
    for command in ("freq", "modes", "derive"):
        result = runner.invoke(app, [command, str(problem), "--format", "html"])
        assert result.exit_code == 0, result.stderr
        assert "<script" not in result.stdout and "<b>" not in result.stdout
        assert "&lt;script&gt;alert(&quot;x&quot;)&lt;/script&gt; &amp; &lt;b&gt;bold&lt;/b&gt;" in result.stdout


def test_a_scalar_system_gets_moving_bars(runner):
    page = _page(runner, "modes", str(PROBLEMS_DIR / "three-mass-chain.txt"))
    assert page.count('<animate attributeName="height"') > 0


def test_a_page_without_a_picture_says_why(runner, tmp_path):
    problem = tmp_path / "p.txt"
    problem.write_text(
        "coordinates: theta\nparameters: m, l, g\npoint P = (l*sin(theta), -l*cos(theta))\nmass m at P\ngravity g\n",
        encoding="utf-8",
    )
    page = _page(runner, "modes", str(problem))
    assert "No picture: a picture of the modes needs a value for every parameter" in page
    assert "<math" in page  # the symbolic working is all there


def test_animate_writes_a_valid_moving_svg(runner, tmp_path):
    target = tmp_path / "modes.svg"
    result = runner.invoke(app, ["modes", str(PROBLEMS_DIR / "coupled-pendulums.txt"), "--animate", str(target)])
    assert result.exit_code == 0, result.stderr
    assert f"to {target}" in result.stderr
    root = ET.parse(target).getroot()  # well-formed XML
    assert root.tag == "{http://www.w3.org/2000/svg}svg"
    animations = root.findall(".//{http://www.w3.org/2000/svg}animate")
    assert animations
    for animate in animations:  # one value a frame, and the first again to close the cycle
        values = animate.get("values", "").split(";")
        assert len(values) == FRAMES + 1 and values[0] == values[-1]
        assert animate.get("repeatCount") == "indefinite"


def test_animate_writes_a_looping_gif(runner, tmp_path):
    from PIL import Image  # matplotlib's own dependency, which its PillowWriter uses

    target = tmp_path / "modes.gif"
    result = runner.invoke(app, ["modes", str(PROBLEMS_DIR / "simple-pendulum.txt"), "--animate", str(target)])
    assert result.exit_code == 0, result.stderr
    with Image.open(target) as gif:
        assert gif.format == "GIF" and gif.n_frames == FRAMES and gif.info.get("loop") == 0
        first = gif.convert("RGB").tobytes()
        gif.seek(FRAMES // 2)  # half a cycle on, the pendulum is on the other side
        assert gif.convert("RGB").tobytes() != first
    assert [p.name for p in tmp_path.iterdir()] == ["modes.gif"]  # no temporary file left


def test_animate_refuses_other_names(runner, tmp_path):
    pendulums = str(PROBLEMS_DIR / "coupled-pendulums.txt")
    other = runner.invoke(app, ["modes", pendulums, "--animate", str(tmp_path / "m.png")])
    assert other.exit_code == 2 and "ending in .svg or .gif" in other.stderr
    assert list(tmp_path.iterdir()) == []


def test_one_page_is_one_problem(runner):
    pulley = str(PROBLEMS_DIR / "pulley.txt")
    result = runner.invoke(app, ["freq", pulley, pulley, "--format", "html"])
    assert result.exit_code == 2
    assert "one page for 2 problem files" in result.stderr
    assert result.stdout == ""


def test_the_mathml_of_derivatives_has_dots_not_fractions():
    import sympy as sp

    from vibcalc.render.html import mathml

    t = sp.Symbol("t")
    theta = sp.Function("theta")(t)
    text = mathml(theta.diff(t) + theta.diff(t, 2) + sp.Symbol("k__2") + sp.Symbol("l0"))
    assert text.count("<mover") == 2 and "\u02d9" in text and "\u00a8" in text
    assert "<mi>k__2</mi>" in text  # a name with __ as written, not k²
    assert "<msub><mi>l</mi><mi>0</mi></msub>" in text
    assert "(t)" not in text and "&" not in text
