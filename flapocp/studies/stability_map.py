"""Stability map of the bird-scale flexible wing, in the seed's Fig. 6 set-up.

    python -m flapocp.studies.stability_map [--out results]

Floquet spectral radius (with lift, drag and thrust) against the Strouhal number for
E = 0.01, 0.05, 0.1 and 0.5 GPa (the seed's curves) and 0.02 GPa (which brackets the stability
boundary in E between 0.01 and 0.02 GPa): ``bird_scale_flexible`` (V = 6 m/s, alpha_s = 0.7, phi_A = 0.6,
theta0 = 0.3, thetaA = 0.1, 2 % modal damping) at f = 1-8 Hz, i.e. St = 0.05-0.4. Writes
``stability_map.csv`` and ``stability_map.png`` (the machinery of ``studies.figures.figure6``).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from flapocp.studies import unwritable_out
from flapocp.studies.figures import figure6

#: f = 1-8 Hz: St = f phi_A b / V = 0.05-0.4 for the reference wing.
FREQUENCIES_HZ = np.linspace(1.0, 8.0, 36)
#: Young's moduli (Pa) of the curves.
YOUNGS_MODULI_PA = (1e7, 2e7, 5e7, 1e8, 5e8)


def main(argv: list[str] | None = None) -> int:
    """Write the map and print its one-line summary."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("results"), metavar="DIR",
                        help="write the study's files in this folder (default: results)")
    args = parser.parse_args(argv)
    if (reason := unwritable_out(args.out)) is not None:
        parser.error(str(reason))
    print(figure6(args.out, frequencies=FREQUENCIES_HZ, youngs_moduli=YOUNGS_MODULI_PA, name="stability_map"))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
