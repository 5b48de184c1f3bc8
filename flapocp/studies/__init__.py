"""Studies built on single solves: regression checks, sweeps, Pareto fronts, executors."""
