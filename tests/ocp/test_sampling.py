"""Issue 24 (5): ``Solution.sample(n)``, the orbit on a fine uniform grid from the collocation
polynomials: exact at the collocation nodes, and between them the model's own trajectory (CVODES
from the orbit's initial state) to the collocation's accuracy."""

import pickle

import numpy as np
import pytest

import flapocp
from flapocp.ocp.sampling import interval_positions, lagrange_basis, output_columns
from flapocp.results import Solution, trajectory_unit

#: At the collocation grid the samples are its stored values to round-off: the grid's tau is
#: rounded to 12 digits, which moves a rate column by ~1e-11 of its range.
NODE_RTOL = 1e-9
#: Between the nodes (and at them), the sampled states against CVODES from X_0, relative to the
#: largest state of the same unit, at the flexible wing's grid (N = 40, Radau 5): the orbit's
#: own discretisation error (measured 3.6e-7 for the amplitudes, 3.2e-6 for the rates).
SAMPLE_RTOL = 1e-5
#: The loads and power computed from the sampled states against those at CVODES' states.
OUTPUT_RTOL = 1e-5


@pytest.fixture(scope="module")
def flexible() -> Solution:
    return flapocp.evaluate(flapocp.load("bird_scale_flexible"))


def _worst(a: dict, b: dict, names: list[str]) -> tuple[float, str]:
    """The largest |a - b| of a column relative to the column's largest |b|, and which column."""
    return max((float(np.max(np.abs(np.subtract(a[k], b[k])))) / max(float(np.max(np.abs(b[k]))), 1e-300), k)
               for k in names)


@pytest.mark.parametrize("name", ["bird_scale_flexible", "bird_scale_free_collocated_max_efficiency",
                                  "bird_scale_max_efficiency_unsteady", "bird_scale_rigid"])
def test_at_the_collocation_grid_the_samples_are_the_trajectories(name: str, flexible: Solution) -> None:
    solution = flexible if name == "bird_scale_flexible" else flapocp.evaluate(flapocp.load(name))
    stored = solution.trajectories
    again = solution.sample_at(stored["tau"])
    assert list(again) == list(stored)  # the same columns in the same order
    worst, where = _worst(again, stored, list(stored))
    assert worst <= NODE_RTOL, (where, worst)


def test_a_uniform_grid_through_the_interval_starts_holds_their_values(flexible: Solution) -> None:
    stored, intervals = flexible.trajectories, 40
    fine = flexible.sample(4 * intervals + 1)  # tau = i / 160: every interval start is a sample
    assert fine["tau"] == [i / (4 * intervals) for i in range(4 * intervals + 1)]
    rows = [stored["tau"].index(round(k / intervals, 12)) for k in range(intervals)] + [len(stored["tau"]) - 1]
    for name in stored:
        scale = max(np.max(np.abs(stored[name])), 1e-300)
        assert np.max(np.abs(np.array(fine[name])[::4] - np.array(stored[name])[rows])) <= NODE_RTOL * scale, name


def _cvodes_gap(solution: Solution, tau: np.ndarray) -> float:
    """The largest |polynomial - CVODES| of a state, relative to the largest state of its unit."""
    sampler = solution.sampler
    polynomial, simulated = sampler.states(tau), sampler.simulate(tau)
    units = [trajectory_unit(column) for column in solution.trajectories if column not in ("tau",)][: polynomial.shape[1]]
    gap = 0.0
    for unit in set(units):
        chosen = [i for i, u in enumerate(units) if u == unit]
        scale = np.max(np.abs(polynomial[:, chosen]))
        gap = max(gap, float(np.max(np.abs(polynomial[:, chosen] - simulated[:, chosen]))) / scale)
    return gap


def test_between_the_nodes_the_samples_follow_cvodes(flexible: Solution) -> None:
    fine = np.linspace(0.0, 1.0, 801)[1:]
    between = _cvodes_gap(flexible, fine)
    assert between <= SAMPLE_RTOL
    # the polynomials add nothing to the orbit's own error at its nodes
    nodes = np.array(flexible.trajectories["tau"][1:])
    assert between <= 1.5 * _cvodes_gap(flexible, nodes)
    # the outputs of the sampled states are the outputs of CVODES' states
    sampler = flexible.sampler
    model = sampler.model
    exact = output_columns(model, model.outputs.map(fine.size), sampler.problem.aero.stall_angle, sampler.p_full, fine,
                           sampler.simulate(fine))
    sampled = flexible.sample_at(fine)
    worst, where = _worst(sampled, exact, ["lift", "thrust", "power", "flap_moment", "tip_deflection", "root_stress",
                                           "alpha_tip"])
    assert worst <= OUTPUT_RTOL, (where, worst)


def test_the_samples_converge_with_the_grid(flexible: Solution) -> None:
    fine = np.linspace(0.0, 1.0, 801)[1:]
    finer = flapocp.evaluate(flapocp.load("bird_scale_flexible", {"discretization.intervals": 80}))
    # Radau 5: the error falls ~64-fold per halving of h (measured 42x on the rates); ask 16x
    assert _cvodes_gap(finer, fine) <= _cvodes_gap(flexible, fine) / 16


def test_collocated_kinematics_controls_are_held_on_each_interval() -> None:
    solution = flapocp.evaluate(flapocp.load("bird_scale_free_collocated_max_efficiency"))
    fine = np.linspace(0.0, 1.0, 401)[1:]
    polynomial, simulated = solution.sampler.states(fine), solution.sampler.simulate(fine)
    assert np.max(np.abs(polynomial - simulated)) <= SAMPLE_RTOL * np.max(np.abs(polynomial))


def test_a_pickled_solution_samples_the_same(flexible: Solution) -> None:
    # sweeps and multi-starts carry solutions across processes: the model is rebuilt there
    copy = pickle.loads(pickle.dumps(flexible))
    assert copy.sampler._model is None
    assert copy.sample(101) == flexible.sample(101)


@pytest.mark.parametrize("n", [1, 0, -3, 2.5, 10.0, True, "10", None])
def test_a_bad_sample_count_is_refused(flexible: Solution, n: object) -> None:
    with pytest.raises(ValueError, match=r"n must be an integer >= 2"):
        flexible.sample(n)  # type: ignore[arg-type]


def test_sample_needs_an_orbit(flexible: Solution) -> None:
    with pytest.raises(ValueError, match="no orbit to sample"):
        Solution(problem="p", status="optimal", success=True, metrics={}, variables={}, objective=None,
                 stability={}, verification={}, solver={}, meta={}).sample(10)
    with pytest.raises(ValueError, match=r"\[0, 1\]"):
        flexible.sample_at([0.5, 1.5])
    assert flexible.sample(2)["tau"] == [0.0, 1.0]


def test_one_tau_gives_the_columns_with_one_value_each(flexible: Solution) -> None:
    one = flexible.sample_at(0.3)
    listed = flexible.sample_at([0.1, 0.3])
    assert list(one) == list(listed) == list(flexible.trajectories)
    assert all(len(values) == 1 for values in one.values())
    for name, values in one.items():  # the same point as in a list of several
        assert values[0] == pytest.approx(listed[name][1], rel=1e-12, abs=1e-15), name
    assert flexible.sample_at(np.float64(0.3))["tau"] == [0.3]
    with pytest.raises(ValueError, match=r"\[0, 1\]"):
        flexible.sample_at(1.5)
    with pytest.raises(ValueError, match="tau must be a number in \\[0, 1\\] or a sequence of them"):
        flexible.sample_at("half")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="tau must be a number"):
        flexible.sample_at(None)  # type: ignore[arg-type]
    # a string that float() reads is not a number either (was one sample for "1", two for "01")
    for text in ("1", "01", b"0.5", ["0.5"], (0.1, "0.3")):
        with pytest.raises(ValueError, match="tau must be a number"):
            flexible.sample_at(text)  # type: ignore[arg-type]


def test_the_basis_is_exact_at_its_nodes_and_interval_ends_snap_to_the_next_start() -> None:
    nodes = np.array([0.0, 0.155, 0.645, 1.0])
    assert np.array_equal(lagrange_basis(nodes, nodes), np.eye(4))
    k, s = interval_positions(np.array([0.0, 0.25 - 1e-13, 0.3, 1.0]), 4)
    assert k.tolist() == [0, 1, 1, 0] and s.tolist() == pytest.approx([0.0, 0.0, 0.2, 0.0])
