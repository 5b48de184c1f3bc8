"""How often one model build enters each file of flapocp/model/ (issue #25, deliverable 5).

An *entry* is a Python call whose callee is defined in a model/ file and whose caller is in
another file: followed call by call, a build that passes through each component once enters each
file a few times; one that returns to the same file again and again re-enters it. Run
``python benchmarks/model_entries.py [problem ...]``; it prints one line per problem and file.
"""

from __future__ import annotations

import sys
from collections import Counter
from pathlib import Path

import flapocp
from flapocp.model.dynamics import build_model

MODEL_DIR = Path(flapocp.__file__).parent / "model"
#: named problems measured by default: quasi-steady flexible, Theodorsen, finite span, collocated
DEFAULT = ("bird_scale_flexible_max_efficiency", "bird_scale_max_efficiency_unsteady",
           "bird_scale_free_collocated_max_efficiency")


def model_entries(problem) -> tuple[Counter, Counter]:
    """``({model/ file: entries}, {model/ file: calls})`` of one ``build_model(problem)``: calls
    count every Python call of a function defined in the file, entries only those from another file."""
    counts: Counter = Counter()
    calls: Counter = Counter()

    def profile(frame, event, arg):
        if event != "call":
            return
        callee = Path(frame.f_code.co_filename)
        caller = frame.f_back.f_code.co_filename if frame.f_back else ""
        if not callee.is_relative_to(MODEL_DIR) or frame.f_code.co_name.startswith("<"):
            return
        calls[str(callee.relative_to(MODEL_DIR))] += 1
        if str(callee) != caller:
            counts[str(callee.relative_to(MODEL_DIR))] += 1

    sys.setprofile(profile)
    try:
        build_model(problem)
    finally:
        sys.setprofile(None)
    return counts, calls


if __name__ == "__main__":
    for name in sys.argv[1:] or DEFAULT:
        counts, calls = model_entries(flapocp.load(name))
        print(f"{name}\n  entries: " + ", ".join(f"{f} {n}" for f, n in sorted(counts.items()))
              + f" (total {sum(counts.values())})\n  calls:   " + ", ".join(f"{f} {n}" for f, n in sorted(calls.items()))
              + f" (total {sum(calls.values())})")
