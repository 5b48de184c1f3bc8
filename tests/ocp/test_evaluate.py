"""The periodic orbit and its cycle averages against references (issue #2).

References: the sanity law of docs/metrics.md §2.4 (eta = 1 for a drag-free rigid wing with net power), the
seed's closed forms eqs. (9) and (12) (flapocp.analytic, small-amplitude limit), an independent
brute-force quadrature of the same strip model (analytic.reference_averages, numpy only), and an
independent CVODES re-simulation of the orbit.
"""

import numpy as np
import pytest

from flapocp import analytic
from flapocp import evaluate
from flapocp.ocp.orbit import OrbitEvaluator
from flapocp.spec import load_problem

#: docs/metrics.md §2.4: eta = 1 for rigid, quasi-steady, drag-free, net power.
EFFICIENCY_LAW_TOLERANCE = 1e-6
#: Issue #2: closed forms within 2 % where the expansion holds.
CLOSED_FORM_TOLERANCE = 0.02
#: Collocation quadrature of the rigid wing vs the numpy reference (both spectrally accurate).
REFERENCE_TOLERANCE = 1e-9
#: Issue #2: periodicity defect of the re-simulated orbit.
PERIODICITY_TOLERANCE = 1e-6

SPAN, CHORD, AIRSPEED, AIR_DENSITY = 0.5, 0.12, 6.0, 1.225
THETA0, THETA_A, FLAP_AMPLITUDE = 0.05, 0.02, 0.05


@pytest.fixture(scope="module")
def seed_evaluator() -> OrbitEvaluator:
    return OrbitEvaluator(load_problem("rigid_seed_p2"))


def _at_sr0(evaluator: OrbitEvaluator, sr0: float, theta0: float = THETA0, theta_a: float = THETA_A) -> dict:
    frequency = sr0 * AIRSPEED / (2 * np.pi * FLAP_AMPLITUDE * SPAN)
    metrics, _ = evaluator(
        {
            "kinematics.frequency": frequency,
            "kinematics.flap_amplitude": FLAP_AMPLITUDE,
            "kinematics.pitch_mean": theta0,
            "kinematics.pitch_amplitude": theta_a,
        }
    )
    return metrics


def _newtons(normalised: float) -> float:
    return analytic.force_scale(AIR_DENSITY, AIRSPEED, CHORD) * normalised


@pytest.mark.parametrize(
    "overrides",
    [
        [],
        ["wing.density=100", "wing.mass_axis=0.5"],  # inertial power averages out exactly
        ["wing.density=100", "wing.mass_axis=0.5", "kinematics.frequency=9", "kinematics.pitch_amplitude=0.4", "aero.stall_angle=0.5"],
    ],
)
def test_drag_free_rigid_wing_is_fully_efficient(overrides: list[str]) -> None:
    solution = evaluate(load_problem("rigid_seed_p2", overrides))
    assert solution.success
    assert abs(solution.metrics["efficiency"] - 1.0) < EFFICIENCY_LAW_TOLERANCE


def test_drag_lowers_efficiency_below_one() -> None:
    solution = evaluate(load_problem("rigid_seed_p2", ["aero.cd0=0.02"]))
    assert 0.0 < solution.metrics["efficiency"] < 1.0 - 1e-3


@pytest.mark.parametrize("sr0", [0.1, 0.5, 1.0, 2.0])
def test_averages_match_independent_strip_quadrature(seed_evaluator: OrbitEvaluator, sr0: float) -> None:
    metrics = _at_sr0(seed_evaluator, sr0)
    reference = analytic.reference_averages(sr0, THETA0, THETA_A, flap_amplitude=FLAP_AMPLITUDE)
    assert metrics["mean_lift"] == pytest.approx(_newtons(SPAN * reference["vertical_force"]), rel=REFERENCE_TOLERANCE)
    assert metrics["mean_thrust"] == pytest.approx(_newtons(SPAN * reference["thrust"]), rel=REFERENCE_TOLERANCE)


# Measured (this model vs the printed forms, theta0 = 0.05, thetaA = 0.02, phi_A = 0.05):
#   Sr0     0.1     0.3     0.5     1.0     2.0
#   eq. 9  -0.45%  -1.3%   -2.5%   -5.7%   +23%     (mean_lift is the vertical force; eq. 9 drops
#   eq. 12 -0.76%  -2.5%   -5.6%   -16%    -37%      the cos(gamma) tilt and the sqrt(1+s^2) factor)
@pytest.mark.parametrize("sr0", [0.05, 0.1, 0.2, 0.4])
def test_lift_follows_seed_eq9_at_small_amplitude(seed_evaluator: OrbitEvaluator, sr0: float) -> None:
    metrics = _at_sr0(seed_evaluator, sr0)
    printed = _newtons(analytic.printed_mean_lift_eq9(sr0, THETA0, THETA_A, span=SPAN))
    assert metrics["mean_lift"] == pytest.approx(printed, rel=CLOSED_FORM_TOLERANCE)


@pytest.mark.parametrize("sr0", [0.05, 0.1, 0.2, 0.25])
def test_thrust_follows_seed_eq12_at_small_amplitude(seed_evaluator: OrbitEvaluator, sr0: float) -> None:
    metrics = _at_sr0(seed_evaluator, sr0)
    printed = _newtons(analytic.printed_mean_thrust_eq12(sr0, THETA0, THETA_A, span=SPAN))
    assert metrics["mean_thrust"] == pytest.approx(printed, rel=CLOSED_FORM_TOLERANCE)


@pytest.mark.parametrize(
    ("sr0", "theta0", "theta_a"),
    [(1.0, THETA0, THETA_A), (2.0, THETA0, THETA_A), (0.3, 0.3, 0.3)],
)
def test_closed_forms_stop_holding_outside_small_amplitude(
    seed_evaluator: OrbitEvaluator, sr0: float, theta0: float, theta_a: float
) -> None:
    metrics = _at_sr0(seed_evaluator, sr0, theta0, theta_a)
    lift = _newtons(analytic.printed_mean_lift_eq9(sr0, theta0, theta_a, span=SPAN))
    thrust = _newtons(analytic.printed_mean_thrust_eq12(sr0, theta0, theta_a, span=SPAN))
    worst = max(abs(metrics["mean_lift"] / lift - 1), abs(metrics["mean_thrust"] / thrust - 1))
    assert worst > 0.05


def test_thrust_optimal_strouhal_matches_exact_p2_thrust(seed_evaluator: OrbitEvaluator) -> None:
    # The model's thrust at p = 2 against analytic.mean_thrust_exact_p2 at large Sr0, where the
    # printed forms fail: the model and the exact closed form are the same integral.
    for sr0 in (3.0, 6.0):
        metrics = _at_sr0(seed_evaluator, sr0, 0.1, 0.2)
        exact = _newtons(SPAN * analytic.mean_thrust_exact_p2(sr0, 0.1, 0.2))
        assert metrics["mean_thrust"] == pytest.approx(exact, rel=1e-6)


def test_flexible_orbit_closes_under_independent_resimulation() -> None:
    solution = evaluate(load_problem("bird_scale_flexible", ["discretization.degree=5"]))
    assert solution.success
    assert solution.verification["periodicity_defect"] < PERIODICITY_TOLERANCE
    assert solution.verification["quadrature_defect"] < 1e-5


def test_flexible_wing_differs_from_rigid_and_stiff_wing_approaches_rigid() -> None:
    rigid = evaluate(load_problem("bird_scale_rigid")).metrics
    soft = evaluate(load_problem("bird_scale_flexible")).metrics
    stiff = evaluate(load_problem("bird_scale_flexible", ["structure.youngs_modulus=5e10"])).metrics
    assert abs(soft["mean_thrust"] / rigid["mean_thrust"] - 1) > 0.1
    for key in ("mean_lift", "mean_thrust", "mean_drag"):
        assert stiff[key] == pytest.approx(rigid[key], rel=0.02)
