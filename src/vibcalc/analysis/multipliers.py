"""Floquet multipliers of a periodic linearization, and what their bounds leave known: the exponents ln(μ)/T
with their errors, or, where a multiplier's bound covers 0, only an upper bound on its real part."""

from __future__ import annotations

import math

from vibcalc.records import frozen_record

LOOSER = 100.0  # the second monodromy, which bounds the multipliers' error: its tolerances this many times looser


@frozen_record
class Floquet:
    """Floquet analysis of the periodic linearization about one equilibrium."""

    period: float  # T, s
    multipliers: tuple[complex, ...]  # eigenvalues of the monodromy matrix Φ(T)
    exponents: tuple[complex, ...]  # ln(μ)/T (imaginary parts modulo 2π/T)
    stability: str  # stable, unstable
    multiplier_errors: tuple[float, ...] = ()  # a bound on |μ − exact μ| of each multiplier

    @property
    def growth_rate(self) -> float:
        """The largest real part of the characteristic exponents, 1/s."""
        return max(e.real for e in self.exponents)

    @property
    def exponent_errors(self) -> tuple[float, ...]:
        """A bound on each exponent's error, |δ ln μ|/T ≤ δμ/((|μ| − δμ)·T); inf where δμ ≥ |μ|."""
        return tuple(
            e / ((abs(mu) - e) * self.period) if abs(mu) > e else math.inf
            for mu, e in zip(self.multipliers, self.multiplier_errors, strict=True)
        )

    @property
    def exponent_upper_bounds(self) -> tuple[float | None, ...]:
        """Where a multiplier's bound covers 0 (δμ ≥ |μ|), its exponent's real part is known only from above,
        Re ≤ ln(|μ| + δμ)/T; None where :attr:`exponent_errors` bounds it."""
        return tuple(
            math.log(abs(mu) + e) / self.period if abs(mu) <= e else None
            for mu, e in zip(self.multipliers, self.multiplier_errors, strict=True)
        )

    @property
    def growth_rate_error(self) -> float | None:
        """The bound on :attr:`growth_rate`: the largest bound among the exponents of that real part."""
        if not self.multiplier_errors:
            return None
        top = self.growth_rate
        return max(d for e, d in zip(self.exponents, self.exponent_errors, strict=True) if e.real == top)

    @property
    def growth_rate_upper_bound(self) -> float | None:
        """Where the bounds leave the largest real part known only from above (every multiplier's bound covers
        0, or one that does may be the largest), Re ≤ this: the largest of ln(|μ| + δμ)/T and of the known
        parts plus their bounds; None where :attr:`growth_rate` ± :attr:`growth_rate_error` holds.

        >>> Floquet(1.0, (1e-20, 1e-21), (0j, 0j), "stable", (1e-13, 1e-13)).growth_rate_upper_bound
        -29.9336061089226
        """
        uppers = [u for u in self.exponent_upper_bounds if u is not None]
        if not uppers:
            return None
        known = [
            (e.real, d)
            for e, d, u in zip(self.exponents, self.exponent_errors, self.exponent_upper_bounds, strict=True)
            if u is None
        ]
        if known and max(x - d for x, d in known) >= max(uppers):
            return None
        return max([*uppers, *(x + d for x, d in known)])

    @property
    def largest_multiplier(self) -> float:
        """max |μ|."""
        return max(abs(mu) for mu in self.multipliers)

    @property
    def largest_multiplier_error(self) -> float | None:
        """A bound on max |μ|'s error: the largest δμ (| |μ| − |μ'| | ≤ |μ − μ'| for each, and the max of
        numbers each within δ moves by at most δ); None without bounds."""
        return max(self.multiplier_errors) if self.multiplier_errors else None


def multiplier_errors(fine: tuple[complex, ...], coarse: tuple[complex, ...], size: float) -> tuple[float, ...]:
    """A bound on each multiplier's error: its distance to the nearest multiplier of Φ(T) integrated with
    tolerances :data:`LOOSER` times looser (that one's error is the larger by about that factor, so the
    distance bounds the finer one's; a double multiplier's √ sensitivity shows in both), and never below
    1e-13·max(1, ‖Φ(T)‖).

    The floor is absolute below ‖Φ(T)‖ = 1, on purpose. The eigen-solve's round-off is relative to ‖Φ(T)‖
    (a backward-stable solve: the eigenvalues of Φ + E, ‖E‖ ≈ nε‖Φ‖), but Φ(T)'s own error is the
    integration's, and that is not: every column starts at unit size and DOP853 holds each step to
    atol + rtol·|y| with atol = 1e-13 absolute, so once the motion has decayed below atol/rtol its error stops
    shrinking with it, and the looser run need not be 100 times worse. A damped Mathieu equation whose
    multipliers are exactly e^{−12.5π} = 8.8e-18 (tests/test_floquet.py) gives 3.8e-17, and the looser run
    differs by 2.8e-17 only: a floor of 1e-13·‖Φ(T)‖ = 1.5e-28 would leave the truth outside the bound.

    >>> [float(f"{e:.3g}") for e in multiplier_errors((2.0, 0.5), (2.000001, 0.5), 2.0)]
    [1e-06, 2e-13]
    """
    floor = 1e-13 * max(1.0, size)
    return tuple(max(floor, min(abs(mu - other) for other in coarse)) for mu in fine)
