"""The long fuzz run: many generated inputs, in-process, in worker processes.

The forked child per input of :mod:`fuzz.runner` costs a fork, a pipe and a
cold cache per input; here each worker process is warmed once (imports,
sympy's caches) and runs its inputs one after another, with

* the run's :class:`~vibcalc.runtime.deadline.Deadline` for every command, as the
  CLI's: ``RUN_SECONDS`` of CPU (a short ``--timeout``; the symbolic
  steps are bounded by the default :class:`~vibcalc.runtime.deadline.Limits`,
  which measure the input, not time), so an input ends with a result or a
  clean E301 deadline error well inside the 2 s bound;
* a CPU watchdog (``SIGPROF`` after ``HANG_SECONDS`` of CPU) that stops a
  command the deadline did not stop, reported as a hang;
* an address-space limit per worker, so a runaway is a ``MemoryError``
  (counted as an internal error), not the OOM killer.

Inputs are numbered. Input ``i`` is the ``i % BLOCK``-th example hypothesis
generates under ``@seed(i // BLOCK)`` (no database, generate phase only), so
a run is deterministic for one hypothesis version and can be split into
chunks (``start``, ``count``) run at different times. Every input goes
through ``check``; a deterministic share goes further (see :func:`commands_for`):
one block in ``ORACLE_EVERY`` is drawn from the oracle space (every value
given, T and V known) and each of its inputs goes through ``freq`` with the
independent check of :mod:`fuzz.oracle`; of the other inputs, one in
``FREQ_EVERY`` goes through ``freq``, one in ``MODES_EVERY`` through
``modes``, one in ``DERIVE_EVERY`` through ``derive`` and one in
``VERIFY_EVERY`` through ``verify`` (the slowest).

    uv run python tests/fuzz/bulk.py --start 0 --count 100000 --workers 2 --log fuzz-run.jsonl
"""

from __future__ import annotations

import argparse
import gc
import hashlib
import json
import os
import signal
import sys
import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

BLOCK = 200  # inputs per hypothesis seed
# The shares below fit 100,000 inputs into about an hour of the shared machine (load 8-10 on 2 cores, six
# workers): generation and check cost ~8 ms of CPU an input, freq ~80 ms, an oracle input ~160 ms, verify
# ~150 ms (tests/fuzz/README.md has the measurements).
ORACLE_EVERY = 100  # one block in this many is drawn from the oracle space
FREQ_EVERY = 25
MODES_EVERY = 100
DERIVE_EVERY = 100
VERIFY_EVERY = 100
RUN_SECONDS = 1.0  # the run's deadline, seconds of CPU
CPU_LIMIT = 2.0  # the bound, seconds of CPU per command
HANG_SECONDS = 20.0  # a command still running after this much CPU is stopped: a hang
MEMORY_LIMIT = 3 * 1024**3  # bytes of address space per worker
COMMANDS = ("check", "freq", "modes", "derive", "verify")


def commands_for(index: int) -> tuple[str, ...]:
    """The commands input ``index`` goes through (check always)."""
    if is_oracle_block(index // BLOCK):
        return ("check", "freq")
    from fuzz import hostile

    if hostile.family_of(index) is not None:  # one hostile input of each family in 5 goes through freq too
        turn = index // (hostile.HOSTILE_EVERY * len(hostile.FAMILIES))
        extra = {0: ("freq",), 1: ("derive",) if turn % 10 == 1 else (), 2: ("verify",) if turn % 10 == 2 else ()}
        return ("check", *extra.get(turn % 5, ()))
    out = ["check"]
    for command, every in (("freq", FREQ_EVERY), ("derive", DERIVE_EVERY)):
        if index % every == 0:
            out.append(command)
    if index % MODES_EVERY == 1:  # offsets: not always the same inputs as freq and derive
        out.append("modes")
    if index % VERIFY_EVERY == 2:
        out.append("verify")
    return tuple(out)


def is_oracle_block(block: int) -> bool:
    return block % ORACLE_EVERY == ORACLE_EVERY - 1


def generate(block: int) -> list:
    """The ``BLOCK`` generated problems of one block, deterministically."""
    from hypothesis import HealthCheck, Phase, given, seed, settings

    from fuzz.strategies import problems

    out: list = []

    @seed(block)
    @settings(
        max_examples=BLOCK,
        deadline=None,
        database=None,
        phases=[Phase.generate],
        suppress_health_check=list(HealthCheck),
    )
    @given(problems(oracle=is_oracle_block(block)))
    def collect(g):
        if len(out) < BLOCK:
            out.append(g)

    collect()
    # hypothesis leaves a gc callback behind; a deadline alarm landing in it is only printed and dropped
    gc.callbacks[:] = [c for c in gc.callbacks if not getattr(c, "__module__", "").startswith("hypothesis")]
    return out


class Hang(BaseException):
    """The CPU watchdog fired: a command ran past HANG_SECONDS of CPU."""


def _on_sigprof(signum, frame):
    raise Hang


def compute(command: str, text: str | bytes) -> str:
    """What ``vibcalc COMMAND FILE --json --timeout`` computes, in-process, with the short deadline: the
    bytes read as a file is (``lang.reading.read_bounded``), then parse, answer and rendering, all of them
    under the one deadline, as the CLI runs a file."""
    import io

    from fuzz.runner import answer_json
    from vibcalc.answers.running import in_time
    from vibcalc.lang.build import load
    from vibcalc.lang.reading import read_bounded
    from vibcalc.runtime.deadline import Deadline

    data = text if isinstance(text, bytes) else text.encode("utf-8", "surrogatepass")
    deadline = Deadline(RUN_SECONDS)  # seconds of CPU, as --timeout

    def work() -> str:
        problem = load(read_bounded(io.BytesIO(data), "fuzz.txt"), "fuzz.txt", {}, {})
        return answer_json(command, problem, deadline)

    return in_time(deadline, work)


@dataclass
class Tally:
    """What a chunk of the run found."""

    inputs: int = 0
    texts: set = field(default_factory=set)
    runs: Counter = field(default_factory=Counter)  # command -> runs
    ok: Counter = field(default_factory=Counter)  # command -> results
    clean: Counter = field(default_factory=Counter)  # "command code" -> clean errors
    deadline: Counter = field(default_factory=Counter)  # command -> clean E301 errors
    cpu: Counter = field(default_factory=Counter)  # command -> seconds of CPU
    slowest: dict = field(default_factory=dict)  # command -> seconds of CPU of its slowest run
    compared: int = 0  # freq answers checked by the oracle
    families: Counter = field(default_factory=Counter)  # hostile family -> inputs
    renamed_compared: int = 0  # freq answers of a renamed input compared with the original's
    refused: int = 0  # inputs with a look-alike digit, refused as they must be
    writes: Counter = field(default_factory=Counter)  # signals: "target outcome" -> interrupted writes
    failures: list = field(default_factory=list)  # {"index", "command", "kind", "type", "message", "text"}

    def add(self, other: Tally) -> None:
        self.inputs += other.inputs
        self.texts |= other.texts
        for mine, theirs in (
            (self.runs, other.runs),
            (self.ok, other.ok),
            (self.clean, other.clean),
            (self.deadline, other.deadline),
            (self.cpu, other.cpu),
        ):
            mine.update(theirs)
        for command, seconds in other.slowest.items():
            self.slowest[command] = max(seconds, self.slowest.get(command, 0.0))
        self.compared += other.compared
        self.families.update(other.families)
        self.renamed_compared += other.renamed_compared
        self.refused += other.refused
        self.writes.update(other.writes)
        self.failures += other.failures

    def internal(self) -> int:
        return sum(1 for f in self.failures if f["kind"] == "internal")

    def summary(self) -> dict:
        kinds = Counter(f["kind"] for f in self.failures)
        return {
            "inputs": self.inputs,
            "distinct_inputs": len(self.texts),
            "runs": dict(self.runs),
            "results": dict(self.ok),
            "internal_errors": kinds.get("internal", 0),
            "hangs": kinds.get("hang", 0),
            "overruns": kinds.get("slow", 0),  # over CPU_LIMIT of CPU, a clean E301 or not
            "oracle_disagreements": kinds.get("oracle", 0),
            "oracle_compared": self.compared,
            "hostile_inputs": dict(self.families),
            "renamed_disagreements": kinds.get("renamed", 0),
            "renamed_compared": self.renamed_compared,
            "lookalike_digits_accepted": kinds.get("accepted", 0),
            "lookalike_digits_refused": self.refused,
            "interrupted_writes": dict(sorted(self.writes.items())),
            "broken_writes": kinds.get("write", 0),
            "deadline_errors": dict(self.deadline),
            "clean_errors_by_code": dict(sorted(self.clean.items())),
            "cpu_seconds": {k: round(v, 1) for k, v in self.cpu.items()},
            "slowest_cpu_seconds": {k: round(v, 2) for k, v in self.slowest.items()},
        }


def run_one(index: int, generated, tally: Tally) -> None:
    """Every command of ``commands_for(index)`` on one input, into ``tally`` (its hostile form, if it has one)."""
    import traceback

    from fuzz import hostile, oracle
    from vibcalc.errors import VibcalcError, codes

    tally.inputs += 1
    family = hostile.family_of(index)
    bad = hostile.hostile(index, generated.text) if family else None
    data: str | bytes = bad.data if bad is not None else generated.text
    raw = data if isinstance(data, bytes) else data.encode()
    tally.texts.add(hashlib.blake2b(raw, digest_size=8).hexdigest())
    if bad is not None:
        tally.families[family] += 1

    def fail(command, kind, type_, message):
        shown = raw[:4000].decode("utf-8", "backslashreplace")
        tally.failures.append(
            {
                "index": index,
                "command": command,
                "kind": kind,
                "type": type_,
                "message": message,
                "family": family,
                "what": bad.what if bad is not None else None,
                "text": shown,
            }
        )

    if bad is not None and bad.export is not None:
        tally.runs["export"] += 1
        start = time.process_time()
        outcome, problem = interrupted_write(bad.export, index)
        tally.writes[f"{bad.export['target']} {outcome}"] += 1
        tally.cpu["export"] += time.process_time() - start
        if problem is not None:
            fail("export", "write", "file", problem)
        return

    results: dict = {}
    for command in commands_for(index):
        tally.runs[command] += 1
        start = time.process_time()
        signal.setitimer(signal.ITIMER_PROF, HANG_SECONDS)
        rendered = None
        deadline_error = False
        try:
            try:
                rendered = compute(command, data)
            finally:
                signal.setitimer(signal.ITIMER_PROF, 0)
            tally.ok[command] += 1
        except VibcalcError as exc:
            deadline_error = exc.code == codes.OUT_OF_TIME
            tally.clean[f"{command} {exc.code}"] += 1
            if deadline_error:
                tally.deadline[command] += 1
        except Hang:
            fail(command, "hang", "Hang", f"over {HANG_SECONDS:g} s of CPU")
        except (KeyboardInterrupt, SystemExit):
            raise
        except BaseException as exc:  # noqa: BLE001 - the point is to catch everything else
            frames = [f for f in traceback.extract_tb(exc.__traceback__) if "vibcalc" in f.filename]
            where = f" at {os.path.basename(frames[-1].filename)}:{frames[-1].name}" if frames else ""
            fail(command, "internal", type(exc).__name__, f"{_said(exc)[:300]}{where}")
        cpu = time.process_time() - start
        tally.cpu[command] += cpu
        tally.slowest[command] = max(cpu, tally.slowest.get(command, 0.0))
        if cpu > CPU_LIMIT:  # the run's limit plus a second: a clean E301 after it is an overrun too
            fail(command, "slow", "CPU", f"{cpu:.2f} s of CPU" + (" (E301)" if deadline_error else ""))
        results[command] = rendered
        if command == "freq" and rendered is not None and generated.oracle and bad is None:
            tally.compared += 1
            problem = oracle.compare(generated, json.loads(rendered))
            if problem is not None:
                fail(command, "oracle", "disagreement", problem)
    if bad is not None and bad.expect_refusal:
        if results.get("check") is not None:
            fail("check", "accepted", "digit", f"{bad.what}: read as a number")
        else:
            tally.refused += 1
    if bad is not None and bad.renamed is not None and results.get("freq") is not None:
        try:
            original = compute("freq", bad.renamed)
        except BaseException:  # noqa: BLE001 - the original's own failures are the plain inputs' business
            original = None
        if original is not None:
            tally.renamed_compared += 1
            problem = same_frequencies(json.loads(original), json.loads(results["freq"]))
            if problem is not None:
                fail("freq", "renamed", "disagreement", f"{bad.what}: {problem}")


def _said(exc: BaseException) -> str:
    """``str(exc)``, which can itself fail (sympy's message of an undecidable Relational prints a Float)."""
    try:
        return str(exc)
    except Exception as inner:  # noqa: BLE001 - the message of a message's failure
        return f"<its message failed: {type(inner).__name__}>"


def same_frequencies(before: dict, after: dict) -> str | None:
    """None when two freq answers have the same modes (kind and ω, to 1e-9 relative), else what differs."""

    def modes(answer: dict) -> list:
        return [(m.get("kind"), m.get("omega_rad_s")) for m in answer.get("modes") or []]

    a, b = modes(before), modes(after)
    if len(a) != len(b):
        return f"{len(a)} modes before the renaming, {len(b)} after"
    for (kind_a, w_a), (kind_b, w_b) in zip(a, b):
        if kind_a != kind_b:
            return f"a {kind_a} mode became {kind_b}"
        if (w_a is None) != (w_b is None) or (w_a is not None and abs(w_a - w_b) > 1e-9 * max(1.0, abs(w_a))):
            return f"omega {w_a} became {w_b}"
    return None


# ---- signals during writes (hostile family "signals") ------------------------------------------------

_SYSTEMS: dict = {}


def _system(masses: int):
    """The linear system of a chain of ``masses`` masses, once per process."""
    if masses not in _SYSTEMS:
        from vibcalc.answers import frequencies
        from vibcalc.lang.build import load

        text = (
            f"title: chain\nparameters: N = {masses}, m = 1, k = 100\ncoordinates: x[1..N]\n"
            "for i in 1..N: mass m at x[i]\nspring k stretch x[1]\nfor i in 1..N-1: spring k stretch x[i+1] - x[i]\n"
        )
        _SYSTEMS[masses] = frequencies(load(text, "chain.txt"), export=True).linear_system
    return _SYSTEMS[masses]


def _same_export(path: str, reference: str, suffix: str) -> bool:
    with open(path, "rb") as a, open(reference, "rb") as b:
        if a.read() == b.read():
            return True
    if suffix != ".mat":  # a .mat file's header holds the time it was written
        return False
    import numpy as np
    from scipy.io import loadmat

    try:
        got, want = loadmat(path), loadmat(reference)
    except Exception:  # noqa: BLE001 - a torn file does not load
        return False
    return all(np.array_equal(got[k], want[k]) for k in ("M", "K"))


def interrupted_write(spec: dict, index: int) -> tuple[str, str | None]:
    """An ``--export`` write of ``spec`` interrupted by its signal after its delay, in a forked child with
    the console script's handler: (what became of the target, the problem or None)."""
    import shutil
    import stat
    import tempfile

    from vibcalc.render.export import write_export

    system = _system(spec["masses"])
    suffix = spec["suffix"]
    work = tempfile.mkdtemp(prefix="vibcalc-fuzz-export-")
    try:
        reference = os.path.join(work, "reference" + suffix)
        write_export(system, reference, "chain", "")
        os.mkdir(os.path.join(work, "out"))
        target = os.path.join(work, "out", "system" + suffix)
        real = target
        kind = spec["target"]
        old = b"the old contents\n"
        if kind == "symlink":
            real = os.path.join(work, "out", "real" + suffix)
            os.symlink(real, target)
        mode = {"new": None, "old 0644": 0o644, "old 0600": 0o600, "read-only": 0o444, "symlink": 0o644}[kind]
        if mode is not None:
            with open(real, "wb") as handle:
                handle.write(old)
            os.chmod(real, mode)
        sig = getattr(signal, spec["signal"])
        ready_read, ready_write = os.pipe()
        pid = os.fork()
        if pid == 0:  # the child: the console script's handlers, then the write
            code = 0
            try:
                from vibcalc.__main__ import _interrupted

                devnull = os.open(os.devnull, os.O_WRONLY)
                os.dup2(devnull, 2)
                signal.signal(signal.SIGINT, _interrupted)
                signal.signal(signal.SIGTERM, _interrupted)
                os.write(ready_write, b"r")  # the delay counts from here: the handlers are in place
                try:
                    write_export(system, target, "chain", "")
                except Exception:  # noqa: BLE001 - a refusal (read-only): the parent checks the file
                    code = 3
            finally:
                os._exit(code)
        os.close(ready_write)
        os.read(ready_read, 1)
        os.close(ready_read)
        time.sleep(spec["delay"])
        try:
            os.kill(pid, sig)
        except ProcessLookupError:
            pass
        _, status = os.waitpid(pid, 0)
        ended = "interrupted" if os.WIFSIGNALED(status) or os.WEXITSTATUS(status) >= 128 else "finished"
        if os.WIFEXITED(status) and os.WEXITSTATUS(status) == 3:
            ended = "refused"
        left = [n for n in os.listdir(os.path.join(work, "out")) if n.startswith(".vibcalc-export-")]
        if left:
            return ended, f"temporary file left behind: {left}"
        if kind == "symlink" and not os.path.islink(target):
            return ended, "the symbolic link was replaced by a file"
        if not os.path.exists(real):
            return ended, None if mode is None else "the old target is gone"
        with open(real, "rb") as handle:
            now = handle.read()
        whole = now == old or _same_export(real, reference, suffix)
        if not whole:
            return ended, f"the target is neither its old self nor the whole export ({len(now)} bytes)"
        if kind == "read-only" and now != old:
            return ended, "a read-only target was replaced"
        have = stat.S_IMODE(os.stat(real).st_mode)
        if mode is not None and have != mode:
            return ended, f"the target's mode {have:o} is not its old {mode:o}"
        return ended + (" old" if now == old else " new"), None
    finally:
        shutil.rmtree(work, ignore_errors=True)


def run_block(block: int, start: int, stop: int) -> Tally:
    """Inputs ``[start, stop)`` of one block."""
    import warnings

    warnings.simplefilter("ignore")
    tally = Tally()
    for offset, generated in enumerate(generate(block)):
        index = block * BLOCK + offset
        if start <= index < stop:
            try:
                run_one(index, generated, tally)
            except (KeyboardInterrupt, SystemExit):
                raise
            except BaseException as exc:  # noqa: BLE001 - the harness's own failure is a failure, not the run's end
                tally.failures.append(
                    {"index": index, "command": "harness", "kind": "internal", "type": type(exc).__name__,
                     "message": _said(exc)[:300], "family": None, "what": None, "text": generated.text}
                )  # fmt: skip
    return tally


def _task(args) -> Tally:
    return run_block(*args)


WARM_UP = "coordinates: x\nparameters: m = 1, k = 4\nmass m at x\nspring k stretch x\ndamper 1 rate x'\n"


def _worker_init() -> None:
    import resource
    import warnings

    warnings.simplefilter("ignore")
    sys.setrecursionlimit(max(sys.getrecursionlimit(), 1000))
    signal.signal(signal.SIGPROF, _on_sigprof)
    try:
        resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, resource.getrlimit(resource.RLIMIT_AS)[1]))
    except (ValueError, OSError):
        pass


def warm_up() -> None:
    """Import and exercise every stage once, so that forked workers start warm."""
    import warnings

    from vibcalc.errors import VibcalcError

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for command in COMMANDS:
            try:
                compute(command, WARM_UP)
            except VibcalcError:  # the cold first run may pass the 1 s budget: warm all the same
                pass


def run(start: int, count: int, workers: int = 2, progress=None) -> Tally:
    """Inputs ``[start, start + count)``, in ``workers`` processes (in this one with 1)."""
    stop = start + count
    tasks = [(b, start, stop) for b in range(start // BLOCK, (stop + BLOCK - 1) // BLOCK)]
    total = Tally()
    warm_up()
    if workers <= 1:
        # in this process (a test's): the worker's limits for the run, then this process's own back, so
        # that nothing started later inherits them (Chromium cannot start under a 3 GiB address space)
        import resource
        import warnings

        limit = resource.getrlimit(resource.RLIMIT_AS)
        handler = signal.getsignal(signal.SIGPROF)
        recursion = sys.getrecursionlimit()
        try:
            with warnings.catch_warnings():
                _worker_init()
                for tally in map(_task, tasks):
                    total.add(tally)
                    if progress:
                        progress(total)
        finally:
            resource.setrlimit(resource.RLIMIT_AS, limit)
            signal.signal(signal.SIGPROF, handler)
            sys.setrecursionlimit(recursion)
        return total
    import multiprocessing

    context = multiprocessing.get_context("fork")
    with context.Pool(workers, initializer=_worker_init, maxtasksperchild=50) as pool:
        for tally in pool.imap_unordered(_task, tasks):
            total.add(tally)
            if progress:
                progress(total)
    return total


def main() -> None:
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--start", type=int, default=0)
    parser.add_argument("--count", type=int, default=100_000)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--log", default=None, help="append a progress line (JSON) per block, and the failures")
    args = parser.parse_args()
    t0 = time.monotonic()
    log = open(args.log, "a") if args.log else None  # noqa: SIM115 - closed below

    logged = 0

    def progress(total: Tally) -> None:
        nonlocal logged
        line = {"elapsed_s": round(time.monotonic() - t0), **total.summary(), "new_failures": total.failures[logged:]}
        logged = len(total.failures)
        if log:
            log.write(json.dumps(line) + "\n")
            log.flush()

    total = run(args.start, args.count, args.workers, progress)
    summary = {
        "start": args.start,
        "count": args.count,
        "elapsed_s": round(time.monotonic() - t0),
        **total.summary(),
        "failures": total.failures,
    }
    if log:
        log.write(json.dumps({"final": summary}) + "\n")
        log.close()
    print(json.dumps(summary, indent=1))


if __name__ == "__main__":
    main()
