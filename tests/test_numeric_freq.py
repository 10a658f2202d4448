"""``freq -q`` by the numeric route (vibcalc.numeric.freq) against the general route, byte for byte.

The reference is the general (sympy) route run on the same file with the same options: the numeric route
must print exactly what it prints, on stdout and on stderr, with the same exit code, or not answer at all
(then the general route does). Every bundled problem the reader reads is run through both, and the n-link
pendulum with --set N=1..40; where the route answers, that is asserted too, so that the comparison is not
the general route against itself. Its frequencies are checked against the Laguerre zeros (ω² = λ g / l,
mpmath) as well, and a fresh process shows that the 10-link pendulum's ``freq -q`` imports no sympy.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from vibcalc.cli import app
from vibcalc.cli.commands import modal
from vibcalc.errors import Source
from vibcalc.lang.syntax import parse
from vibcalc.numeric import freq as numeric_freq
from vibcalc.numeric.reader import OutsideSubset, read

ROOT = Path(__file__).resolve().parents[1]
PENDULUM = ROOT / "problems" / "n-link-pendulum.txt"


def _pendulum(n: int) -> str:
    sys.path.insert(0, str(ROOT / "bench"))
    try:
        from problems import pendulum
    finally:
        sys.path.remove(str(ROOT / "bench"))
    return pendulum(n)


def _reads(path: Path) -> bool:
    try:
        read(parse(Source(path.name, path.read_text())))
    except OutsideSubset:
        return False
    return True


READ = [path for path in sorted((ROOT / "problems").glob("*.txt")) if _reads(path)]


def _run(args: list[str], numeric: bool, monkeypatch) -> tuple[int, str, str, bool]:
    """(exit code, stdout, stderr, whether the numeric route answered) of ``vibcalc ARGS``; ``numeric``
    False: the route is not tried (the general route alone, as before it existed)."""
    from typer.testing import CliRunner

    answered = []
    route = modal._numeric_frequencies

    def tried(job, given):
        answer = route(job, given) if numeric else None
        answered.append(answer is not None)
        return answer

    monkeypatch.setattr(modal, "_numeric_frequencies", tried)
    result = CliRunner().invoke(app, args)
    monkeypatch.setattr(modal, "_numeric_frequencies", route)
    return result.exit_code, result.stdout, result.stderr, any(answered)


def _same(args: list[str], monkeypatch) -> bool:
    """Assert both routes print the same bytes; whether the numeric route answered."""
    code, out, err, answered = _run(args, True, monkeypatch)
    general = _run(args, False, monkeypatch)
    assert (code, out, err) == general[:3]
    assert out  # a run that answers something
    return answered


@pytest.mark.parametrize("path", READ, ids=lambda p: p.name)
def test_every_bundled_problem_the_reader_reads_prints_the_same(path, monkeypatch):
    _same(["freq", "-q", str(path)], monkeypatch)


def test_the_route_answers_the_bundled_pendulum_and_not_what_its_rule_leaves_out(monkeypatch):
    answered = {path.name for path in READ if _same(["freq", "-q", str(path)], monkeypatch)}
    assert {"n-link-pendulum.txt", "pulley.txt", "spring-chain-loop.txt"} <= answered  # the pendulum's and linear rules
    # three links: the general route seeks closed forms (and notes there are none)
    assert not answered & {"triple-pendulum.txt", "double-pendulum.txt"}


@pytest.mark.parametrize("n", range(1, 41))
def test_the_n_link_pendulum_prints_the_same_at_every_size(n, monkeypatch):
    answered = _same(["freq", "-q", str(PENDULUM), "--set", f"N={n}"], monkeypatch)
    assert answered == (n > numeric_freq.SYMBOLIC_DOF_LIMIT)


@pytest.mark.parametrize("n", [4, 10, 20])
def test_the_written_out_pendulum_prints_the_same(n, tmp_path, monkeypatch):
    path = tmp_path / f"p{n}.txt"
    path.write_text(_pendulum(n))
    assert _same(["freq", "-q", str(path)], monkeypatch)
    assert _same(["freq", "-q", "--unit", "hz", str(path)], monkeypatch)


@pytest.mark.parametrize(
    "args",
    [
        ["freq", "-q", "--about", "theta1=pi"],  # another start: the general route
        ["freq", "-q", "--modes", "2"],
        ["freq"],  # the table: the general route
        ["freq", "--json"],
    ],
    ids=["about", "modes", "plain", "json"],
)
def test_what_the_route_does_not_take_is_the_general_routes(args, tmp_path, monkeypatch):
    path = tmp_path / "p5.txt"
    path.write_text(_pendulum(5))
    code, out, err, answered = _run([*args, str(path)], True, monkeypatch)
    assert not answered and code == 0 and out


def test_a_parameter_nothing_reads_is_left_to_the_general_route_and_its_warning(tmp_path, monkeypatch):
    path = tmp_path / "p.txt"
    path.write_text(_pendulum(5).replace("g = 9.81", "g = 9.81, k = 3"))
    code, out, err, answered = _run(["freq", "-q", str(path)], True, monkeypatch)
    assert not answered and "nothing uses it" in err
    assert _run(["freq", "-q", str(path)], False, monkeypatch)[:3] == (code, out, err)


def test_its_frequencies_are_the_laguerre_zeros():
    """ω² = λ g / l, λ the zeros of the Laguerre polynomial L_N (equal masses on equal rods), in mpmath."""
    import mpmath

    for n in (4, 10, 20):
        answer = numeric_freq.frequencies(parse(Source("p", _pendulum(n))), {}, "p")
        assert answer is not None
        mpmath.mp.dps = 40
        zeros = sorted(mpmath.polyroots(_laguerre(n), maxsteps=400, extraprec=400))
        expected = [float(mpmath.sqrt(z * mpmath.mpf("9.81"))) for z in zeros]
        got = [float(line) for line in answer.quiet("rad/s")]
        assert got == pytest.approx(expected, rel=1e-10)


def _laguerre(n: int) -> list:
    """The coefficients of L_n, highest power first: (−1)^k C(n, k) / k!."""
    import mpmath

    return [mpmath.mpf((-1) ** k) * mpmath.binomial(n, k) / mpmath.factorial(k) for k in range(n, -1, -1)]


def test_freq_of_the_ten_link_pendulum_imports_no_sympy(tmp_path):
    path = tmp_path / "p10.txt"
    path.write_text(_pendulum(10))
    script = (
        "import sys\nfrom vibcalc.cli import app\n"
        f"sys.argv = ['vibcalc', 'freq', '-q', {str(path)!r}]\n"
        "try:\n    app()\nexcept SystemExit:\n    pass\n"
        "print('sympy' in sys.modules, file=sys.stderr)\n"
    )
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True)
    assert len(done.stdout.split()) == 10
    assert done.stderr.split() == ["False"]


def test_a_hostile_family_size_gets_the_general_routes_bound_at_once(tmp_path, monkeypatch):
    """N = 10⁸ links: the reader stops before reading a member (its own bound), and the general route says
    the expansion is bounded (E-code TOO_LARGE), the same bytes as without the route."""
    path = tmp_path / "huge.txt"
    path.write_text(PENDULUM.read_text().replace("N = 4", "N = 100000000"))
    assert (
        _run(["freq", "-q", str(path)], True, monkeypatch)[:3]
        == _run(["freq", "-q", str(path)], False, monkeypatch)[:3]
    )
    code, _, err, answered = _run(["freq", "-q", str(path)], True, monkeypatch)
    assert code == 1 and "bounds the expansion" in err and not answered


def test_the_file_is_parsed_once_for_both_routes(tmp_path, monkeypatch):
    """The numeric route reads the parse tree the general route then builds: one parse a file, whichever
    answers (the 10-link pendulum: the numeric route; the double pendulum: the general route)."""
    from vibcalc.lang import build, syntax

    parses = []
    real = syntax.parse

    def counted(source, *args, **kwargs):
        parses.append(source.name)
        return real(source, *args, **kwargs)

    monkeypatch.setattr(syntax, "parse", counted)
    monkeypatch.setattr(build, "parse", counted)
    path = tmp_path / "p10.txt"
    path.write_text(_pendulum(10))
    double = ROOT / "problems" / "double-pendulum.txt"
    assert _run(["freq", "-q", str(path)], True, monkeypatch)[3]
    assert not _run(["freq", "-q", str(double)], True, monkeypatch)[3]
    assert parses == [str(path), str(double)]


def test_a_byte_order_mark_and_a_text_that_does_not_parse_print_as_the_general_route(tmp_path, monkeypatch):
    marked = tmp_path / "marked.txt"
    marked.write_text("\ufeff" + _pendulum(5), encoding="utf-8")
    assert _same(["freq", "-q", str(marked)], monkeypatch)  # the loader's text: the route takes it
    broken = tmp_path / "broken.txt"
    broken.write_text(_pendulum(5) + "mass m at (1, \n", encoding="utf-8")
    code, out, err, answered = _run(["freq", "-q", str(broken)], True, monkeypatch)
    assert (code, out, err) == _run(["freq", "-q", str(broken)], False, monkeypatch)[:3]
    assert code == 1 and not out and not answered and f"{broken}:" in err
