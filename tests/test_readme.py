"""The README's quick start runs as written, and its set-up commands match CI."""
import importlib.util
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def test_quick_start_executes():
    blocks = re.findall(r"```python\n(.*?)```", README, flags=re.DOTALL)
    assert blocks, "README has no python block"
    exec(compile(blocks[0], "README.md", "exec"), {})  # noqa: S102 -- running the README is the test


def test_ci_runs_the_readme_test_command():
    bash = re.findall(r"```bash\n(.*?)```", README, flags=re.DOTALL)
    test_command = next(b.strip() for b in bash if "pytest" in b)
    assert test_command in (ROOT / ".ci" / "run").read_text()


def _benchmark(name: str):
    """benchmarks/<name>.py as a module (its README generator; the peers it times are imported only when it runs)."""
    spec = importlib.util.spec_from_file_location(f"bench_{name}", ROOT / "benchmarks" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


def _block(start: str, end: str) -> str:
    assert start in README, f"the README has no {start}"
    return README.split(start)[1].split(end)[0].strip()


def test_benchmark_headline_is_cut_from_the_recorded_run():
    peers = _benchmark("peers")
    block = _block(peers.README_START, peers.README_END)
    recorded = (ROOT / "benchmarks" / "results" / "peers.md").read_text()
    assert block == peers.readme_headline(recorded)
    rows = [line for line in block.splitlines() if line.startswith("| random ")]
    assert rows and all(line in recorded.splitlines() for line in rows)
    # The full tables live on the docs page, which includes the recorded run.
    assert "{include} ../../benchmarks/results/peers.md" in (ROOT / "docs" / "benchmarks" / "peers.md").read_text()


def test_shortest_path_headline_is_cut_from_the_recorded_run():
    shortest = _benchmark("shortest_path")
    block = _block(shortest.README_START, shortest.README_END)
    recorded = (ROOT / "benchmarks" / "results" / "shortest_path.md").read_text()
    assert block == shortest.readme_headline(recorded)
    assert block.count("\n### ") == 1 and all(
        line in recorded.splitlines() for line in block.splitlines() if line.startswith("| ")
    )


def test_set_up_times_are_the_recorded_runs():
    from uavplan.cli import RUN_TIMES
    from uavplan.experiments.claims import load_claims, run_times_line

    section = README.split("## Set-up on a fresh machine")[1].split("\n## ")[0]
    assert RUN_TIMES[0] in section, "the set-up section lost its generated times"
    results = ROOT / "docs" / "results"
    line = run_times_line(load_claims(results / "claims.json"), load_claims(results / "claims-quick.json"))
    assert _block(*RUN_TIMES) == line


def test_the_readme_is_a_guide_of_a_few_screens():
    assert len(README.splitlines()) <= 200
    assert "../shared/paper" not in README and "Improved A\\*-based UAV path planning" in README


def test_every_reliability_promise_names_tests_that_exist():
    section = README.split("## Reliability")[1].split("\n## ")[0]
    named = re.findall(r"`(tests/[\w/]+\.py)(?:::(\w+))?`", section)
    assert len(named) >= 6, named
    for file, test in named:
        text = (ROOT / file).read_text()
        assert not test or f"def {test}(" in text, f"{file}::{test} does not exist"
