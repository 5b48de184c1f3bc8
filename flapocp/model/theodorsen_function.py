"""Theodorsen's function ``C(k)`` as rational approximations: the lag-state realisations the unsteady
strips (:mod:`flapocp.model.unsteady`) and the shed wake (:mod:`flapocp.model.shed_wake`) run on.

Each approximation ``C(k) ~ 1 - sum_i A_i (i k) / (i k + beta_i)`` is a set of gains and real
positive poles (one lag state per pole) with the range of reduced frequency it was fitted on and
its measured error; :data:`RATIONAL_APPROXIMATIONS` says where each comes from.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class RationalApproximation:
    """``C(k) ~ 1 - sum_i A_i (i k) / (i k + beta_i)``: one lag state per pole."""

    gains: tuple[float, ...]
    poles: tuple[float, ...]
    #: reduced-frequency range of the fit (and of the error bound)
    k_range: tuple[float, float]
    #: max over k_range of |C_approx - C| / |C|, rounded up
    max_relative_error: float
    source: str
    #: max over k_range of the relative error of E = F - F^2 - G^2 (None: not a fit target)
    max_wake_energy_error: float | None = None

    @property
    def states(self) -> int:
        """Lag states per strip."""
        return len(self.poles)


#: Lag-state approximations of Theodorsen's ``C(k) = H1(2)(k) / (H1(2)(k) + i H0(2)(k))``.
#:
#: - 2 states: R. T. Jones (NACA Report 681, 1940), ``A = (0.165, 0.335)``,
#:   ``beta = (0.0455, 0.3)``; its relative error peaks at 2.34 % (k ~ 0.2-0.3).
#: - 4, 6, 8 states: fitted by flapocp offline (scipy; ``fit_rational`` in
#:   ``tests/test_garrick.py``, run ``python tests/test_garrick.py fit``): nonlinear least squares
#:   (``scipy.optimize.least_squares``) at 400 log-spaced k over the fit range, parameters
#:   ``log beta_i`` and ``A_i`` with ``sum A_i = 1/2`` eliminated, followed by 30 passes of
#:   Lawson-type reweighting towards the minimax error, best of 40 (4 states: 30) random starts;
#:   the exact ``C(k)`` from ``scipy.special.hankel2``. Residuals: the complex relative error
#:   ``(C_approx - C) / |C|``; for 4 states also the relative error of the wake-energy function
#:   ``E(k) = F - F^2 - G^2`` (Garrick's loss, ``<P> - U <T> = pi rho U b E |Q|^2``: at low k the
#:   pitch thrust and ``1 - eta`` are proportional to it, so a fit of ``C`` alone leaves them
#:   ~1 % off with 4 states). Max errors, checked on 20001 log-spaced k:
#:
#:   ========  ==============  ============  ===============
#:   states    range of k      max |dC|/|C|  max |dE|/E
#:   ========  ==============  ============  ===============
#:   4         [0.05, 3]       9.7e-4        2.0e-3
#:   6         [0.01, 10]      1.0e-4        5.7e-3 (1.1e-3 on [0.05, 3])
#:   8         [0.01, 10]      8.3e-6        3.3e-4
#:   ========  ==============  ============  ===============
#:
#:   (4 states on [0.01, 10]: |dC|/|C| <= 4.5e-3.) All poles are real and positive, so the lag
#:   states are stable filters and their periodic orbit is unique. ``tests/test_garrick.py``
#:   checks the stored numbers against these bounds.
RATIONAL_APPROXIMATIONS: dict[int, RationalApproximation] = {
    2: RationalApproximation(
        gains=(0.165, 0.335),
        poles=(0.0455, 0.3),
        k_range=(0.01, 10.0),
        max_relative_error=0.0234,
        source="R. T. Jones, NACA Report 681 (1940)",
    ),
    4: RationalApproximation(
        gains=(0.04904046446193838, 0.15469053129656737, 0.23011844225451322, 0.066150561986981),
        poles=(0.017708006968694526, 0.08682882249417687, 0.2511176971502214, 0.7792591658896817),
        k_range=(0.05, 3.0),
        max_relative_error=9.7e-4,
        max_wake_energy_error=2.0e-3,
        source="flapocp fit, minimax relative error of C and of F - |C|^2 on k in [0.05, 3]",
    ),
    6: RationalApproximation(
        gains=(
            0.010365356260054262,
            0.035034367385720994,
            0.11104508233102794,
            0.2036566832692522,
            0.12041434059311822,
            0.01948417016082632,
        ),
        poles=(
            0.004002712990451806,
            0.022034379316839475,
            0.0719859376354791,
            0.186547951230975,
            0.45174493600589494,
            1.2104254996821764,
        ),
        k_range=(0.01, 10.0),
        max_relative_error=1.0e-4,
        max_wake_energy_error=5.7e-3,
        source="flapocp fit, minimax relative error on k in [0.01, 10]",
    ),
    8: RationalApproximation(
        gains=(
            0.006048396074783408,
            0.015737166561768743,
            0.04052845934413405,
            0.09878821651415859,
            0.1648659398459165,
            0.1263525245666211,
            0.04265412610535827,
            0.0050251709872592976,
        ),
        poles=(
            0.0023782415004990204,
            0.011976393842081502,
            0.033768689275853206,
            0.08127647842498388,
            0.17451559990640012,
            0.35752396681039256,
            0.7655740256933596,
            1.7456208957405603,
        ),
        k_range=(0.01, 10.0),
        max_relative_error=8.3e-6,
        max_wake_energy_error=3.3e-4,
        source="flapocp fit, minimax relative error on k in [0.01, 10]",
    ),
}


def rational_approximation(lag_states: int) -> RationalApproximation:
    """The stored approximation with ``lag_states`` states (2, 4, 6 or 8)."""
    try:
        return RATIONAL_APPROXIMATIONS[lag_states]
    except KeyError:
        raise ValueError(f"lag_states must be one of {sorted(RATIONAL_APPROXIMATIONS)}") from None


def theodorsen_approximation(k: np.ndarray | float, lag_states: int) -> np.ndarray:
    """The approximate ``C(k)`` (complex, numpy) realised by ``lag_states`` lag states."""
    approx = rational_approximation(lag_states)
    s = 1j * np.asarray(k, dtype=float)[..., None]
    gains, poles = np.array(approx.gains), np.array(approx.poles)
    return 1.0 - np.sum(gains * s / (s + poles), axis=-1)
