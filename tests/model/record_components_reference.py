"""Record ``ode``/``outputs`` values of today's ``build_model`` for tests/model/test_components.py.

Run once, before a refactor of model/, from a checkout whose ``build_model`` is the reference:
``python tests/model/record_components_reference.py``. It writes
tests/model/data/components_reference.npz: for every case of :data:`CASES` (a named problem and
``--set`` overrides covering rigid/flexible, quasi_steady/theodorsen/finite_span,
harmonic/heave/fourier/collocated, lag nodes and power models), a few random ``(x, p, tau)`` and
every output of both Functions there, and the Functions' instruction counts.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

#: (case name, named problem, overrides)
CASES: tuple[tuple[str, str, dict], ...] = (
    ("rigid_qs_harmonic", "bird_scale_max_efficiency", {}),
    ("flexible_qs_harmonic", "bird_scale_flexible_max_efficiency", {}),
    ("rigid_theodorsen_harmonic", "bird_scale_max_efficiency_unsteady", {}),
    ("rigid_theodorsen_heave", "garrick_heave", {}),
    ("flexible_theodorsen_lagnodes", "bird_scale_flexible_max_efficiency",
     {"aero.model": "theodorsen", "aero.strips": 8, "aero.lag_nodes": 4, "power_model": "positive"}),
    ("flexible_finite_span", "bird_scale_flexible_max_efficiency", {"aero.model": "finite_span", "aero.strips": 6,
                                                                   # one lag set per strip, as recorded
                                                                   "aero.lag_nodes": 6,
                                                                   # recorded before the finite shed wake
                                                                   # became the default: the refactor test
                                                                   "aero.shed_wake": "infinite_span"}),
    ("rigid_finite_span_lagnodes", "bird_scale_max_efficiency",
     {"aero.model": "finite_span", "aero.strips": 8, "aero.lag_nodes": 3, "power_model": "absolute",
      "aero.shed_wake": "infinite_span"}),
    ("flexible_qs_fourier", "bird_scale_flexible_free_max_efficiency", {}),
    ("rigid_qs_collocated", "bird_scale_free_collocated_max_efficiency", {}),
    ("flexible_theodorsen_collocated", "bird_scale_free_collocated_max_efficiency",
     {"aero.model": "theodorsen", "structure.model": "flexible", "aero.strips": 4}),
    ("rigid_theodorsen_fourier", "bird_scale_free_max_efficiency", {"aero.model": "theodorsen", "aero.strips": 4}),
)
#: random points per case
POINTS = 3
PATH = Path(__file__).with_name("data") / "components_reference.npz"


def sample_points(model, p0: np.ndarray, seed: int) -> list[tuple[np.ndarray, np.ndarray, float]]:
    """``POINTS`` random ``(x, p, tau)``: states at a fraction of their scale, parameters within 10 %."""
    rng = np.random.default_rng(seed)
    points = []
    for _ in range(POINTS):
        x = rng.uniform(-0.5, 0.5, model.state_count) * np.asarray(model.state_scale)
        p = p0 * (1.0 + 0.1 * rng.uniform(-1, 1, p0.size))
        points.append((x, p, float(rng.uniform(0, 1))))
    return points


def record() -> dict[str, np.ndarray]:
    """Every case's points and Function values, keyed ``case/quantity``."""
    import flapocp
    from flapocp.model.dynamics import build_model

    data: dict[str, np.ndarray] = {}
    for seed, (case, name, overrides) in enumerate(CASES):
        problem = flapocp.load(name, overrides)
        model = build_model(problem)
        p0 = model.parameter_values(problem)
        for k, (x, p, tau) in enumerate(sample_points(model, p0, seed)):
            key = f"{case}/{k}"
            data[f"{key}/x"], data[f"{key}/p"], data[f"{key}/tau"] = x, p, np.array(tau)
            for fn in (model.ode, model.outputs):
                for out, value in fn(x=x, p=p, tau=tau).items():
                    data[f"{key}/{fn.name()}/{out}"] = np.asarray(value, dtype=float).ravel()
        data[f"{case}/state_names"] = np.array(model.state_names)
        data[f"{case}/state_scale"] = np.asarray(model.state_scale, dtype=float)
        data[f"{case}/prescribed_states"] = np.array(model.prescribed_states)
        data[f"{case}/control_states"] = np.array(model.control_states, dtype=int)
        # the SX graphs' size: the same operations, not only the same values
        data[f"{case}/instructions"] = np.array([model.ode.n_instructions(), model.outputs.n_instructions()])
    return data


if __name__ == "__main__":
    PATH.parent.mkdir(exist_ok=True)
    np.savez_compressed(PATH, **record())
    print(f"wrote {PATH}")
