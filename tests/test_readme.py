"""The README's examples run as written, and its quickstart matches what CI runs."""

import math
import os
import re
import shutil
import subprocess
import sys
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
    from basebot_plan.routines.routine_file import routine_from_mapping

    (block,) = [b for b in re.findall(r"```toml\n(.*?)```", README, re.S) if "[[actions]]" in b]
    routine = routine_from_mapping(tomllib.loads(block), "README.md")
    assert [type(a).__name__ for a in routine.actions] == ["Shoot", "Intake", "Park"]


# --- every command of the README's ```bash blocks, run as written (issue: the first hour of a new user) ---

# The quickstart's two lines set up a fresh clone; they are not run here, and why:
NOT_RUN = {
    'python3 -m venv .venv && .venv/bin/pip install -q -e ".[dev]" && .venv/bin/basebot-plan plan': (
        "makes a venv and installs the package (network, minutes); its last command, `basebot-plan plan`, "
        "is the first command of Usage, run below"
    ),
    'python3 -m venv .venv && .venv/bin/pip install -q -e ".[dev]" && .venv/bin/python -m pytest': (
        "runs this whole suite; CI runs exactly this line (test_ci_runs_exactly_the_readme_test_command)"
    ),
}
# Run with an option added, and why (the command is otherwise as written):
QUICKER = {"basebot-plan bench": ("--repeats", "1")}  # one timed repeat per case instead of 20 (2 min)


def readme_commands() -> list[str]:
    """Every command of the ```bash blocks, in order: comments removed, comment-only lines dropped."""
    commands = []
    for block in re.findall(r"```bash\n(.*?)```", README, re.S):
        for line in block.splitlines():
            command = re.sub(r"\s+#.*$", "", line).strip()
            if command and not command.startswith("#"):
                commands.append(command)
    return commands


def user_folder(tmp_path: Path) -> Path:
    """A folder laid out as the README's commands expect: the repository's problems/, and the tuning
    files a team copies off its robot, here the sample files of tests/data (made by the simulator)."""
    data = REPO / "tests" / "data"
    (tmp_path / "problems").symlink_to(REPO / "problems")
    for kind in ("forward", "lateral", "angular"):
        (tmp_path / f"{kind}-ramp").mkdir()
        shutil.copyfile(data / f"sim-{kind}-ramp.json", tmp_path / f"{kind}-ramp" / "1734000000000.json")
    shutil.copyfile(data / "sim-forward-ramp.json", tmp_path / "forward-ramp.json")
    logs = tmp_path / "RoadRunner" / "logs"
    logs.mkdir(parents=True)
    shutil.copyfile(data / "sim_follow_rev0.log", logs / "2026_12_12__10_00_00.log")
    shutil.copyfile(REPO / "problems" / "robots" / "basebot.toml", tmp_path / "my-robot.toml")
    ta = [0.25 + 0.1 * i for i in range(40)]  # the reference's Limelight curve (eq. 21), measured exactly
    rows = "".join(f"{t!r},{0.2273 * math.exp(-0.868 * t) + 0.49!r}\n" for t in ta)
    (tmp_path / "shots.csv").write_text("ta_percent,speed\n" + rows)
    return tmp_path


def test_every_readme_command_exits_0(tmp_path):
    commands = readme_commands()
    assert set(NOT_RUN) <= set(commands), "a command NOT_RUN explains is no longer in the README"
    assert set(QUICKER) <= set(commands)
    folder = user_folder(tmp_path)
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"}
    failures, ran = [], []
    for command in commands:
        if command in NOT_RUN:
            continue
        full = " ".join([command, *QUICKER.get(command, ())])
        done = subprocess.run(
            ["bash", "-c", full], cwd=folder, env=env, capture_output=True, text=True, timeout=600
        )
        ran.append(command)
        if done.returncode != 0:
            failures.append(f"{full}: exit {done.returncode}\n{done.stdout[-800:]}{done.stderr[-800:]}")
        if command == "basebot-plan bench":
            from basebot_plan.bench import CASES

            missing = [c.name for c in CASES if c.name not in done.stdout]
            assert not missing, f"bench cases that did not run: {missing}"
    assert not failures, "\n\n".join(failures)
    # The README shows 30 commands today: a parser that lost most of them would run few.
    assert len(ran) + len(NOT_RUN) == len(commands) and len(ran) >= 25
    written = {"plan.png", "plan.html", "plan.csv", "RedAutoPedro.java", "RedAutoRR.java", "plan.wpilog"}
    written |= {"map.png", "path.png", "tuned.toml", "forward.png"}
    assert written <= {p.name for p in folder.iterdir()}
