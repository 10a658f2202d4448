"""``vibcalc response``: the steady-state response to the file's harmonic excitation, swept over its frequency."""

from __future__ import annotations

import math
from functools import partial
from typing import Annotated

import typer

from vibcalc.cli.command import OUTPUT, problem_command
from vibcalc.cli.options import decimal_number, whole_number
from vibcalc.cli.plotting import plot_target
from vibcalc.cli.running import Compute, Job, ProblemInput, picture

# the same bounds as analysis.response and analysis.harmonic (not imported: it would import sympy for --help)
MIN_POINTS, MAX_POINTS = 10, 100_000
MIN_HARMONICS, MAX_HARMONICS = 1, 40
MIN_ORDER, MAX_ORDER = 2, 9  # of a sub- or superharmonic


def _frequency(value: float | None) -> float | None:
    if value is not None and not (math.isfinite(value) and value > 0):
        raise typer.BadParameter(f"must be a finite frequency above 0 rad/s, got {value:g}")
    return value


EPILOG = (
    "\b\nExamples:\n  vibcalc response problems/vibration-absorber.txt\n"
    "  vibcalc response problems/base-excited-oscillator.txt --from 1 --to 100 --points 200 --format tsv\n"
    "  vibcalc response problems/forced-oscillator.txt --json | jq .response.at_forcing\n"
    "  vibcalc response problems/vibration-absorber.txt --plot absorber.svg\n"
    "  vibcalc response problems/duffing-forced-hardening.txt --nonlinear --plot duffing.png\n"
    "  vibcalc response problems/duffing-chain.txt --nonlinear --harmonics 7 --residual 1e-4\n"
    "  vibcalc response problems/duffing-forced-softening.txt --nonlinear --show-steps\n"
    "  vibcalc response problems/duffing-subharmonic.txt --nonlinear --subharmonic 3\n"
    "  vibcalc response problems/duffing-superharmonic.txt --nonlinear --superharmonic 3"
)


def response(
    job: Job,
    start: Annotated[
        float | None,
        typer.Option(
            "--from",
            callback=_frequency,
            help="Lowest frequency [rad/s] (default: a tenth of the lowest natural frequency).",
            show_default=False,
        ),
    ] = None,
    stop: Annotated[
        float | None,
        typer.Option(
            "--to",
            callback=_frequency,
            help="Highest frequency [rad/s] (default: ten times the highest natural frequency).",
            show_default=False,
        ),
    ] = None,
    points: Annotated[
        int | None,
        typer.Option(
            "--points",
            parser=whole_number(MIN_POINTS, MAX_POINTS),
            metavar="N",
            help=f"Log-spaced frequencies, {MIN_POINTS} to {MAX_POINTS} (default 400); with --nonlinear the "
            "continuation's nominal number of points along the curve (default 200, up to 20000).",
            show_default=False,
        ),
    ] = None,
    nonlinear: Annotated[
        bool,
        typer.Option(
            "--nonlinear",
            help="The steady response of the full nonlinear equations by harmonic balance with arc-length "
            "continuation in the forcing frequency: the whole curve with its overhang, the folds where it "
            "jumps on sweeping up and down, the stability of each point (Floquet multipliers).",
        ),
    ] = False,
    harmonics: Annotated[
        int | None,
        typer.Option(
            "--harmonics",
            parser=whole_number(MIN_HARMONICS, MAX_HARMONICS),
            metavar="H",
            help=f"With --nonlinear: the harmonics of the balance, {MIN_HARMONICS} to {MAX_HARMONICS} (default 5; "
            "with --subharmonic NU, harmonics of ω/NU, default 5·NU). Every number is printed to the digits its "
            "bound supports (its change with twice the harmonics): more harmonics, more digits.",
            show_default=False,
        ),
    ] = None,
    residual: Annotated[
        float | None,
        typer.Option(
            "--residual",
            parser=decimal_number,
            metavar="TOL",
            help="With --nonlinear: refuse when the truncation leaves a larger residual (the largest |R(t)| "
            "over a period, of the largest forcing amplitude) anywhere on the curve.",
            show_default=False,
        ),
    ] = None,
    subharmonic: Annotated[
        int | None,
        typer.Option(
            "--subharmonic",
            parser=whole_number(MIN_ORDER, MAX_ORDER),
            metavar="NU",
            help=f"With --nonlinear: the subharmonic of order NU ({MIN_ORDER} to {MAX_ORDER}), the response at "
            "ω/NU when forced near NU times a natural frequency (Duffing: NU = 3): its branch, where it exists, "
            "its stability; --harmonics then counts harmonics of ω/NU (default 5·NU).",
            show_default=False,
        ),
    ] = None,
    superharmonic: Annotated[
        int | None,
        typer.Option(
            "--superharmonic",
            parser=whole_number(MIN_ORDER, MAX_ORDER),
            metavar="NU",
            help=f"With --nonlinear: the superharmonic resonance of order NU ({MIN_ORDER} to {MAX_ORDER}), the "
            "harmonic NU·ω resonating when forced near a natural frequency over NU (Duffing: NU = 3); the "
            "default range is about that frequency.",
            show_default=False,
        ),
    ] = None,
    show_steps: Annotated[
        bool,
        typer.Option(
            "--show-steps",
            help="With --nonlinear: the working, the harmonic-balance ansatz and the algebraic equations "
            "(for a Duffing oscillator its frequency-amplitude relation), before the numbers.",
        ),
    ] = False,
    plot: Annotated[
        str | None,
        typer.Option(
            "--plot",
            callback=plot_target,
            metavar="TARGET",
            help="Also draw the Bode plot (amplitude log-log, phase; transmissibility under base excitation): "
            "a file .png, .svg or .pdf, or 'term' for the terminal (after the results on stdout when that is a "
            "terminal, else on stderr). With --nonlinear: the amplitude against ω, the unstable branch dashed.",
            show_default=False,
        ),
    ] = None,
) -> Compute:
    """Forced response: amplitude and phase of every coordinate against the excitation frequency.

    The excitation is the file's: 'force F0*cos(w*t) on x', 'force (F0*cos(w*t), 0) at P', or a support
    moving as 'point S = (Y*cos(w*t), 0)' (base excitation, with the transmissibility). w, the parameter
    multiplying t, is swept; each resonance, anti-resonance (amplitude 0) and other minimum is located to
    full precision (whatever --points, which only decides which are found) and printed to the digits its
    error bound supports, and the steady state at the file's own w is given when w has a value (with
    --nonlinear a note says why not: one w may have several steady states there; the curve and its folds give them).
    """
    if start is not None and stop is not None and start >= stop:
        raise typer.BadParameter(f"--from {start:g} must be below --to {stop:g}", param_hint="--from/--to")
    job.plot = plot
    if not nonlinear:
        for name, given in (
            ("--harmonics", harmonics),
            ("--residual", residual),
            ("--show-steps", show_steps),
            ("--subharmonic", subharmonic),
            ("--superharmonic", superharmonic),
        ):
            if given is not None and given is not False:
                raise typer.BadParameter("only with --nonlinear", param_hint=name)
        return partial(_forced_response, start=start, stop=stop, points=points or 400)
    if subharmonic is not None and superharmonic is not None:
        raise typer.BadParameter("one at a time: --subharmonic or --superharmonic", param_hint="--superharmonic")
    if residual is not None and not (math.isfinite(residual) and 0 < residual < 1):
        raise typer.BadParameter(f"must be a number between 0 and 1, got {residual:g}", param_hint="--residual")
    if points is not None and points > 20_000:
        raise typer.BadParameter(f"{points} is out of range with --nonlinear: 10 to 20000", param_hint="--points")
    return partial(
        _nonlinear_response,
        start=start,
        stop=stop,
        points=points,
        harmonics=harmonics,
        residual=residual,
        show_steps=show_steps,
        subharmonic=subharmonic,
        superharmonic=superharmonic,
    )


def _forced_response(job: Job, given: ProblemInput, **sweep):
    from vibcalc.answers import forced_response

    answer = forced_response(given.load(), deadline=job.deadline, **sweep)
    if job.pictured():
        from vibcalc.analysis.response import response_figure

        job.figure = picture(job, lambda: response_figure(answer.response), asked=job.plot is not None)
    return answer


def _nonlinear_response(job: Job, given: ProblemInput, **options):
    from vibcalc.answers import nonlinear_forced_response
    from vibcalc.answers.nonlinear_response import nonlinear_figure

    answer = nonlinear_forced_response(given.load(), deadline=job.deadline, **options)
    if job.pictured():
        job.figure = picture(job, lambda: nonlinear_figure(answer), asked=job.plot is not None)
    return answer


def register(app: typer.Typer) -> None:
    layout = (
        "files", "start", "stop", "points", "nonlinear", "harmonics", "residual", "subharmonic", "superharmonic",
        "show_steps", "plot", "sets",
        "about", *OUTPUT,
    )  # fmt: skip
    problem_command(app, response, layout, epilog=EPILOG)
