"""Generated benchmark problems: an N-link pendulum and an N-mass chain."""


def pendulum(n: int) -> str:
    names = [f"theta{i + 1}" for i in range(n)]
    lines = [f"title: {n}-link pendulum", f"coordinates: {', '.join(names)}", "parameters: m = 1, l = 1, g = 9.81"]
    previous = "O"
    for i, name in enumerate(names, start=1):
        lines.append(f"point P{i} = {previous} + (l*sin({name}), -l*cos({name}))")
        lines.append(f"mass m at P{i}")
        previous = f"P{i}"
    lines.append("gravity g")
    return "\n".join(lines) + "\n"


def chain(n: int) -> str:
    names = [f"x{i + 1}" for i in range(n)]
    lines = [f"title: {n}-mass chain", f"coordinates: {', '.join(names)}", "parameters: m = 1, k = 100"]
    lines += [f"mass m at {x}" for x in names]
    lines.append(f"spring k stretch {names[0]}")
    lines += [f"spring k stretch {names[i]} - {names[i - 1]}" for i in range(1, n)]
    lines.append(f"spring k stretch -{names[-1]}")
    return "\n".join(lines) + "\n"
