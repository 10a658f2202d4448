"""``vibcalc freq`` and ``vibcalc modes``: one command shape, two answers."""

from __future__ import annotations

from functools import partial
from pathlib import Path
from typing import Annotated

import typer

from vibcalc.cli.command import OUTPUT, problem_command
from vibcalc.cli.options import ModesOpt
from vibcalc.cli.plotting import AnimateOpt, check_batch
from vibcalc.cli.running import Compute, Job, ProblemInput, picture

EXPORT_SUFFIXES = (".npz", ".mat", ".csv", ".json")  # render/export.py's (not imported: --help stays light)


def _export_path(value: str | None) -> str | None:
    if value is not None and Path(value).suffix.lower() not in EXPORT_SUFFIXES:
        raise typer.BadParameter(f"{value!r}: the file must end in " + ", ".join(EXPORT_SUFFIXES))
    return value


ExportOpt = Annotated[
    str | None,
    typer.Option(
        "--export",
        callback=_export_path,
        metavar="FILE",
        help="Also write M, C, G, K, the state matrix A (and B for a harmonic force), the coordinates and the "
        "equilibrium as numbers to FILE: .npz (numpy), .mat (MATLAB/Octave), .csv or .json. One problem file.",
        show_default=False,
    ),
]


ExpectOpt = Annotated[
    list[str] | None,
    typer.Option(
        "--expect",
        help="Check my answer: a natural frequency [rad/s] in the problem language, "
        "--expect 'sqrt(k/(m + I_c/a^2))' or --expect 14.14 (repeat once a mode, any order). "
        "Exit 0 if every answer is right, 1 if any is wrong or cannot be decided.",
        metavar="EXPR",
        show_default=False,
    ),
]
ExpectTOpt = Annotated[
    str | None,
    typer.Option(
        "--expect-T",
        help="Check my kinetic energy T (x' for a velocity); the verdict names the first step that differs.",
        metavar="EXPR",
        show_default=False,
    ),
]
ExpectVOpt = Annotated[
    str | None,
    typer.Option(
        "--expect-V", help="Check my potential energy V (up to a constant).", metavar="EXPR", show_default=False
    ),
]


def _checked(job: Job, modes, export, checking: bool) -> None:
    """The options freq and modes share, checked against each other and the job's."""
    if export is not None and len(job.files) > 1:
        raise typer.BadParameter("--export writes one problem's matrices: give one file", param_hint="--export")
    check_batch(job.plot, job.files)
    if modes is not None and checking:
        raise typer.BadParameter(
            "--expect checks an answer against every mode: leave out --modes", param_hint="--modes"
        )
    # each writes its own result: one at a time, rather than one of them silently left out
    if export is not None and checking:
        raise typer.BadParameter(
            "--export writes the matrices and --expect checks an answer: run them one at a time",
            param_hint="--export",
        )
    if export is not None and job.plot is not None:
        raise typer.BadParameter(
            "--export writes the matrices and --plot draws the modes: run them one at a time",
            param_hint="--export",
        )
    job.export = export


def freq(
    job: Job,
    modes: ModesOpt = None,
    export: ExportOpt = None,
    expect: ExpectOpt = None,
    expect_t: ExpectTOpt = None,
    expect_v: ExpectVOpt = None,
) -> Compute:
    """Natural frequencies about the equilibrium: closed form where one exists, numbers always."""
    checking = bool(expect) or expect_t is not None or expect_v is not None
    _checked(job, modes, export, checking)
    answers = None
    if checking:
        answers = {"expect": list(expect or []), "expect_t": expect_t, "expect_v": expect_v}
    # -q's numbers alone, nothing else asked: the numeric route may answer without sympy (a rule on the options)
    if job.quiet and not checking and modes is None and export is None and not job.about and job.plot is None:
        job.numeric = _numeric_frequencies
    return partial(_frequencies, modes=modes, answers=answers)


def _numeric_frequencies(job: Job, given: ProblemInput):
    """``freq -q`` by the numeric route (:mod:`vibcalc.numeric.freq`) of the parsed file, or None: the
    general route answers (it reports a text that does not parse)."""
    from vibcalc.numeric.freq import frequencies

    if given.about or given.program is None:
        return None
    return frequencies(given.program, given.overrides, given.name)


def modes(
    job: Job,
    modes: ModesOpt = None,
    export: ExportOpt = None,
    animate: AnimateOpt = None,
    show_steps: Annotated[
        bool,
        typer.Option("--show-steps", help="The working to the shapes: (K − ω²M)φ = 0, normalisation, orthogonality."),
    ] = False,
) -> Compute:
    """Mode shapes (largest component 1, and mass-normalised) with the frequencies."""
    _checked(job, modes, export, checking=False)
    if animate is not None and len(job.files) > 1:
        raise typer.BadParameter(
            f"one animation file for {len(job.files)} problem files: give one file", param_hint="--animate"
        )
    if export is not None and animate is not None:
        raise typer.BadParameter(
            "--export writes the matrices and --animate draws the modes: run them one at a time",
            param_hint="--export",
        )
    job.animate = animate
    return partial(_mode_shapes, modes=modes, show_steps=show_steps)


def _frequencies(job: Job, given: ProblemInput, modes: int | None, answers: dict | None):
    problem = given.load()
    if answers is not None:
        from vibcalc.answers import expected

        return expected(problem, deadline=job.deadline, **answers)
    if job.quiet and job.export is None:  # -q prints the modes' numbers alone: the question that computes only them
        from vibcalc.answers import frequency_numbers

        return frequency_numbers(problem, deadline=job.deadline, **_count(modes))
    from vibcalc.answers import frequencies

    return frequencies(problem, deadline=job.deadline, **_export(job), **_count(modes))


def _mode_shapes(job: Job, given: ProblemInput, modes: int | None, show_steps: bool = False):
    from vibcalc.answers import shapes_analysed
    from vibcalc.drawing3d import drawn_in_3d

    problem = given.load()
    if problem.members:
        return _member_shapes(job, problem, modes, show_steps)
    answer, analysis = shapes_analysed(
        problem, deadline=job.deadline, export=job.export is not None, show_steps=show_steps, **_count(modes)
    )
    if drawn_in_3d(problem):  # 3-D orientations or velocity constraints: the bodies in a 3-D projection
        from vibcalc.drawing3d import modes_animation_3d as modes_animation
        from vibcalc.drawing3d import modes_figure_3d as modes_figure
    else:
        from vibcalc.drawing import modes_animation, modes_figure  # type: ignore[assignment]
    if job.plot is not None:
        job.figure = modes_figure(analysis, answer.title)
    if job.animate is not None or job.page():
        job.animation = picture(job, lambda: modes_animation(analysis, answer.title), asked=job.animate is not None)
    return answer


def _member_shapes(job: Job, problem, modes: int | None, show_steps: bool):
    """``modes`` of a continuous member: φ(x) along the span; --plot draws it, --animate is refused."""
    from vibcalc.answers.modes import member_shapes_answer

    if job.animate is not None:
        from vibcalc.errors import UsageError, codes

        raise UsageError(
            "--animate: a continuous member's modes are not animated yet",
            hint="--plot draws φ(x) along the member",
            source=problem.source,
            code=codes.BAD_VALUE,
        )
    answer = member_shapes_answer(
        problem, deadline=job.deadline, export=job.export is not None, show_steps=show_steps, **_count(modes)
    )
    if job.plot is not None:
        from vibcalc.answers.member_shapes import member_modes_figure

        job.figure = member_modes_figure(answer.shapes, answer.title)
    return answer


def _export(job: Job) -> dict:
    """``export=True`` for the core, only with --export: the answer then holds the numbers it writes."""
    return {"export": True} if job.export is not None else {}


def _count(modes: int | None) -> dict:
    """``modes=N`` for the core, only when --modes was given."""
    return {"modes": modes} if modes is not None else {}


def register(app: typer.Typer) -> None:
    first = ("files", "sets", "about", "unit", "quiet", "modes", *OUTPUT, "export")
    problem_command(
        app,
        freq,
        (*first, "expect", "expect_t", "expect_v"),
        epilog=_examples(
            "vibcalc freq problems/pulley.txt",
            "vibcalc freq problems/pulley.txt --set k=1200 -q",
            "vibcalc freq problems/*.txt --json | jq .modes[0].omega_rad_s",
            "vibcalc freq problems/quarter-car.txt --export quarter-car.npz",
            "vibcalc freq problems/pulley.txt --expect 'sqrt(k/(m + I_c/a^2))'",
            "vibcalc freq problems/n-link-pendulum.txt --modes 3",
            "vibcalc freq problems/spring-pendulum.txt --expect 'sqrt(k/m)' --expect 'sqrt(g/l0)'",
        ),
    )
    problem_command(
        app,
        modes,
        (*first, "show_steps", "plot", "animate"),
        epilog=_examples(
            "vibcalc modes problems/double-pendulum.txt",
            "vibcalc modes problems/coupled-pendulums.txt --show-steps",
            "vibcalc modes problems/three-mass-chain.txt --format tsv",
            "vibcalc modes problems/cantilever-beam.txt --plot beam-modes.png",
        ),
    )


def _examples(*lines: str) -> str:
    return "\b\nExamples:\n" + "\n".join(f"  {line}" for line in lines)
