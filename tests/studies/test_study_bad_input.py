"""Bad input to the study entry points (``python -m flapocp.studies.<name>``, ``benchmarks/run.py``):
one line naming the option and what it allows, exit 2, before anything is solved or written."""

from __future__ import annotations

import importlib
import importlib.util
from pathlib import Path

import pytest

RESULTS = Path(__file__).resolve().parents[2] / "results"
BENCHMARKS = Path(__file__).resolve().parents[2] / "benchmarks"

#: (study, arguments, words the error line names); FILE is a file, NEW a folder not yet made.
CASES = [
    ("aero_comparison", ["--problems", "nope", "--out", "NEW"], "--problems"),
    ("aero_comparison", ["--problems", ",", "--out", "NEW"], "--problems"),
    ("aero_comparison", ["--out", "FILE/sub"], "--out"),
    ("figures", ["--only", "fig3", "--out", "FILE"], "--out"),
    ("flight_stability", ["--quick", "--out", "FILE/sub"], "--out"),
    ("plunge_2d", ["--out", "FILE/sub"], "--out"),
    ("robustness", ["--count", "0", "--out", "NEW"], "--count"),
    ("robustness", ["--workers", "0", "--out", "NEW"], "--workers"),
    ("robustness", ["--count", "1", "--out", "FILE"], "--out"),
    ("robustness", ["--seed", "-1", "--out", "NEW"], "--seed"),
    ("stability_map", ["--out", "FILE/sub"], "--out"),
    ("stiffness", ["--quick", "--workers", "-1", "--out", "NEW"], "--workers"),
    ("stiffness", ["--quick", "--out", "FILE/sub"], "--out"),
    ("stiffness_claim", ["--workers", "0", "--out", "NEW"], "--workers"),
    ("stiffness_claim", ["--out", "FILE/sub"], "--out"),
    ("strouhal_optimum", ["--quick", "--out", "FILE/sub"], "--out"),
    ("uvlm_comparison", ["--out", "FILE"], "--out"),
    ("uvlm_comparison", ["--flexible", "--out", "FILE/sub"], "--out"),
    ("uvlm_strips", ["--out", str(RESULTS), "--set", "aero.strips=-1"], "aero.strips"),
    ("uvlm_strips", ["--out", str(RESULTS), "--set", "nope.key=1"], "nope"),
    ("benchmarks/run.py", ["--repeats", "0", "--out", "NEW"], "--repeats"),
    ("benchmarks/run.py", ["--sections", ",", "--out", "NEW"], "--sections"),
    ("benchmarks/run.py", ["--sections", "split", "--out", "FILE/sub"], "--out"),
]


def _main(study: str, monkeypatch: pytest.MonkeyPatch):
    if study == "benchmarks/run.py":  # a script beside its bench_* modules, not a package
        monkeypatch.syspath_prepend(str(BENCHMARKS))
        spec = importlib.util.spec_from_file_location("benchmarks_run", BENCHMARKS / "run.py")
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        return module.main
    return importlib.import_module(f"flapocp.studies.{study}").main


@pytest.mark.parametrize("study, argv, names", CASES, ids=[f"{s}:{' '.join(a[:2])}" for s, a, _ in CASES])
def test_bad_input_is_one_line_and_exit_2(study: str, argv: list[str], names: str, tmp_path: Path,
                                          monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "FILE").write_text("not a folder\n")
    monkeypatch.chdir(tmp_path)  # a default --out would land here, not in the repository
    main = _main(study, monkeypatch)
    with pytest.raises(SystemExit) as exit_info:
        main(argv)
    assert exit_info.value.code == 2
    last = capsys.readouterr().err.strip().splitlines()[-1]
    assert "error:" in last and names in last and "Traceback" not in last
    assert sorted(p.name for p in tmp_path.iterdir()) == ["FILE"]  # nothing written
