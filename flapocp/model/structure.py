"""Galerkin (Rayleigh-Ritz) structure of the wing: assumed modes, mass, stiffness and damping.

Generalised coordinates ``r = (r_plunge, theta_root, q_b1..q_bnb, q_t1..q_tnt)``:

- ``r_plunge`` is the root motion that moves the wing normal to its plane: the flap angle
  ``phi`` (shape ``s(y) = y``) for flapping, or the heave ``h`` (``s(y) = 1``) for the 2-D
  validation case;
- ``theta_root`` the feathering angle at the root;
- ``q_b`` bending and ``q_t`` torsion modal amplitudes.

Section displacement normal to the wing plane (positive down) and twist (positive nose up),
seed eq. (1): ``xi(y) = s(y) r_plunge + sum_i W_i(y) q_bi``, ``theta(y) = theta_root + sum_j
T_j(y) q_tj``. Assumed modes are the exact clamped-free eigenfunctions of a uniform beam
(bending) and shaft (torsion), normalised to unit tip value, so a modal amplitude is the
mode's tip deflection (m) or tip twist (rad). For the uniform wing Galerkin is then exact;
mass coupling through ``x_ec`` couples them.

Kinetic energy ``T = 1/2 int (m xi_dot^2 + 2 m x_ec xi_dot theta_dot + I_p theta_dot^2) dy`` gives the
constant mass matrix over all of ``r`` (seed eq. 1 linear in the section motion; rotating-frame
terms such as centrifugal stiffening are neglected, as in the seed). Strain energy
``1/2 int (EI w''^2 + GJ theta'^2) dy`` gives ``K = E * K_hat`` on the elastic coordinates.
Damping is classical with ratio ``zeta`` in every coupled mode:
``C = M Phi diag(2 zeta omega_i) Phi^T M`` (Phi mass-normalised), which scales as ``sqrt(E)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from flapocp.model.section import SectionProperties

#: Roots beta_n L of 1 + cos(x) cosh(x) = 0 (clamped-free beam), refined by Newton below.
_CANTILEVER_GUESSES = (1.8751, 4.6941, 7.8548, 10.9955, 14.1372, 17.2788, 20.4204, 23.5619)
#: Gauss points used for the mass and stiffness integrals: exact to rounding for 8 modes.
_MATRIX_QUADRATURE_POINTS = 96


def cantilever_roots(count: int) -> np.ndarray:
    """First ``count`` roots ``beta_n L`` of ``1 + cos x cosh x = 0``."""
    roots = []
    for guess in _CANTILEVER_GUESSES[:count]:
        x = guess
        for _ in range(50):
            # f = cos x + 1/cosh x (divided form, well scaled); f' = -sin x - tanh x / cosh x
            f = np.cos(x) + 1.0 / np.cosh(x)
            df = -np.sin(x) - np.tanh(x) / np.cosh(x)
            step = f / df
            x -= step
            if abs(step) < 1e-15:
                break
        roots.append(x)
    return np.array(roots)


def bending_shapes(y: np.ndarray, span: float, count: int) -> tuple[np.ndarray, ...]:
    """Clamped-free bending modes and derivatives at ``y``, unit tip value.

    Returns ``(W, W', W'')`` with shape ``(count, len(y))``. Written in the numerically stable
    form ``cos x - cosh x + sigma (sinh x - sin x)`` with the large exponentials cancelled.
    """
    roots = cantilever_roots(count)
    shapes = np.zeros((3, count, y.size))
    for n, beta_l in enumerate(roots):
        beta = beta_l / span
        x = beta * y
        sigma = (np.cosh(beta_l) + np.cos(beta_l)) / (np.sinh(beta_l) + np.sin(beta_l))
        # cosh x - sigma sinh x = 1/2 [(1 - sigma) e^x + (1 + sigma) e^-x], with 1 - sigma small
        one_minus_sigma = (np.sin(beta_l) - np.cos(beta_l) - np.exp(-beta_l)) / (
            np.sinh(beta_l) + np.sin(beta_l)
        )
        ex_pos = 0.5 * one_minus_sigma * np.exp(x)
        ex_neg = 0.5 * (1.0 + sigma) * np.exp(-x)
        hyper = ex_pos + ex_neg  # cosh x - sigma sinh x
        hyper_d = ex_pos - ex_neg  # d/dx of the above
        value = np.cos(x) - sigma * np.sin(x) - hyper
        first = (-np.sin(x) - sigma * np.cos(x) - hyper_d) * beta
        second = (-np.cos(x) + sigma * np.sin(x) - hyper) * beta**2
        tip = np.cos(beta_l) - sigma * np.sin(beta_l) - (
            0.5 * one_minus_sigma * np.exp(beta_l) + 0.5 * (1.0 + sigma) * np.exp(-beta_l)
        )
        shapes[:, n, :] = np.array([value, first, second]) / tip
    return shapes[0], shapes[1], shapes[2]


def torsion_shapes(y: np.ndarray, span: float, count: int) -> tuple[np.ndarray, np.ndarray]:
    """Clamped-free torsion modes ``sin((2n-1) pi y / 2L)`` and derivatives, unit tip value."""
    n = np.arange(1, count + 1)[:, None]
    k = (2 * n - 1) * np.pi / (2.0 * span)
    tip = np.sin(k * span)
    return np.sin(k * y) / tip, k * np.cos(k * y) / tip


def gauss_points(count: int, span: float) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre points and weights on ``[0, span]``."""
    nodes, weights = np.polynomial.legendre.leggauss(count)
    return 0.5 * span * (nodes + 1.0), 0.5 * span * weights


@dataclass(frozen=True)
class ShapeFunctions:
    """Section motion per generalised coordinate at a set of span stations."""

    #: y of the stations, m
    y: np.ndarray
    #: d xi / d r at each station, shape (n_r, n_y)
    plunge: np.ndarray
    #: d theta / d r at each station, shape (n_r, n_y)
    pitch: np.ndarray


def shape_functions(
    y: np.ndarray, span: float, bending_modes: int, torsion_modes: int, plunge_shape: str
) -> ShapeFunctions:
    """Rows of ``xi = plunge^T r`` and ``theta = pitch^T r`` at stations ``y``.

    ``plunge_shape`` is ``"flap"`` (``s(y) = y``) or ``"heave"`` (``s(y) = 1``).
    """
    n_r = 2 + bending_modes + torsion_modes
    plunge = np.zeros((n_r, y.size))
    pitch = np.zeros((n_r, y.size))
    plunge[0] = y if plunge_shape == "flap" else 1.0
    pitch[1] = 1.0
    if bending_modes:
        plunge[2 : 2 + bending_modes] = bending_shapes(y, span, bending_modes)[0]
    if torsion_modes:
        pitch[2 + bending_modes :] = torsion_shapes(y, span, torsion_modes)[0]
    return ShapeFunctions(y=y, plunge=plunge, pitch=pitch)


@dataclass(frozen=True)
class StructuralMatrices:
    """Mass over all coordinates; stiffness and damping over the elastic ones."""

    #: mass matrix over r, kg m^2 / kg m / kg (mixed units per coordinate)
    mass: np.ndarray
    #: elastic stiffness per unit Young's modulus, K = E * stiffness_per_e
    stiffness_per_e: np.ndarray
    #: elastic damping per sqrt(Young's modulus), C = sqrt(E) * damping_per_sqrt_e
    damping_per_sqrt_e: np.ndarray
    #: natural circular frequencies of the coupled elastic modes per sqrt(E), rad/s/sqrt(Pa)
    coupled_omega_per_sqrt_e: np.ndarray
    bending_modes: int
    torsion_modes: int

    @property
    def elastic_count(self) -> int:
        """Number of elastic coordinates."""
        return self.bending_modes + self.torsion_modes


def structural_matrices(
    section: SectionProperties,
    span: float,
    bending_modes: int,
    torsion_modes: int,
    damping_ratio: float,
    plunge_shape: str = "flap",
    flexible: bool = True,
) -> StructuralMatrices:
    """Galerkin mass, stiffness and damping matrices (module docstring)."""
    if not flexible:
        bending_modes = torsion_modes = 0
    y, w = gauss_points(_MATRIX_QUADRATURE_POINTS, span)
    shapes = shape_functions(y, span, bending_modes, torsion_modes, plunge_shape)
    m, x_ec, i_p = (
        section.mass_per_length,
        section.mass_axis_offset,
        section.polar_inertia_per_length,
    )
    nx, nt = shapes.plunge * w, shapes.pitch * w
    mass = m * nx @ shapes.plunge.T + m * x_ec * (nx @ shapes.pitch.T + nt @ shapes.plunge.T)
    mass += i_p * nt @ shapes.pitch.T
    n_e = bending_modes + torsion_modes
    stiffness = np.zeros((n_e, n_e))
    if bending_modes:
        curvature = bending_shapes(y, span, bending_modes)[2]
        stiffness[:bending_modes, :bending_modes] = section.bending_inertia * (curvature * w) @ curvature.T
    if torsion_modes:
        rate = torsion_shapes(y, span, torsion_modes)[1]
        stiffness[bending_modes:, bending_modes:] = section.torsion_constant_per_e * (rate * w) @ rate.T
    damping = np.zeros((n_e, n_e))
    omega = np.zeros(n_e)
    if n_e:
        mass_e = mass[2:, 2:]
        omega, damping = _classical_damping(mass_e, stiffness, damping_ratio)
    return StructuralMatrices(
        mass=mass,
        stiffness_per_e=stiffness,
        damping_per_sqrt_e=damping,
        coupled_omega_per_sqrt_e=omega,
        bending_modes=bending_modes,
        torsion_modes=torsion_modes,
    )


def _classical_damping(
    mass: np.ndarray, stiffness: np.ndarray, damping_ratio: float
) -> tuple[np.ndarray, np.ndarray]:
    """Coupled natural frequencies and the damping matrix with ratio zeta in every mode."""
    chol = np.linalg.cholesky(mass)
    chol_inv = np.linalg.inv(chol)
    eigenvalues, vectors = np.linalg.eigh(chol_inv @ stiffness @ chol_inv.T)
    order = np.argsort(eigenvalues)
    omega = np.sqrt(np.maximum(eigenvalues[order], 0.0))
    modes = chol_inv.T @ vectors[:, order]  # mass-normalised: modes^T M modes = I
    weighted = mass @ modes
    damping = weighted @ np.diag(2.0 * damping_ratio * omega) @ weighted.T
    return omega, 0.5 * (damping + damping.T)
