"""``vibcalc verify``: each predicted mode checked against a simulation of the full nonlinear equations."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from vibcalc import model as m
from vibcalc.answers import blocks as b
from vibcalc.answers.answer import Answer
from vibcalc.answers.freq import Frequencies, analysed
from vibcalc.answers.running import one_run, refuse_no_freedom, refuse_several_members
from vibcalc.runtime.deadline import DEFAULT_SECONDS, Deadline

QUANTITIES = {"omega_d": "ω_d", "omega_n": "ω_n"}


@dataclass(frozen=True)
class Verification(Answer):
    """A :class:`~vibcalc.answers.freq.Frequencies` answer and the simulated check of each of its
    modes (:class:`vibcalc.verify.ModeCheck`); :attr:`passed` says whether all agree."""

    COMMAND = "verify"

    frequencies: Frequencies
    checks: tuple[Any, ...]  # verify.ModeCheck
    tolerance: float
    all_agree: bool

    @property
    def passed(self) -> bool:
        return self.all_agree

    @property
    def modes(self) -> tuple[Any, ...]:
        """The predicted modes (analysis.Mode)."""
        return self.frequencies.modes

    def sections(self, unit: str) -> dict:
        from vibcalc.render.json import finite

        return {
            **self.frequencies.sections(unit),
            "verification": {
                "tolerance": self.tolerance,
                "passed": self.decided,
                "modes": [
                    {
                        "index": c.index,
                        "kind": c.kind,
                        "quantity": c.quantity,
                        "predicted": finite(c.predicted),
                        "simulated": finite(c.simulated),
                        "relative_error": finite(c.error),
                        "zeta_predicted": finite(c.zeta_predicted),
                        "zeta_simulated": finite(c.zeta_simulated),
                        "zeta_relative_error": finite(c.zeta_error),
                        "passed": c.passed,
                        "detail": c.detail,
                        "measured": [
                            {"amplitude": a, "simulated": finite(v), "zeta_simulated": finite(z)}
                            for a, v, z in c.measured
                        ]
                        or None,
                    }
                    for c in self.checks
                ],
            },
        }

    def blocks(self, unit: str) -> list:
        from vibcalc.answers.member import supported
        from vibcalc.document import Verdict

        findings = self.frequencies.findings
        return [
            *b.equilibria(findings.statics, self.problem.values),
            # a member's finite-element ω to the digits its convergence supports, as freq prints them
            *(supported(block, getattr(self.frequencies, "member", None)) for block in b.modal_blocks(findings, unit)),
            self._table(),
            Verdict(self.decided, self._verdict()),
        ]

    @property
    def decided(self) -> bool | None:
        """Whether the prediction was checked and held: False when a mode disagrees, None when no mode could
        be measured (nothing was checked), True when every measured one agrees."""
        if not self.all_agree:
            return False
        return True if any(c.passed for c in self.checks) else None

    def _verdict(self) -> str:
        """The verdict's sentence, naming the modes that were not measured."""
        if not self.all_agree:
            return "some modes disagree with the simulation"
        unmeasured = [c for c in self.checks if c.passed is None]
        said = "; ".join(f"mode {c.index}" + (f" ({c.detail})" if c.detail else "") for c in unmeasured)
        if self.decided is None:
            return f"nothing was measured, so the prediction is not checked: {said}" if said else "no mode to check"
        if unmeasured:
            return f"the measured modes agree with the simulation; not measured: {said}"
        return "all modes agree with the simulation"

    def _table(self):
        from vibcalc.document import Column, Table

        columns = (
            Column("mode", "mode"),
            Column("quantity", "quantity"),
            Column("predicted", "predicted", kind="number", digits=8),
            Column("simulated", "simulated", kind="number", digits=8),
            Column("rel_error", "rel. error", kind="number", digits=3),
            Column("zeta_predicted", "ζ predicted", kind="number", digits=8, sparse=True),
            Column("zeta_simulated", "ζ simulated", kind="number", digits=8, sparse=True),
            Column("verdict", "verdict"),
            Column("measured", "measured at amplitude a (a: value)", sparse=True),
        )
        from vibcalc.answers.member import element_bounds

        # a member's finite-element ω to the digits its convergence supports, as in the modes table above
        bounds = element_bounds(getattr(self.frequencies, "member", None))
        rows = []
        for c in self.checks:
            verdict = "not measured" if c.passed is None else ("pass" if c.passed else "FAIL")
            if c.detail and not c.passed:
                verdict += f": {c.detail}"
            shown = c.index in bounds and c.quantity == "omega_n"
            predicted = b.rounded(c.predicted, bounds[c.index]) if shown else c.predicted
            row = (str(c.index), QUANTITIES.get(c.quantity, c.quantity), predicted, c.simulated, c.error)
            rows.append((*row, c.zeta_predicted, c.zeta_simulated, verdict, _measured(c.measured)))
        title = f"predicted vs simulated (tolerance {self.tolerance:g})"
        return Table("verification", title, columns, tuple(rows))

    def quiet(self, unit: str) -> list[str]:
        return self.frequencies.quiet(unit)


def _measured(runs) -> str | None:
    """A check's runs at each amplitude, as "a: value (ζ z)"; None when it was run once.

    >>> _measured(((0.2, 3.1, None), (0.1, 3.12, 0.01)))
    '0.2: 3.1; 0.1: 3.12 (ζ 0.01)'
    """
    said = (f"{a:g}: {'—' if v is None else f'{v:.10g}'}" + ("" if z is None else f" (ζ {z:.8g})") for a, v, z in runs)
    return "; ".join(said) or None


@one_run
def verification(
    problem: m.Problem,
    amplitude: float = 1e-3,
    periods: float = 20.0,
    tolerance: float = 1e-3,
    timeout: float = DEFAULT_SECONDS,
    deadline: Deadline | None = None,
) -> Verification:
    """Predicted modes and a simulation of each; ``.passed`` says if all agree.

    ``timeout`` (or a ``deadline``) bounds the symbolic analysis; the simulation is numbers only."""
    from vibcalc.integrate import free_parameters, require_values
    from vibcalc.verify import check_options, held_mechanics, simulated_checks

    check_options(problem, amplitude, periods, tolerance)
    refuse_no_freedom(problem, "verify")
    deadline = deadline if deadline is not None else Deadline(timeout)
    if problem.members:  # a continuous member: its finite-element model integrated directly
        refuse_several_members(problem, "verify")
        return member_verification(problem, amplitude, periods, tolerance, deadline)
    frequencies, analysis = analysed(problem, deadline=deadline)
    # the free vibration is simulated: a forcing's w and F0 need no value (Maggi's equations: every one); with
    # every value given nothing can be missing, so the symbolic equations are not formed just to say so
    if problem.fully_numeric or problem.velocity_constraints:
        needed = None
    else:
        held, arguments = held_mechanics(analysis)  # a moving support held still: its w needs no value
        chosen = analysis.search.chosen.values  # by the forms' symbols: the mechanics' q(t) in the same order
        rest = {qt: chosen[q] for qt, q in zip(analysis.mech.q, analysis.forms.q) if q in chosen}
        needed = free_parameters(held, analysis.mech if arguments else None, rest)
    require_values(problem, "verify simulates", needed)
    checks: list = []
    said: tuple = ()
    if frequencies.modes or analysis.floquet is not None:  # else no degree of freedom left: nothing to simulate
        simulated = simulated_checks
        if problem.velocity_constraints:  # Maggi's equations: their modules only where they are needed
            from vibcalc.verify.constrained import constrained_checks as simulated
        checks, said = simulated(analysis, frequencies.modes, amplitude, periods, tolerance, deadline)
    return Verification(
        frequencies.problem,
        frequencies.reduced,
        (*frequencies.notes, *said),
        frequencies,
        tuple(checks),
        tolerance,
        all(c.passed is not False for c in checks),
    )


def member_verification(problem: m.Problem, amplitude: float, periods: float, tolerance: float, deadline: Any):
    """``verify`` of the problem's member: each listed mode against the direct integration of its model
    (:func:`vibcalc.verify.member.member_checks`); a :class:`~vibcalc.answers.verify.Verification`."""
    from vibcalc.analysis.continuum import analyse
    from vibcalc.analysis.continuum.coupled import analyse_coupled
    from vibcalc.answers.member import member_answer
    from vibcalc.verify.member import member_checks

    if problem.coordinates:  # beside lumped elements: the coupled model, as freq
        result = analyse_coupled(problem)
    else:
        result = analyse(problem.members[0], problem.values, None, problem.source)
    frequencies = member_answer(problem, result)
    checks, said = member_checks(result, amplitude, periods, tolerance, deadline)
    return Verification(
        frequencies.problem,
        frequencies.reduced,
        (*frequencies.notes, *said),
        frequencies,  # type: ignore[arg-type]
        tuple(checks),
        tolerance,
        all(c.passed is not False for c in checks),
    )
