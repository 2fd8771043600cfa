"""The README's examples run as written, and its quickstart matches what CI runs."""

import re
import tomllib
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
README = (REPO / "README.md").read_text(encoding="utf-8")


def test_python_usage_example_runs(monkeypatch, capsys):
    block = re.findall(r"```python\n(.*?)```", README, re.S)[0]
    monkeypatch.chdir(REPO)
    exec(compile(block, "README.md", "exec"), {})
    assert "wheel_speed" in capsys.readouterr().out  # the validation report was printed


def test_ci_runs_exactly_the_readme_test_command():
    quickstart = re.search(r"## Quickstart.*?```bash\n(.*?)```", README, re.S).group(1).strip().splitlines()
    assert len(quickstart) == 2
    ci = (REPO / ".ci" / "run").read_text(encoding="utf-8")
    assert quickstart[1] in ci.splitlines()


def test_routine_example_runs(monkeypatch):
    (block,) = [b for b in re.findall(r"```python\n(.*?)```", README, re.S) if "plan_routine" in b]
    monkeypatch.chdir(REPO)
    namespace: dict = {}
    exec(compile("import basebot_plan as bp\n" + block, "README.md", "exec"), namespace)
    assert namespace["plan"].feasible and namespace["log"].settled


def test_routine_file_example_is_a_valid_routine():
    from basebot_plan.plan.routine_file import routine_from_mapping

    (block,) = [b for b in re.findall(r"```toml\n(.*?)```", README, re.S) if "[[actions]]" in b]
    routine = routine_from_mapping(tomllib.loads(block), "README.md")
    assert [type(a).__name__ for a in routine.actions] == ["Shoot", "Intake", "Park"]
