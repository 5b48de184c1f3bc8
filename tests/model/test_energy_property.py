"""Property: with inviscid strips (no stall, no profile drag, massless wing) the energy left in the
wake, <P> - V <T>, is >= 0 for every periodic motion (docs/theory.md section 5.3, eq. (5.14)).

Random harmonic motions (flap amplitude <= 0.6 rad, pitch amplitude <= 1.2 rad, 2-10 Hz, any
phase, mean pitch with |theta| <= 1.45 rad: the model is defined for |theta| < pi/2; the outer
strips of the fast ones see reversed chordwise flow) and random Fourier motions (three harmonics
of flap and pitch) of the rigid bird-scale wing at V = 6 m/s. The model's own ODE
(``build_model(problem).ode``, built once, the motion in its parameter vector) is integrated over
one period with classical Runge-Kutta (200 steps), and the periodic orbit of the lag (and
induced-angle) states is found by Newton's method on the one-period map. Tolerance: the
integrator's error (the wake energy moves by ~1e-9 of (|<P>| + V |<T>|) from 200 to 800 steps;
the smallest margin found over 300 random harmonic motions was +0.078 of it).
"""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import flapocp
from flapocp.model.dynamics import QUADRATURE_NAMES, build_model
from flapocp.uvlm import INVISCID_STRIP_OVERRIDES

STEPS = 200
#: relative to |<P>| + V |<T>|: the Runge-Kutta error of the cycle averages, not a model slack
SLACK = 1e-8
HARMONICS = 3


class PeriodicOrbit:
    """The one-period map of a model's ODE under RK4, and the cycle averages on its periodic orbit."""

    def __init__(self, problem: flapocp.Problem) -> None:
        self.problem = problem
        self.model = build_model(problem)
        n, n_q = self.model.state_count, len(QUADRATURE_NAMES)
        xq, tp = ca.SX.sym("xq", n + n_q), ca.SX.sym("tp", 1 + len(self.model.parameters))
        tau, p = tp[0], tp[1:]
        frequency = p[self.model.parameters.index("kinematics.frequency")]
        h = 1.0 / STEPS

        def rhs(x, t):
            xdot, quad = self.model.ode(x, p, t)
            return ca.vertcat(xdot / frequency, quad)

        x, sensitivity = xq[:n], ca.SX.sym("sensitivity", n, n)
        k1 = rhs(x, tau)
        k2 = rhs(x + h / 2 * k1[:n], tau + h / 2)
        k3 = rhs(x + h / 2 * k2[:n], tau + h / 2)
        k4 = rhs(x + h * k3[:n], tau + h)
        after = xq + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        # the step carries d x / d x0 with it (the step's Jacobian times the sensitivity so far):
        # one SX map, ~9x cheaper than MX's Jacobian of the whole map
        propagated = ca.mtimes(ca.jacobian(after[:n], x), sensitivity)
        step = ca.Function("step", [ca.vertcat(xq, ca.vec(sensitivity)), tp], [ca.vertcat(after, ca.vec(propagated))])
        x0, pp = ca.MX.sym("x0", n), ca.MX.sym("p", len(self.model.parameters))
        grid = ca.vertcat(ca.DM(np.arange(STEPS) * h).T, ca.repmat(pp, 1, STEPS))
        start = ca.vertcat(x0, ca.MX.zeros(n_q), ca.vec(ca.DM.eye(n)))
        end = step.mapaccum("period", STEPS)(start, grid)[:, -1]
        self.period = ca.Function("period", [x0, pp], [end[:n], ca.reshape(end[n + n_q :], n, n), end[n : n + n_q]])
        self.base = self.model.parameter_values(problem)

    def wake_energy(self, values: dict[str, float]) -> tuple[float, float]:
        """``(<P> - V <T>, |<P>| + V |<T>|)`` on the periodic orbit of the motion ``values``."""
        p = self.base.copy()
        for name, value in values.items():
            p[self.model.parameters.index(name)] = value
        x = np.zeros(self.model.state_count)
        for _ in range(8):
            end, jac, _ = self.period(x, p)
            residual = np.array(end).ravel() - x
            x = x - np.linalg.solve(np.array(jac) - np.eye(x.size), residual)
            if np.max(np.abs(residual)) < 1e-14:
                break
        end, _, quad = self.period(x, p)
        assert np.max(np.abs(np.array(end).ravel() - x)) < 1e-10
        averages = dict(zip(QUADRATURE_NAMES, np.array(quad).ravel()))
        speed = p[self.model.parameters.index("aero.airspeed")]
        return averages["power"] - speed * averages["thrust"], abs(averages["power"]) + speed * abs(averages["thrust"])


def _orbit(aero_model: str, free: bool, options: tuple[tuple[str, str], ...] = ()) -> PeriodicOrbit:
    overrides = {**INVISCID_STRIP_OVERRIDES, "aero.model": aero_model, "aero.strips": 4, **dict(options)}
    if free:
        overrides["kinematics.harmonics"] = HARMONICS
    return PeriodicOrbit(flapocp.load("bird_scale_free_max_efficiency" if free else "bird_scale_max_efficiency", overrides))


_ORBITS: dict[tuple, PeriodicOrbit] = {}


def orbit(aero_model: str, free: bool = False, options: tuple[tuple[str, str], ...] = ()) -> PeriodicOrbit:
    key = (aero_model, free, options)
    if key not in _ORBITS:
        _ORBITS[key] = _orbit(aero_model, free, options)
    return _ORBITS[key]


#: Largest pitch angle of the motions: the model is defined for |theta| < pi/2 (eq. 5.2).
PITCH_MAX = 1.45


@st.composite
def harmonic_motions(draw) -> dict[str, float]:
    pitch_amplitude = draw(st.floats(0.0, 1.2))
    mean_range = min(0.5, PITCH_MAX - pitch_amplitude)
    return {
        "kinematics.frequency": draw(st.floats(2.0, 10.0)),
        "kinematics.flap_amplitude": draw(st.floats(0.0, 0.6)),
        "kinematics.pitch_amplitude": pitch_amplitude,
        "kinematics.phase": draw(st.floats(0.0, 2 * np.pi)),
        "kinematics.pitch_mean": draw(st.floats(-mean_range, mean_range)),
    }


def _coefficients(series: str, amplitude: float) -> dict:
    return {f"kinematics.{series}.{part}.{k}": st.floats(-amplitude / k, amplitude / k)
            for part in ("sin", "cos") for k in range(1, HARMONICS + 1)}


fourier_motions = st.fixed_dictionaries({
    "kinematics.frequency": st.floats(2.0, 10.0),
    "kinematics.pitch.mean": st.floats(-0.5, 0.5),
    **_coefficients("flap", 0.4),
    # |theta| <= 0.5 + 2 * 0.25 * (1 + 1/2 + 1/3) = 1.42 < PITCH_MAX
    **_coefficients("pitch", 0.25),
})


def _assert_wake_energy_non_negative(aero_model: str, free: bool, motion: dict[str, float],
                                     options: tuple[tuple[str, str], ...] = ()) -> None:
    energy, scale = orbit(aero_model, free, options).wake_energy(motion)
    assert energy >= -SLACK * scale - 1e-12, (energy, scale, motion)


@settings(derandomize=True, max_examples=200, deadline=None)
@given(harmonic_motions())
def test_theodorsen_harmonic_motions_leave_energy_in_the_wake(motion: dict[str, float]) -> None:
    _assert_wake_energy_non_negative("theodorsen", False, motion)


@settings(derandomize=True, max_examples=200, deadline=None)
@given(fourier_motions)
def test_theodorsen_fourier_motions_leave_energy_in_the_wake(motion: dict[str, float]) -> None:
    _assert_wake_energy_non_negative("theodorsen", True, motion)


@pytest.mark.slow
@settings(derandomize=True, max_examples=200, deadline=None)
@given(harmonic_motions())
def test_finite_span_harmonic_motions_leave_energy_in_the_wake(motion: dict[str, float]) -> None:
    _assert_wake_energy_non_negative("finite_span", False, motion)


#: finite_span's options (docs/theory.md §5.5). The finite shed wake's per-strip gains are >= 0 and
#: sum to 1/2, so eq. 5.14 holds strip by strip: the property tests hold it to the RK4 slack
#: (the default: 200 harmonic and 200 Fourier motions). The induced angle in the local wind has no such
#: argument, and it fails: LOCAL_WIND_COUNTEREXAMPLE.
SHED_WAKE = (("aero.shed_wake", "finite_span"),)
#: The 2-D shed sheet (the default before the finite shed wake; eq. 5.14 holds with the common gains).
TWO_DIMENSIONAL_SHED_WAKE = (("aero.shed_wake", "infinite_span"),)
#: Random motions per property test of a non-default option (the 2-D sheet, the inflow deficit, the
#: circulation source): the defaults keep the issue's 200 harmonic and 200 Fourier motions; each
#: option's argument is the same identity (docs/theory.md §5.5), and 200 motions of each took 40-70 s
#: of the suite. Measured with 200 before this cut: no negative wake energy under any option.
OPTION_EXAMPLES = 50
LOCAL_WIND = (("aero.induced_wind", "local"),)
BOTH_OPTIONS = SHED_WAKE + LOCAL_WIND
#: The trailing wake shed by the strips' circulation Gamma_e / (b U) (docs/theory.md §5.5): the induced
#: loss is then a quadratic form of one function, <sigma kappa Gamma_e L[Gamma_e]> / (b U).
CIRCULATION = (("aero.induced_source", "circulation"),)
#: The shed deficit normal to the local inflow (flapocp.model.inflow_deficit): (5.14) with kappa_t.
INFLOW = (("aero.shed_deficit", "inflow"),)
#: Large, fast pitching (theta_A 1.0 rad at 6 Hz, the motion that once made the strips create energy)
LARGE_FAST_PITCHING = {"kinematics.frequency": 6.0, "kinematics.flap_amplitude": 0.6, "kinematics.pitch_amplitude": 1.0,
                       "kinematics.phase": 4.19, "kinematics.pitch_mean": 0.1}
#: Found by a seeded search (150 harmonic motions, 3 negative under the local wind, 0 without):
#: <P> - V <T> = -0.33 (local wind) and -0.37 (both options) of |<P>| + V |<T>|; +0.26 with the
#: finite shed wake alone. theta reaches 1.45 rad: u_t = U cos(theta) - xi_dot sin(theta) < 0 on
#: the outer strips, where u_t alpha_i turns the lifting line's feedback round.
LOCAL_WIND_COUNTEREXAMPLE = {"kinematics.frequency": 7.444, "kinematics.flap_amplitude": 0.512,
                             "kinematics.pitch_amplitude": 1.078, "kinematics.phase": 2.534, "kinematics.pitch_mean": -0.369}


@pytest.mark.parametrize("options", [(), SHED_WAKE, LOCAL_WIND, BOTH_OPTIONS, CIRCULATION, INFLOW, INFLOW + CIRCULATION])
@pytest.mark.parametrize("flap_amplitude", [0.0, 0.6])
def test_finite_span_options_under_large_fast_pitching(options: tuple, flap_amplitude: float) -> None:
    motion = {**LARGE_FAST_PITCHING, "kinematics.flap_amplitude": flap_amplitude}
    _assert_wake_energy_non_negative("finite_span", False, motion, options)


@pytest.mark.parametrize("options", [LOCAL_WIND, BOTH_OPTIONS])
def test_the_local_wind_creates_energy(options: tuple) -> None:
    """A measured negative result (why aero.induced_wind: local is not recommended): the wake
    energy of LOCAL_WIND_COUNTEREXAMPLE is negative, by more than a fifth of its scale."""
    energy, scale = orbit("finite_span", False, options).wake_energy(LOCAL_WIND_COUNTEREXAMPLE)
    assert energy < -0.2 * scale
    energy, scale = orbit("finite_span", False, SHED_WAKE).wake_energy(LOCAL_WIND_COUNTEREXAMPLE)
    assert energy > 0.2 * scale


@pytest.mark.parametrize("options", [CIRCULATION, INFLOW])
def test_the_new_options_leave_energy_where_the_local_wind_creates_it(options: tuple) -> None:
    energy, scale = orbit("finite_span", False, options).wake_energy(LOCAL_WIND_COUNTEREXAMPLE)
    assert energy > 0.2 * scale


@pytest.mark.slow
@pytest.mark.parametrize("aero_model, options", [("finite_span", TWO_DIMENSIONAL_SHED_WAKE), ("theodorsen", INFLOW),
                                                 ("finite_span", INFLOW), ("finite_span", CIRCULATION)],
                         ids=["2-D shed wake", "theodorsen inflow", "finite_span inflow", "circulation"])
@settings(derandomize=True, max_examples=OPTION_EXAMPLES, deadline=None)
@given(motion=harmonic_motions())
def test_option_harmonic_motions_leave_energy_in_the_wake(aero_model: str, options: tuple,
                                                          motion: dict[str, float]) -> None:
    _assert_wake_energy_non_negative(aero_model, False, motion, options)


@pytest.mark.slow
@settings(derandomize=True, max_examples=200, deadline=None)
@given(fourier_motions)
def test_finite_span_fourier_motions_leave_energy_in_the_wake(motion: dict[str, float]) -> None:
    _assert_wake_energy_non_negative("finite_span", True, motion)


def test_the_orbit_is_the_evaluate_orbit() -> None:
    """The RK4 orbit's wake energy is flapocp.evaluate's (Radau collocation, 40 x 3) to 1e-6, on a
    large, fast motion in forward flow (through reversed flow, where the loads are only C^1 in the
    chordwise speed, evaluate's collocation error is larger: 3.6e-4 at phi_A 0.5, theta_A 1.0)."""
    motion = {"kinematics.frequency": 6.0, "kinematics.flap_amplitude": 0.3, "kinematics.pitch_amplitude": 0.8,
              "kinematics.phase": 4.7124, "kinematics.pitch_mean": 0.2}
    problem = orbit("theodorsen").problem.with_values(motion)
    energy, _ = orbit("theodorsen").wake_energy(motion)
    metrics = flapocp.evaluate(problem).metrics
    expected = metrics["mean_power"] - problem.value("aero.airspeed") * metrics["mean_thrust"]
    assert energy == pytest.approx(expected, rel=1e-6)
