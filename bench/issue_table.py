"""The table of issue 13: CPU time (and peak memory) of whole `vibcalc` processes, the peer in the same run.

    uv run python bench/issue_table.py                 # every row (several minutes; derive/verify are slow)
    uv run python bench/issue_table.py --only freq     # the freq rows
    uv run python bench/issue_table.py --timeout 60 --no-peer
    uv run python bench/issue_table.py --markdown      # the benchmark table of docs/performance.md, to paste
    uv run python bench/issue_table.py --json          # one JSON object: the run and every row

Each figure is a fresh process's user + system CPU time (``os.wait4``), the median of ``--repeat`` runs,
after one warm-up run that fills the bytecode cache: CPU time, not wall time, so that a shared machine
(load ≈ 8 on 2 cores while this was written) inflates the figures less. The peer is
sympy.physics.mechanics (bench/freq_vs_peer.py's script) on the same system, timed the same way.
Every row carries the issue's figure before the work ("issue"), its target and whether it is met
(✓/✗; "?" when it cannot be judged, e.g. a ratio to the peer with ``--no-peer``).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import asdict, dataclass
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))

from freq_vs_peer import PEER  # noqa: E402

from problems import chain, pendulum  # noqa: E402

GROUPS = ("freq", "equilibrium", "derive", "verify", "batch")
TIMED_OUT = "solve timed out"  # the 2-DOF problems whose symbolic equilibrium solve ran out of time
SLOW_SOLVES = ("coupled-pendulums.txt", "planar-two-springs.txt")


@dataclass(frozen=True)
class Target:
    """What a row must reach: at most ``seconds`` of CPU, at least ``ratio`` times faster than the peer,
    under ``megabytes`` of peak memory (each ``None`` when the issue sets no such bound)."""

    seconds: float | None = None
    ratio: float | None = None
    megabytes: float | None = None

    def text(self) -> str:
        parts = []
        if self.seconds is not None:
            parts.append(f"≤ {self.seconds:g} s")
        if self.ratio is not None:
            parts.append(f"≥ {self.ratio:g}× the peer")
        if self.megabytes is not None:
            parts.append(f"< {self.megabytes:g} MB")
        return ", ".join(parts) or "–"

    def met(self, cpu: float | None, mb: float, peer: float | None, peer_run: bool) -> str:
        """✓, ✗, ? (cannot be judged: the peer was not run) or – (no target)."""
        if self.seconds is None and self.ratio is None and self.megabytes is None:
            return "–"
        if cpu is None:
            return "✗"
        verdicts = []
        if self.seconds is not None:
            verdicts.append(cpu <= self.seconds)
        if self.megabytes is not None:
            verdicts.append(mb < self.megabytes)
        if self.ratio is not None:
            if not peer_run:
                return "?" if all(verdicts) else "✗"
            verdicts.append(peer is None or peer / cpu >= self.ratio)  # a peer past the timeout: ratio > any
        return "✓" if all(verdicts) else "✗"


@dataclass
class Row:
    group: str
    case: str
    issue: str  # the issue's figure before the work ("today" in its table)
    target: str
    met: str
    vibcalc_cpu_s: float | None  # None: past the timeout, or failed
    peak_mb: float
    peer_cpu_s: float | None = None
    peer_run: bool = False
    ratio: float | None = None
    note: str = ""


def measure(args: list[str], timeout: float) -> tuple[float | None, float]:
    """(CPU seconds, peak MB) of one process, from its own rusage; CPU None past the timeout or on failure."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    process = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=ROOT, env=env)
    deadline = time.monotonic() + timeout
    while True:
        pid, status, usage = os.wait4(process.pid, os.WNOHANG)
        if pid:
            break
        if time.monotonic() > deadline:
            process.kill()
            os.wait4(process.pid, 0)
            return None, 0.0
        time.sleep(0.02)
    process.returncode = os.waitstatus_to_exitcode(status)
    cpu = usage.ru_utime + usage.ru_stime
    return (cpu if process.returncode == 0 else None), usage.ru_maxrss / 1024


def median_cpu(args: list[str], repeat: int, timeout: float) -> tuple[float | None, float]:
    runs = [measure(args, timeout) for _ in range(repeat)]
    cpus = [c for c, _ in runs]
    if any(c is None for c in cpus):
        return None, max(r for _, r in runs)
    return statistics.median(c for c in cpus if c is not None), max(r for _, r in runs)


# the 32 bundled problems when issue 13 was filed (commit 89acc99): its batch row
ISSUE_BATCH = (
    "atwood-spring.txt",
    "bar-on-two-springs.txt",
    "bead-on-ellipse.txt",
    "beaded-string.txt",
    "compound-pendulum.txt",
    "coupled-pendulums.txt",
    "cylinder-on-wedge.txt",
    "damped-oscillator.txt",
    "damped-two-dof.txt",
    "double-pendulum.txt",
    "energy-method-pendulum.txt",
    "forced-oscillator.txt",
    "free-shaft.txt",
    "geared-rotors.txt",
    "hanging-mass.txt",
    "inverted-pendulum.txt",
    "mass-on-incline.txt",
    "pendulum-horizontal-spring.txt",
    "pendulum-on-cart.txt",
    "planar-two-springs.txt",
    "point-on-circle.txt",
    "pulley.txt",
    "rolling-cylinder-spring.txt",
    "rotating-hoop.txt",
    "simple-pendulum.txt",
    "spring-pendulum.txt",
    "static-load.txt",
    "three-mass-chain.txt",
    "torsional-damper.txt",
    "triple-pendulum.txt",
    "turntable-oscillator.txt",
    "two-mass-three-springs.txt",
)


def cases(folder: Path) -> list[tuple[str, str, str, Target, list[str], list[str] | None]]:
    """(group, case, the issue's figure, target, vibcalc's command, the peer's command or None), in the
    issue's order."""
    peer = folder / "peer.py"
    peer.write_text(PEER, encoding="utf-8")
    vibcalc = [sys.executable, "-m", "vibcalc"]
    timeout = ["--timeout", "600"]  # the deadline must not cut a run the load slowed down

    def file(name: str, text: str) -> str:
        path = folder / name
        path.write_text(text, encoding="utf-8")
        return str(path)

    def freq(name: str, text: str) -> list[str]:
        return vibcalc + ["freq", "-q", *timeout, file(name, text)]

    bundled = sorted(str(p) for p in (ROOT / "problems").glob("*.txt"))
    p10, p20, c40 = file("p10.txt", pendulum(10)), file("p20.txt", pendulum(20)), file("c40.txt", chain(40))
    rows: list[tuple[str, str, str, Target, list[str], list[str] | None]] = [
        (
            "freq",
            "1-DOF problem (pulley)",
            "1.0–1.15",
            Target(0.5),
            vibcalc + ["freq", "-q", "problems/pulley.txt"],
            None,
        ),
        (
            "freq",
            "10-link pendulum",
            "0.99–1.07",
            Target(ratio=50),
            vibcalc + ["freq", "-q", *timeout, p10],
            [sys.executable, str(peer), "pendulum", "10"],
        ),
        ("freq", "40-link pendulum", "3.4", Target(1.2), freq("p40.txt", pendulum(40)), None),
        ("freq", "80-link pendulum", "15.5", Target(2.5), freq("p80.txt", pendulum(80)), None),
        ("freq", "160-link pendulum", "69", Target(6), freq("p160.txt", pendulum(160)), None),
        (
            "freq",
            "chain of 100 masses",
            "1.84 (peer 193)",
            Target(),
            freq("c100.txt", chain(100)),
            [sys.executable, str(peer), "chain", "100"],
        ),
        ("freq", "chain of 300 masses", "15.7", Target(6), freq("c300.txt", chain(300)), None),
        (
            "freq",
            "chain of 1000 masses",
            "204 (329 MB)",
            Target(15, megabytes=300),
            freq("c1000.txt", chain(1000)),
            None,
        ),
        ("derive", "derive 10-link pendulum", "11.5", Target(4), vibcalc + ["derive", *timeout, p10], None),
        ("derive", "derive 20-link pendulum", "64", Target(15), vibcalc + ["derive", *timeout, p20], None),
        ("verify", "verify 10-link pendulum", "27", Target(5), vibcalc + ["verify", *timeout, p10], None),
        ("verify", "verify 40-mass chain", "46", Target(5), vibcalc + ["verify", *timeout, c40], None),
        (
            "batch",
            f"the issue's {len(ISSUE_BATCH)} bundled problems, one call",
            "12.9",
            Target(5),
            vibcalc + ["freq", "-q", *(f"problems/{name}" for name in ISSUE_BATCH)],
            None,
        ),
        (
            # every bundled problem today; the target is the issue's per problem (5 s for 32)
            "batch",
            f"all {len(bundled)} bundled problems, one call",
            "–",
            Target(round(5 * len(bundled) / len(ISSUE_BATCH), 1)),
            vibcalc + ["freq", "-q", *bundled],
            None,
        ),
    ]
    for name in SLOW_SOLVES:  # issue 13: "2-DOF problems whose symbolic equilibrium solve times out"
        rows.append(
            (
                "equilibrium",
                f"2-DOF, {TIMED_OUT}: {name.removesuffix('.txt')}",
                "6.1",
                Target(1),
                vibcalc + ["freq", "-q", f"problems/{name}"],
                None,
            )
        )
    return rows


def run_rows(options: argparse.Namespace, on_row) -> list[Row]:
    folder = Path(tempfile.mkdtemp(prefix="vibcalc-issue-"))
    rows = []
    measure([sys.executable, "-m", "vibcalc", "freq", "-q", "problems/pulley.txt"], options.timeout)  # warm the cache
    for group, case, issue, target, ours_args, peer_args in cases(folder):
        if options.only and group != options.only:
            continue
        ours, mb = median_cpu(ours_args, options.repeat, options.timeout)
        peer_run = bool(peer_args) and not options.no_peer
        theirs = median_cpu(peer_args, 1, options.timeout)[0] if peer_args and peer_run else None
        # "with every equilibrium listed": how many are, and whether the symbolic solve still times out
        note = _equilibria(ours_args, options.timeout) if group == "equilibrium" else ""
        row = Row(
            group,
            case,
            issue,
            target.text(),
            target.met(ours, mb, theirs, peer_run),
            ours,
            round(mb, 1),
            theirs,
            peer_run,
            theirs / ours if ours and theirs else None,
            note,
        )
        rows.append(row)
        on_row(row)
    return rows


def _equilibria(args: list[str], timeout: float) -> str:
    """How many equilibria ``freq --json`` lists, and whether the symbolic solve was beyond its limits."""
    command = [a for a in args if a != "-q"] + ["--json"]
    try:
        done = subprocess.run(command, capture_output=True, text=True, cwd=ROOT, timeout=timeout)
        report = json.loads(done.stdout)
    except (subprocess.TimeoutExpired, ValueError):
        return "no answer"
    late = any("beyond the limits of symbolic work" in note for note in report.get("notes", []))
    return f"{len(report.get('equilibria', []))} equilibria" + (", closed forms beyond the limits" if late else "")


def _seconds(value: float | None, timed_out: str = "timeout") -> str:
    return timed_out if value is None else f"{value:.2f}"


def _peer(row: Row) -> str:
    if not row.peer_run:
        return "–"
    return "timeout" if row.peer_cpu_s is None else f"{row.peer_cpu_s:.2f}"


def _ratio(row: Row) -> str:
    if row.ratio is not None:
        return f"{row.ratio:.0f}×"
    if row.peer_run and row.peer_cpu_s is None and row.vibcalc_cpu_s is not None:
        return "> timeout"
    return "–"


def text_line(row: Row) -> str:
    return (
        f"  {row.case:<44} {row.issue:>18} {_seconds(row.vibcalc_cpu_s):>8} {row.peak_mb:>6.0f}"
        f" {_peer(row):>8} {_ratio(row):>9}  {row.target:<22} {row.met}" + (f"  ({row.note})" if row.note else "")
    )


def text_header(options: argparse.Namespace, load: float) -> str:
    return (
        f"# CPU time [s] of whole processes, median of {options.repeat}; load {load:.1f} on {os.cpu_count()} cores\n"
        f"# {'case':<44} {'issue':>18} {'vibcalc':>8} {'MB':>6} {'peer':>8} {'ratio':>9}  {'target':<22} met"
    )


def markdown(rows: list[Row], options: argparse.Namespace, load: float) -> str:
    lines = [
        f"CPU time of whole processes [s], median of {options.repeat}, load {load:.1f} on {os.cpu_count()} cores "
        f"(`bench/issue_table.py`, {time.strftime('%Y-%m-%d')}):",
        "",
        "| case | issue 13 (before) [s] | vibcalc [CPU s] | peak MB | peer [CPU s] | ratio | target | met |",
        "|---|---:|---:|---:|---:|---:|---|:-:|",
    ]
    for row in rows:
        lines.append(
            f"| {row.case}{f' ({row.note})' if row.note else ''} | {row.issue} | {_seconds(row.vibcalc_cpu_s)} "
            f"| {row.peak_mb:.0f} | {_peer(row)} | {_ratio(row)} | {row.target} | {row.met} |"
        )
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--only", choices=GROUPS, default=None)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--timeout", type=float, default=300.0)
    parser.add_argument("--no-peer", action="store_true")
    shape = parser.add_mutually_exclusive_group()
    shape.add_argument(
        "--markdown", action="store_true", help="print a Markdown table at the end (docs/performance.md)"
    )
    shape.add_argument("--json", action="store_true", help="print one JSON object at the end, nothing before it")
    options = parser.parse_args()
    load = os.getloadavg()[0]
    if not options.json:
        print(text_header(options, load), flush=True)
    rows = run_rows(options, lambda row: None if options.json else print(text_line(row), flush=True))
    if options.markdown:
        print()
        print(markdown(rows, options, load), end="")
    if options.json:
        run = {"repeat": options.repeat, "load": round(load, 2), "cores": os.cpu_count(), "date": time.strftime("%F")}
        print(json.dumps({"run": run, "rows": [asdict(row) for row in rows]}, ensure_ascii=False, indent=1))


if __name__ == "__main__":
    main()
