"""Check that a change leaves the answers alone: every bundled problem's `freq --json`, before and after.

    uv run python bench/compare_answers.py --save /tmp/before    # on the old code
    uv run python bench/compare_answers.py --against /tmp/before # on the new code: exit 1 on any difference
    uv run python bench/compare_answers.py --command derive --save /tmp/derive-before   # the equations of motion


Frequencies (ω, and the damping ratio and growth rate where given) must agree to 1e-10 relative, the
closed forms, the equilibria's expressions, the stability and the matrices' expressions exactly. Each
problem runs in its own `vibcalc freq --json` process; a file whose run fails is compared by its exit
code and first line of stderr. With ``--command derive`` the equations of motion are compared: the same
text, or else (reported as "rewritten") equal as expressions, which this script checks with sympy.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
RELATIVE = 1e-10


def answers(path: Path, command: str = "freq") -> dict:
    """The run's answer for one problem file, as comparable JSON."""
    done = subprocess.run(
        [sys.executable, "-m", "vibcalc", command, "--json", str(path)], capture_output=True, text=True, cwd=ROOT
    )
    if done.returncode != 0:
        first = done.stderr.strip().splitlines()[:1]
        return {"exit": done.returncode, "stderr": first}
    data = json.loads(done.stdout)
    return {"exit": 0, "json": data}


def numbers_differ(a: object, b: object) -> bool:
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return abs(a - b) > RELATIVE * max(abs(a), abs(b), 1e-300)
    return a != b


def compare(before: dict, after: dict) -> list[str]:
    """What differs between two runs of one problem."""
    if before["exit"] != after["exit"] or before.get("stderr") != after.get("stderr"):
        return [f"exit/stderr {before.get('exit')} {before.get('stderr')} -> {after.get('exit')} {after.get('stderr')}"]
    if before["exit"] != 0:
        return []
    old, new = before["json"], after["json"]
    if old.get("command") == "derive":
        return compare_equations(old["equations"], new["equations"])
    problems = []
    old_modes, new_modes = old.get("modes") or [], new.get("modes") or []
    if len(old_modes) != len(new_modes):
        return [f"{len(old_modes)} modes -> {len(new_modes)}"]
    for m_old, m_new in zip(old_modes, new_modes):
        for key in ("omega_rad_s", "zeta", "growth_rate_per_s", "omega_d_rad_s"):
            if numbers_differ(m_old.get(key), m_new.get(key)):
                problems.append(f"mode {m_old['index']} {key}: {m_old.get(key)!r} -> {m_new.get(key)!r}")
        for key in ("kind", "closed_form", "omega_squared", "zeta_closed_form"):
            if m_old.get(key) != m_new.get(key):
                problems.append(f"mode {m_old['index']} {key}: {m_old.get(key)} -> {m_new.get(key)}")
    for key in ("equilibrium", "equilibria", "dof", "generalized_coordinates", "static_deflections", "floquet"):
        if json.dumps(old.get(key), sort_keys=True) != json.dumps(new.get(key), sort_keys=True):
            problems.append(f"{key} differs")
    for name, matrix in (old.get("matrices") or {}).items():
        if name == "coordinates":
            continue
        other = (new.get("matrices") or {}).get(name) or {}
        if matrix.get("expr") != other.get("expr"):
            problems.append(f"{name} matrix expression differs")
    return problems


def compare_equations(old: list[dict], new: list[dict]) -> list[str]:
    """Equations of motion: the same text, or equal as expressions (then one line saying "rewritten")."""
    if len(old) != len(new):
        return [f"{len(old)} equations -> {len(new)}"]
    problems = []
    for i, (a, b) in enumerate(zip(old, new)):
        if a["expr"] == b["expr"]:
            continue
        import sympy as sp  # only here: the bench's own JSON, never a problem file's text

        first, second = (sp.sympify(e["expr"]) for e in (a, b))
        difference = (first.lhs - first.rhs) - (second.lhs - second.rhs)
        if sp.simplify(sp.expand_trig(difference)) == 0:
            problems.append(f"rewritten equation {i + 1} (equal): {b['expr'][:200]}")
        else:
            problems.append(f"equation {i + 1}: {a['expr'][:200]} -> {b['expr'][:200]}")
    return problems


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--save", type=Path, help="write the answers to this folder")
    group.add_argument("--against", type=Path, help="compare with the answers saved in this folder")
    parser.add_argument("--command", choices=["freq", "derive"], default="freq")
    parser.add_argument("names", nargs="*", help="only these problems (file stems), e.g. pulley")
    options = parser.parse_args()
    files = sorted((ROOT / "problems").glob("*.txt"))
    if options.names:
        files = [f for f in files if f.stem in options.names]
    failed = 0
    for path in files:
        result = answers(path, options.command)
        if options.save:
            options.save.mkdir(parents=True, exist_ok=True)
            (options.save / f"{path.stem}.json").write_text(json.dumps(result, sort_keys=True), encoding="utf-8")
            print(f"saved   {path.name}")
            continue
        saved = options.against / f"{path.stem}.json"
        if not saved.exists():
            print(f"new     {path.name} (no saved answer)")
            continue
        differences = compare(json.loads(saved.read_text(encoding="utf-8")), result)
        rewritten = bool(differences) and all(d.startswith("rewritten") for d in differences)
        failed += bool(differences) and not rewritten
        print(f"{'rewrite' if rewritten else 'DIFFER' if differences else 'same':<7} {path.name}")
        for line in differences:
            print(f"          {line}")
    if options.against:
        what = "equations equal" if options.command == "derive" else f"frequencies to {RELATIVE:g} relative"
        print(f"# {len(files) - failed} of {len(files)} problems unchanged ({what})")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
