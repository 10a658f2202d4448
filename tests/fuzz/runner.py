"""Run vibcalc's commands on a problem text in a forked, time-limited child.

A hang or a crash of the interpreter in the child cannot block or kill the
test session: the parent waits on a pipe with a wall-clock limit and kills the
child when it passes. Each command's CPU time is measured in the child, so
the 2 s property does not depend on how loaded the machine is.

Only public entry points are used (the same calls as the CLI commands' computes make):
``lang.build.load``, ``report.check/frequencies/mode_shapes/derivation``,
``verify.verification`` (each with a ``deadline.Deadline``) and ``render.render``. This module is the one place
to adapt if those names change.
"""

from __future__ import annotations

import json
import os
import select
import signal
import time
from dataclasses import dataclass

COMMANDS = ("check", "freq", "modes", "derive", "verify")
CPU_LIMIT = 2.0  # seconds of CPU per command (the bound)
CPU_HANG = 20.0  # seconds of CPU for one command, then the child is stopped (SIGXCPU) and it is a hang
WALL_LIMIT = 300.0  # seconds of wall clock for one command: a backstop (a shared machine may throttle us)
MEMORY_LIMIT = 2 * 1024**3  # bytes of address space for the child
# Each command runs with a deadline of this many seconds of CPU (the core's Deadline on the process clock,
# so that a loaded machine does not turn answers into deadline errors): under CPU_LIMIT, leaving time to
# stop cleanly. The property is "a result or a clean error within 2 s", a deadline error included.
RUN_SECONDS = 1.5


def answer_json(command: str, problem, deadline) -> str:
    """The JSON ``vibcalc COMMAND FILE --json`` prints for a loaded problem, under ``deadline`` (one of
    COMMANDS); the runner's child and the long run (:func:`fuzz.bulk.compute`) share it."""
    from vibcalc import answers as core
    from vibcalc.render import RenderOptions, render

    if command == "check":
        rep = core.check(problem, deadline=deadline)
    elif command == "freq":
        rep = core.frequencies(problem, deadline=deadline)
    elif command == "modes":
        rep = core.mode_shapes(problem, deadline=deadline)
    elif command == "derive":
        rep = core.derivation(problem, deadline=deadline)
    elif command == "verify":
        rep = core.verification(problem, deadline=deadline)
    else:
        raise AssertionError(command)
    return render(rep, "json", RenderOptions(unit="rad/s", quiet=False, color=False, width=100))


def _compute(command: str, text: str, seconds: float = RUN_SECONDS):
    """What ``vibcalc COMMAND FILE --json`` computes, in-process, under ``seconds`` of CPU."""
    from vibcalc.lang.build import load
    from vibcalc.runtime.deadline import Deadline

    problem = load(text, "fuzz.txt", {}, {})
    return answer_json(command, problem, Deadline(seconds, clock=time.process_time))


@dataclass
class Outcome:
    command: str
    kind: str  # "ok", "clean" (a VibcalcError), "internal", "hang", "died"
    cpu: float = 0.0
    type: str = ""
    message: str = ""
    where: str = ""  # the innermost vibcalc frame of an internal error
    json: dict | None = None

    @property
    def slow(self) -> bool:
        return self.cpu > CPU_LIMIT

    def klass(self) -> str:
        """A crash class: the exception and the innermost vibcalc function it came from."""
        if self.kind in ("hang", "died"):
            return f"{self.kind}: {self.command}"
        return f"{self.kind}: {self.type} @ {self.where}"


def _child(text: str, commands, fd: int, cpu_hang: float, seconds: float = RUN_SECONDS) -> None:
    import resource
    import sys
    import traceback
    import warnings

    from vibcalc.errors import VibcalcError

    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    os.dup2(devnull, 2)
    warnings.simplefilter("ignore")
    sys.setrecursionlimit(max(sys.getrecursionlimit(), 1000))
    try:
        resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))
    except (ValueError, OSError):
        pass

    def send(obj):
        os.write(fd, (json.dumps(obj) + "\n").encode())

    _, hard = resource.getrlimit(resource.RLIMIT_CPU)
    for command in commands:
        send({"start": command})
        start = time.process_time()
        limit = int(start + cpu_hang) + 1
        try:
            resource.setrlimit(
                resource.RLIMIT_CPU, (limit if hard == resource.RLIM_INFINITY else min(limit, hard), hard)
            )
        except (ValueError, OSError):
            pass
        out = {"command": command}
        try:
            rendered = _compute(command, text, seconds)
            out["kind"] = "ok"
            if command == "freq":
                out["json"] = json.loads(rendered)
        except VibcalcError as exc:
            out["kind"] = "clean"
            out["type"] = type(exc).__name__
            out["message"] = exc.message
        except BaseException as exc:  # noqa: BLE001 - the point is to catch everything
            out["kind"] = "internal"
            out["type"] = type(exc).__name__
            out["message"] = str(exc)[:300]
            frames = [
                f
                for f in traceback.extract_tb(exc.__traceback__)
                if "vibcalc" in f.filename and "tests" not in f.filename
            ]
            if frames:
                f = frames[-1]
                out["where"] = f"{os.path.basename(f.filename)}:{f.name}"
        out["cpu"] = time.process_time() - start
        send(out)
    os.close(fd)


WARM_UP = "coordinates: x\nparameters: m = 1, k = 4\nmass m at x\nspring k stretch x\n"
_warm = False


def warm_up() -> None:
    """Import and exercise every stage once in this process, so that each child
    (a fork) starts warm and its CPU time is the input's, not Python's imports."""
    global _warm
    if not _warm:
        for command in COMMANDS:
            _compute(command, WARM_UP)
        _warm = True


def run(
    text: str,
    commands=COMMANDS,
    wall_limit: float = WALL_LIMIT,
    cpu_hang: float | None = None,
    seconds: float = RUN_SECONDS,
) -> list[Outcome]:
    """Every command's outcome on ``text``, each under a deadline of ``seconds`` of CPU (the fuzz
    property's RUN_SECONDS; a regression test of an answer may give it more, so that a loaded machine's
    slower CPU seconds do not turn the answer it checks into a deadline error); a command that passes
    ``cpu_hang`` seconds of CPU (default CPU_HANG) or ``wall_limit`` seconds is stopped and reported as
    a hang."""
    cpu_hang = CPU_HANG if cpu_hang is None else cpu_hang
    warm_up()
    read_fd, write_fd = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child
        os.close(read_fd)
        try:
            _child(text, commands, write_fd, cpu_hang, seconds)
        finally:
            os._exit(0)
    os.close(write_fd)
    outcomes: list[Outcome] = []
    running = None
    buffer = b""
    deadline = time.monotonic() + wall_limit
    started = time.process_time()
    timed_out = False
    while True:
        left = deadline - time.monotonic()
        if left <= 0:
            timed_out = True
            break
        ready, _, _ = select.select([read_fd], [], [], left)
        if not ready:
            continue
        chunk = os.read(read_fd, 1 << 20)
        if not chunk:
            break
        buffer += chunk
        while b"\n" in buffer:
            line, buffer = buffer.split(b"\n", 1)
            msg = json.loads(line)
            if "start" in msg:
                running = msg["start"]
                started = time.monotonic()
                deadline = started + wall_limit
            else:
                running = None
                outcomes.append(
                    Outcome(
                        msg["command"],
                        msg["kind"],
                        msg.get("cpu", 0.0),
                        msg.get("type", ""),
                        msg.get("message", ""),
                        msg.get("where", ""),
                        msg.get("json"),
                    )
                )
    if timed_out:
        os.kill(pid, signal.SIGKILL)
    os.close(read_fd)
    _, status = os.waitpid(pid, 0)
    if running is not None:
        if timed_out:
            outcomes.append(
                Outcome(running, "hang", time.monotonic() - started, "Timeout", f"no answer within {wall_limit:g} s")
            )
        else:
            sig = os.WTERMSIG(status) if os.WIFSIGNALED(status) else 0
            if sig == signal.SIGXCPU:
                outcomes.append(Outcome(running, "hang", cpu_hang, "CPU limit", f"over {cpu_hang:g} s of CPU"))
            else:
                outcomes.append(Outcome(running, "died", 0.0, f"signal {sig}", "the child process died"))
    return outcomes
