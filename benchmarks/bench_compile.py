"""``solver.compile`` measured: -O levels, and solves with a cold cache, a warm cache and without.

```bash
python benchmarks/bench_compile.py levels                    # gcc time vs mapped eval, -O0/-O1/-O2
python benchmarks/bench_compile.py solves [--aero theodorsen] [--problem NAME] [--repeats 3]
python benchmarks/bench_compile.py cli [--repeats 5]         # whole `flapocp solve` process
```

Every solve runs in a fresh process (a compiled library, once loaded, stays loaded), the arms
interleaved within each repeat so they see the same machine state; ``cold`` starts from an empty
cache directory, ``warm`` re-uses the one ``cold`` filled. Prints medians (docs/performance.md,
"Compiled interval derivatives").
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

FLAGSHIP = "bird_scale_flexible_max_efficiency"
KEYS = ("iterations", "ipopt_time_s", "function_evaluation_s", "construction_s")


def _overrides(aero: str | None, compile_code: bool) -> dict:
    """The benchmark problem's overrides: no 2N check, the arm's ``solver.compile``."""
    over = {"discretization.refinement_check": False, "solver.compile": compile_code}
    return {**over, "aero.model": aero} if aero else over


def one(problem: str, aero: str | None, compile_code: bool) -> None:
    """One solve in this process; prints its JSON line."""
    from flapocp.api import solve
    from flapocp.spec import load_problem

    spec = load_problem(problem, _overrides(aero, compile_code))
    start = time.perf_counter()
    solution = solve(spec, workers=1)
    wall = time.perf_counter() - start
    print(json.dumps({"wall_s": wall, "objective": solution.objective["value"],
                      **{key: solution.solver[key] for key in KEYS}}))


def _load() -> str:
    return f"{os.getloadavg()[0]:.2f}"


def solves(problem: str, aero: str | None, repeats: int) -> None:
    """Off / cold / warm, each a fresh process, ``repeats`` times; a table of medians."""
    rows: dict[str, list[dict]] = {"off": [], "cold": [], "warm": []}
    loads = []
    for _ in range(repeats):
        with tempfile.TemporaryDirectory(prefix="flapocp-cache-") as cache:
            for arm in rows:
                loads.append(_load())
                command = [sys.executable, __file__, "one", "--problem", problem, "--compile", str(arm != "off")]
                command += ["--aero", aero] if aero else []
                out = subprocess.run(command, env={**os.environ, "FLAPOCP_CACHE_DIR": cache}, check=True,
                                     capture_output=True, text=True).stdout
                rows[arm].append(json.loads(out.strip().splitlines()[-1]))
    print(f"{problem}{' aero.model=' + aero if aero else ''}: medians of {repeats}, load averages {' '.join(loads)}")
    reference = rows["off"][0]["objective"]
    print("| arm | wall s | IPOPT s | function evaluation s | construction s | iterations | objective | max rel. diff |")
    print("|---|---|---|---|---|---|---|---|")
    for arm, runs in rows.items():
        med = {key: statistics.median(run[key] for run in runs) for key in ("wall_s", *KEYS)}
        diff = max(abs(run["objective"] - reference) / abs(reference) for run in runs)
        print(f"| {arm} | {med['wall_s']:.3f} | {med['ipopt_time_s']:.3f} | {med['function_evaluation_s']:.3f} | "
              f"{med['construction_s']:.3f} | {med['iterations']:.0f} | {runs[0]['objective']:.10f} | {diff:.1e} |")


def cli(repeats: int) -> None:
    """Whole ``flapocp solve`` processes: a warm cache vs ``solver.compile`` false, interleaved."""
    base = [sys.executable, "-m", "flapocp", "solve", FLAGSHIP, "--set", "discretization.refinement_check=false"]
    times: dict[str, list[float]] = {"off": [], "warm": []}
    loads = []
    with tempfile.TemporaryDirectory(prefix="flapocp-cache-") as cache:
        env = {**os.environ, "FLAPOCP_CACHE_DIR": cache}
        subprocess.run([*base, "--set", "solver.compile=true"], env=env, check=True, capture_output=True)  # fill it
        for _ in range(repeats):
            for arm in times:
                loads.append(_load())
                extra = ["--set", "solver.compile=true"] if arm == "warm" else []
                start = time.perf_counter()
                subprocess.run([*base, *extra], env=env, check=True, capture_output=True)
                times[arm].append(time.perf_counter() - start)
    print(f"flapocp solve {FLAGSHIP} (2N check off), whole process: medians of {repeats}, loads {' '.join(loads)}")
    for arm, values in times.items():
        print(f"  {arm}: {statistics.median(values):.3f} s  ({' '.join(f'{v:.2f}' for v in values)})")


def levels() -> None:
    """gcc time and mapped (N = 40) evaluation time of the flagship's interval Functions per -O level."""
    import casadi as ca

    from flapocp.model.dynamics import build_model
    from flapocp.ocp.derivatives import family_derivatives
    from flapocp.ocp.interval_rows import orbit_interval_rows
    from flapocp.ocp.layout import decision_parameters
    from flapocp.ocp.nlp import build_nlp
    from flapocp.spec import load_problem

    problem = load_problem(FLAGSHIP, _overrides(None, False))
    nlp = build_nlp(problem, build_model(problem))
    blocks = orbit_interval_rows(nlp.transcription, decision_parameters(problem, nlp.model.parameters))
    jac, hess, _, _ = family_derivatives(blocks, nlp.v.numel())
    rng, n = np.random.default_rng(0), blocks.intervals
    print(f"load average {_load()}; mapped over N = {n}, median of 5 x 60 calls")
    with tempfile.TemporaryDirectory() as work:
        for fn in (blocks.function, jac, hess):
            args = [np.tile(rng.random(fn.size_in(i)), (1, n)) for i in range(fn.n_in())]

            def per_call(mapped: ca.Function) -> float:
                samples = []
                for _ in range(5):
                    start = time.perf_counter()
                    for _ in range(60):
                        mapped(*args)
                    samples.append((time.perf_counter() - start) / 60)
                return statistics.median(samples) * 1e3

            generator = ca.CodeGenerator(f"{fn.name()}.c", {"with_header": False})
            generator.add(fn)
            generator.generate(work + os.sep)
            print(f"{fn.name()} ({fn.n_instructions()} instructions): VM {per_call(fn.map(n)):.2f} ms")
            for level in ("-O0", "-O1", "-O2"):
                library = os.path.join(work, f"{fn.name()}{level}.so")
                start = time.perf_counter()
                subprocess.run(["cc", level, "-fPIC", "-shared", os.path.join(work, f"{fn.name()}.c"), "-o", library,
                                "-lm"], check=True)
                compile_s = time.perf_counter() - start
                mapped = ca.external(fn.name(), library).map(n)
                print(f"  {level}: compile {compile_s:.2f} s, call {per_call(mapped):.2f} ms")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("what", choices=("levels", "solves", "cli", "one"))
    parser.add_argument("--problem", default=FLAGSHIP)
    parser.add_argument("--aero", default=None)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--compile", default="False")
    args = parser.parse_args()
    if args.what == "one":
        one(args.problem, args.aero, args.compile == "True")
    elif args.what == "solves":
        solves(args.problem, args.aero, args.repeats)
    elif args.what == "cli":
        cli(args.repeats)
    else:
        levels()


if __name__ == "__main__":
    main()
