"""Generated benchmark problems: an N-link pendulum and an N-mass chain."""


def coordinate_lines(names: list[str], per_line: int = 50) -> list[str]:
    """`coordinates:` lines of at most ``per_line`` names (a line holds 1000 characters)."""
    return [f"coordinates: {', '.join(names[i : i + per_line])}" for i in range(0, len(names), per_line)]


def pendulum(n: int) -> str:
    names = [f"theta{i + 1}" for i in range(n)]
    lines = [f"title: {n}-link pendulum", *coordinate_lines(names), "parameters: m = 1, l = 1, g = 9.81"]
    previous = "O"
    for i, name in enumerate(names, start=1):
        lines.append(f"point P{i} = {previous} + (l*sin({name}), -l*cos({name}))")
        lines.append(f"mass m at P{i}")
        previous = f"P{i}"
    lines.append("gravity g")
    return "\n".join(lines) + "\n"


def chain(n: int) -> str:
    names = [f"x{i + 1}" for i in range(n)]
    lines = [f"title: {n}-mass chain", *coordinate_lines(names), "parameters: m = 1, k = 100"]
    lines += [f"mass m at {x}" for x in names]
    lines.append(f"spring k stretch {names[0]}")
    lines += [f"spring k stretch {names[i]} - {names[i - 1]}" for i in range(1, n)]
    lines.append(f"spring k stretch -{names[-1]}")
    return "\n".join(lines) + "\n"
