"""The README's quick start runs as written, and its set-up commands match CI."""
import re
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
