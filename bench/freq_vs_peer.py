"""Time `vibcalc freq` (whole process) against sympy.physics.mechanics doing the
same job, on an N-link pendulum and an N-mass spring chain.

    uv run python bench/freq_vs_peer.py              # N = 1, 2, 5, 10, 20, 40 (chain also 100)
    uv run python bench/freq_vs_peer.py --n 1-40     # every N from 1 to 40
    uv run python bench/freq_vs_peer.py --timeout 60 --system pendulum

The peer is what a user of sympy.physics.mechanics writes: LagrangesMethod
on the same points and masses, linearize about the equilibrium (handed to it:
it does not find it), then the eigenvalues of the numeric state matrix. Both
run as fresh processes with Python's bytecode cache enabled, after one warm-up
run each, and both answers are compared. A run past the timeout is reported
as not finished.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from problems import chain, pendulum  # noqa: E402

PEER = r"""
import sys
import numpy as np
import sympy as sp
import sympy.physics.mechanics as me

system, n = sys.argv[1], int(sys.argv[2])
N = me.ReferenceFrame("N")
O = me.Point("O")
O.set_vel(N, 0)
if system == "pendulum":
    q = me.dynamicsymbols(f"theta1:{n + 1}")
    m, l, g = 1.0, 1.0, 9.81
    particles, previous = [], O
    for i, qi in enumerate(q):
        P = previous.locatenew(f"P{i}", l * sp.sin(qi) * N.x - l * sp.cos(qi) * N.y)
        P.set_vel(N, P.pos_from(O).dt(N))
        particle = me.Particle(f"p{i}", P, m)
        particle.potential_energy = m * g * P.pos_from(O).dot(N.y)
        particles.append(particle)
        previous = P
else:
    q = me.dynamicsymbols(f"x1:{n + 1}")
    m, k = 1.0, 100.0
    particles = []
    for i, qi in enumerate(q):
        P = O.locatenew(f"P{i}", qi * N.x)
        P.set_vel(N, P.pos_from(O).dt(N))
        particle = me.Particle(f"p{i}", P, m)
        stretch = qi - (q[i - 1] if i else 0)
        particle.potential_energy = k * stretch**2 / 2 + (k * qi**2 / 2 if i == n - 1 else 0)
        particles.append(particle)
qd = [qi.diff(me.dynamicsymbols._t) for qi in q]
L = me.Lagrangian(N, *particles)
method = me.LagrangesMethod(L, q)
method.form_lagranges_equations()
op = {**{qi: 0 for qi in q}, **{v: 0 for v in qd}}
A, _, _ = method.linearize(q_ind=q, qd_ind=qd, A_and_B=True, op_point=op)
A = np.array(A.subs(op).evalf(), dtype=float)
s = np.linalg.eigvals(A)
omega = np.sort(np.abs(s.imag[s.imag > 1e-9]))
print("\n".join(repr(float(w)) for w in omega))
"""


def run(args, timeout):
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    start = time.perf_counter()
    try:
        done = subprocess.run(args, capture_output=True, text=True, timeout=timeout, env=env)
    except subprocess.TimeoutExpired:
        return None, None
    elapsed = time.perf_counter() - start
    if done.returncode != 0:
        raise RuntimeError(f"{args}: {done.stderr[-500:]}")
    return elapsed, [float(x) for x in done.stdout.split()]


def parse_ns(text: str) -> list[int]:
    out = []
    for part in text.split(","):
        if "-" in part:
            a, b = part.split("-")
            out += list(range(int(a), int(b) + 1))
        else:
            out.append(int(part))
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--n", default=None, help="sizes, e.g. 1,2,5,10 or 1-40")
    parser.add_argument("--system", choices=["pendulum", "chain", "both"], default="both")
    parser.add_argument("--timeout", type=float, default=120.0, help="seconds per run")
    parser.add_argument("--no-peer", action="store_true", help="time vibcalc only")
    options = parser.parse_args()

    systems = ["pendulum", "chain"] if options.system == "both" else [options.system]
    folder = Path(tempfile.mkdtemp(prefix="vibcalc-bench-"))
    peer_script = folder / "peer.py"
    peer_script.write_text(PEER, encoding="utf-8")
    vibcalc = [sys.executable, "-m", "vibcalc", "freq", "-q"]

    print(f"# vibcalc freq (whole process) vs sympy.physics.mechanics; timeout {options.timeout:g} s")
    print(f"# {'system':<9} {'N':>4} {'vibcalc [s]':>12} {'peer [s]':>10} {'ratio':>8}  answers")
    for system in systems:
        default = "1,2,5,10,20,40" + (",100" if system == "chain" else "")
        sizes = parse_ns(options.n or default)
        make = pendulum if system == "pendulum" else chain
        warm = folder / f"{system}-warm.txt"
        warm.write_text(make(2), encoding="utf-8")
        run(vibcalc + [str(warm)], options.timeout)  # fill the bytecode and grammar caches
        if not options.no_peer:
            run([sys.executable, str(peer_script), system, "2"], options.timeout)
        peer_gave_up = False
        for n in sizes:
            path = folder / f"{system}-{n}.txt"
            path.write_text(make(n), encoding="utf-8")
            ours, ours_omega = run(vibcalc + [str(path)], options.timeout)
            theirs = their_omega = None
            if options.no_peer:
                peer_text = "-"
            elif peer_gave_up:
                peer_text = "(larger)"  # a smaller N already ran out of time
            else:
                theirs, their_omega = run([sys.executable, str(peer_script), system, str(n)], options.timeout)
                peer_gave_up = theirs is None
                peer_text = "timeout" if theirs is None else f"{theirs:.2f}"
            if ours and theirs:
                ratio = f"{theirs / ours:.0f}x"
            elif ours and peer_text in ("timeout", "(larger)"):
                ratio = f">{options.timeout / ours:.0f}x"
            else:
                ratio = "-"
            agree = "-"
            if ours_omega and their_omega:
                worst = max(abs(a - b) / b for a, b in zip(sorted(ours_omega), their_omega))
                same = len(ours_omega) == len(their_omega) and worst < 1e-6
                agree = "agree" if same else f"DIFFER ({worst:.1e})"
            ours_text = "timeout" if ours is None else f"{ours:.2f}"
            print(f"  {system:<9} {n:>4} {ours_text:>12} {peer_text:>10} {ratio:>8}  {agree}", flush=True)


if __name__ == "__main__":
    main()
