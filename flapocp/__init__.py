"""flapocp: optimal periodic flapping of a flexible bird-scale wing.

The wing's dynamics are written symbolically in CasADi (``flapocp.model``), one flapping
cycle is transcribed by direct collocation (``flapocp.ocp``) and solved with IPOPT.
"""

__version__ = "0.1.0"
