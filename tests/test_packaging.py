"""A built wheel is a working install (issue 10): it holds the problem files and declares its imports.

The wheel is built from a copy of the source tree (so no build/ or egg-info lands in the working
tree, and no stale build/lib file slips into the wheel) and installed, not editable, into a fresh
venv that sees this environment's site-packages for its dependencies but neither the repository nor
the editable install's finder (a .pth path line adds a directory without running its .pth files).
"""

from __future__ import annotations

import ast
import importlib.util
import json
import os
import re
import shutil
import subprocess
import sys
import venv
import zipfile
from importlib.metadata import packages_distributions
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
PROBLEMS = REPO / "problems"
PACKAGE = REPO / "basebot_plan"
IN_WHEEL = "basebot_plan/_problems"  # where pyproject.toml maps problems/

_TOP_LEVEL_SKIP = {".git", ".venv", "build", "dist", "out"}
_SKIP_ANYWHERE = {"__pycache__", ".pytest_cache", ".hypothesis", ".ruff_cache", ".ipynb_checkpoints"}


def _ignore(directory: str, names: list[str]) -> set[str]:
    skip = set(_SKIP_ANYWHERE) | (_TOP_LEVEL_SKIP if Path(directory) == REPO else set())
    return {n for n in names if n in skip or n.endswith(".egg-info")}


def _run(cmd: list[str], cwd: Path, env: dict[str, str] | None = None) -> str:
    proc = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, f"{cmd} exited {proc.returncode}\n{proc.stdout}\n{proc.stderr}"
    return proc.stdout


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    tmp = tmp_path_factory.mktemp("wheel")
    src = tmp / "src"
    shutil.copytree(REPO, src, ignore=_ignore)
    out = tmp / "dist"
    _run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "--no-index", "-q"]
        + ["--disable-pip-version-check", "-w", str(out), "."],
        cwd=src,
    )
    (whl,) = out.glob("basebot_plan-*.whl")
    return whl


@pytest.fixture(scope="module")
def installed(wheel, tmp_path_factory) -> Path:
    """A fresh venv with the wheel installed (not editable); returns its root."""
    env_dir = tmp_path_factory.mktemp("venv")
    venv.create(env_dir, with_pip=False, system_site_packages=False)
    python = env_dir / "bin" / "python"
    _run(
        [sys.executable, "-m", "pip", "--python", str(python), "install", "--no-deps", "--no-index", "-q"]
        + ["--disable-pip-version-check", str(wheel)],
        cwd=env_dir,
    )
    purelib = _run(
        [str(python), "-I", "-c", "import sysconfig; print(sysconfig.get_path('purelib'))"], env_dir
    )
    # The dependencies (numpy, casadi, ...) come from this environment: installing them from PyPI
    # would be slow and need the network. Plain path lines, appended after the venv's own site-packages.
    deps = [p for p in sys.path if Path(p).name in ("site-packages", "dist-packages") and Path(p).is_dir()]
    Path(purelib.strip(), "_basebot_test_deps.pth").write_text("\n".join(deps) + "\n")
    return env_dir


def test_editable_install_maps_the_problems_folder():
    """The development install (``pip install -e .``) reads the problems/ folder itself, not a copy."""
    from basebot_plan.field import DEFAULT_FIELD_PATH
    from basebot_plan.params import DEFAULT_ROBOT_PATH

    spec = importlib.util.find_spec("basebot_plan._problems")
    assert spec is not None and spec.origin is not None, "pyproject's package-dir mapping is not installed"
    assert Path(spec.origin).resolve().parent == PROBLEMS.resolve()
    assert Path(str(DEFAULT_FIELD_PATH)).resolve() == (PROBLEMS / "fields" / "decode.toml").resolve()
    assert Path(str(DEFAULT_ROBOT_PATH)).resolve() == (PROBLEMS / "robots" / "basebot.toml").resolve()


def _normalize(dist_name: str) -> str:
    return re.sub(r"[-_.]+", "-", dist_name).lower()


def test_wheel_holds_every_problem_file_and_module(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    tomls = sorted(PROBLEMS.rglob("*.toml"))
    assert tomls, "no problem files found in the repository"
    for toml in tomls:
        assert f"{IN_WHEEL}/{toml.relative_to(PROBLEMS).as_posix()}" in names
    # pyproject.toml lists the packages (package-dir cannot be combined with packages.find):
    # a subpackage missing from that list would be missing from the wheel.
    for module in sorted(PACKAGE.rglob("*.py")):
        assert f"basebot_plan/{module.relative_to(PACKAGE).as_posix()}" in names


def test_wheel_declares_every_third_party_import(wheel):
    imported = set()
    for module in PACKAGE.rglob("*.py"):
        for node in ast.walk(ast.parse(module.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                imported.update(alias.name.split(".")[0] for alias in node.names)
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                imported.add(node.module.split(".")[0])
    third_party = sorted(imported - set(sys.stdlib_module_names) - {"basebot_plan", "__future__"})
    assert "scipy" in third_party
    with zipfile.ZipFile(wheel) as zf:
        metadata = zf.read(next(n for n in zf.namelist() if n.endswith(".dist-info/METADATA"))).decode()

    def declared(extra: bool) -> set[str]:
        return {
            _normalize(re.match(r"Requires-Dist:\s*([A-Za-z0-9._-]+)", line).group(1))
            for line in metadata.splitlines()
            if line.startswith("Requires-Dist:") and ('extra == "wpilog"' in line) == extra
        }

    required, wpilog_extra = declared(False), declared(True)
    dists = packages_distributions()
    for name in third_party:
        candidates = {_normalize(d) for d in dists.get(name, [name])}
        # wpiutil and wpimath are imported lazily by export_wpilog, from the optional "wpilog" extra
        allowed = required | (wpilog_extra if name in ("wpiutil", "wpimath") else set())
        assert candidates & allowed, f"{name} is imported but not in pyproject's dependencies"


_CHECK = """
import json
import basebot_plan as bp
from basebot_plan.field import DEFAULT_FIELD_PATH
from basebot_plan.params import DEFAULT_ROBOT_PATH, RobotParams, load_robot

print(json.dumps({
    "package": bp.__file__,
    "field_file": str(DEFAULT_FIELD_PATH),
    "robot_file": str(DEFAULT_ROBOT_PATH),
    "field": bp.load_field().name,
    "robot_is_default": load_robot(DEFAULT_ROBOT_PATH) == RobotParams(),
    "routine": bp.load_routine().name,
}))
"""


def test_wheel_install_finds_its_problem_files(installed, tmp_path):
    from basebot_plan.field import load_field

    env = {k: v for k, v in os.environ.items() if not k.startswith("PYTHON")}
    # -I: no PYTHONPATH, no user site, and not the current directory on sys.path; cwd is outside the repo.
    out = json.loads(_run([str(installed / "bin" / "python"), "-I", "-c", _CHECK], tmp_path, env))
    root = installed.resolve()
    for key in ("package", "field_file", "robot_file"):
        assert Path(out[key]).resolve().is_relative_to(root), (key, out[key])
    assert Path(out["field_file"]).is_file() and Path(out["robot_file"]).is_file()
    assert out["field"] == load_field().name
    assert out["robot_is_default"]

    result = json.loads(
        _run([str(installed / "bin" / "basebot-plan"), "feasibility", "--json"], tmp_path, env)
    )
    assert 0.0 < result["feasible_fraction"] < 1.0
    from basebot_plan.routines.routine_file import load_routine

    assert out["routine"] == load_routine().name  # the default routine ships in the wheel
    plan = json.loads(_run([str(installed / "bin" / "basebot-plan"), "plan", "--json"], tmp_path, env))
    assert plan["feasible"] and plan["name"] == out["routine"]
