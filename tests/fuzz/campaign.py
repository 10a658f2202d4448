"""A fuzzing campaign outside pytest: generate until a time limit, collect every
distinct crash class with its shortest input, then shrink each with hypothesis.

    uv run python tests/fuzz/campaign.py --minutes 30 --out /tmp/fuzz-findings.jsonl

Each line of the output (and, once shrunk, of OUT.shrunk) is one class: {"class", "command", "type", "message",
"count", "text", "minimal"}. tests/fuzz/FINDINGS.md is written from it by hand.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from hypothesis import HealthCheck, Phase, find, given, settings  # noqa: E402

from fuzz import runner  # noqa: E402
from fuzz.strategies import problems  # noqa: E402


class _Stop(Exception):
    pass


def bad(outcome) -> bool:
    return outcome.kind in ("internal", "hang", "died") or outcome.slow


def label(outcome) -> str:
    return outcome.klass() if outcome.kind != "ok" and outcome.kind != "clean" else f"slow: {outcome.command}"


def collect(minutes: float):
    classes: dict[str, dict] = {}
    counts = {"inputs": 0, "runs": 0}
    stop_at = time.monotonic() + minutes * 60

    @settings(
        max_examples=10**9,
        deadline=None,
        database=None,
        phases=[Phase.generate],
        suppress_health_check=list(HealthCheck),
    )
    @given(problems())
    def generate(g):
        if time.monotonic() > stop_at:
            raise _Stop
        counts["inputs"] += 1
        for o in runner.run(g.text):
            counts["runs"] += 1
            if not bad(o):
                continue
            key = label(o)
            entry = classes.setdefault(
                key,
                {"class": key, "command": o.command, "type": o.type, "message": o.message, "count": 0, "text": g.text},
            )
            entry["count"] += 1
            if len(g.text) < len(entry["text"]):
                entry.update(text=g.text, command=o.command, message=o.message)

    try:
        generate()
    except _Stop:
        pass
    return classes, counts


def shrink(entry, seconds: float):
    """The smallest generated problem hypothesis finds in the same class."""
    key = entry["class"]
    command = entry["command"]
    stop_at = time.monotonic() + seconds

    def same(g):
        if time.monotonic() > stop_at:
            return False
        return any(bad(o) and label(o) == key for o in runner.run(g.text, (command,)))

    try:
        g = find(
            problems(),
            same,
            settings=settings(max_examples=400, deadline=None, database=None, suppress_health_check=list(HealthCheck)),
        )
        return g.text
    except Exception:  # noqa: BLE001 - not found again in time: keep the shortest seen
        return None


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--minutes", type=float, default=10)
    parser.add_argument("--shrink-seconds", type=float, default=120)
    parser.add_argument("--out", default="fuzz-findings.jsonl")
    args = parser.parse_args()
    t0 = time.monotonic()
    classes, counts = collect(args.minutes)
    print(
        f"{counts['inputs']} inputs, {counts['runs']} command runs, {len(classes)} classes "
        f"in {time.monotonic() - t0:.0f} s",
        flush=True,
    )
    with open(args.out, "w") as out:
        for entry in sorted(classes.values(), key=lambda e: -e["count"]):
            out.write(json.dumps(entry) + "\n")
            out.flush()
    if args.shrink_seconds > 0:  # the unshrunk list stays in --out; the shrunk one goes next to it
        with open(args.out + ".shrunk", "w") as out:
            for entry in sorted(classes.values(), key=lambda e: -e["count"]):
                entry["minimal"] = shrink(entry, args.shrink_seconds)
                print(entry["class"], "->", repr(entry["minimal"]), flush=True)
                out.write(json.dumps(entry) + "\n")
                out.flush()


if __name__ == "__main__":
    main()
