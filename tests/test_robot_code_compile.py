"""Every Java export (3 formats) of every shipped routine (6 today), for both alliances, 36 files,
compiles with javac against signature stubs of the APIs it targets (tests/java_stubs/: the FTC SDK
11.0, RoadRunner 1.0.1 with road-runner-ftc 0.1.25 and the quickstart's MecanumDrive, Pedro Pathing
2.1.1 with its quickstart's Constants), as a team drops it into TeamCode: package line, imports, the
class named after its file. So do the README's export commands, run as written, and the exports into
another package. One javac run compiles them all (javac's start-up is most of its time)."""

import re
import shlex

import pytest
from robot_code_plans import ALLIANCES, README, ROUTINES, class_stem, javac, shipped_plan

from basebot_plan.cli import main
from basebot_plan.robot_code.java_names import DEFAULT_PACKAGE
from basebot_plan.robot_code.pedro import export_pedro
from basebot_plan.robot_code.roadrunner import export_roadrunner

FORMATS = {
    "Pedro": lambda plan, path, **kw: export_pedro(plan, path, allow_infeasible=True, **kw),
    "RR": lambda plan, path, **kw: export_roadrunner(plan, path, allow_infeasible=True, **kw),
    "Replay": lambda plan, path, **kw: export_roadrunner(
        plan, path, form="sampled", allow_infeasible=True, **kw
    ),
}
OTHER_PACKAGE = "org.firstinspires.ftc.teamcode.auto"


def _readme_export_commands() -> list[str]:
    return [
        line.split("#")[0].strip()
        for line in README.splitlines()
        if line.startswith("basebot-plan export") and ".java" in line
    ]


@pytest.fixture(scope="module")
def compiled(tmp_path_factory):
    """``(routine files, other-package files, README files, classes folder, javac's result)``."""
    root = tmp_path_factory.mktemp("java")
    src = root / "src"
    src.mkdir()
    routine_files = []
    for routine in ROUTINES:
        for alliance in ALLIANCES:
            plan = shipped_plan(routine, alliance)
            for suffix, export in FORMATS.items():
                path = src / f"{class_stem(routine, alliance)}{suffix}.java"
                export(plan, path)
                routine_files.append(path)
    other = []
    for suffix, export in FORMATS.items():
        other.append(src / f"Other{suffix}.java")
        export(shipped_plan(ROUTINES[0], "red"), other[-1], package=OTHER_PACKAGE)
    readme = root / "readme"
    readme.mkdir()
    with pytest.MonkeyPatch.context() as patch:
        patch.chdir(readme)
        for command in _readme_export_commands():
            assert main(shlex.split(command)[1:]) == 0, command
    readme_files = sorted(readme.glob("*.java"))
    done = javac([*routine_files, *other, *readme_files], root / "classes")
    return routine_files, other, readme_files, root / "classes", done


def _class_file(classes, source_path):
    package = re.search(r"^package ([\w.]+);", source_path.read_text(encoding="utf-8"), re.M).group(1)
    return classes.joinpath(*package.split("."), source_path.stem + ".class")


def test_every_export_of_every_shipped_routine_compiles(compiled):
    files, _, _, classes, done = compiled
    assert done.returncode == 0, done.stderr[-6000:]
    assert len(files) == len(ROUTINES) * len(ALLIANCES) * len(FORMATS) >= 36
    missing = [f.name for f in files if not _class_file(classes, f).is_file()]
    assert not missing, missing
    for f in files:
        assert f.read_text(encoding="utf-8").startswith(f"package {DEFAULT_PACKAGE};\n")


def test_another_package_compiles_there(compiled):
    _, other, _, classes, done = compiled
    assert done.returncode == 0, done.stderr[-4000:]
    for f in other:
        assert f"package {OTHER_PACKAGE};" in f.read_text(encoding="utf-8")
        assert _class_file(classes, f).relative_to(classes).parts[:4] == (
            "org",
            "firstinspires",
            "ftc",
            "teamcode",
        )
        assert _class_file(classes, f).parent.name == "auto" and _class_file(classes, f).is_file()


def test_the_readme_export_commands_write_distinct_files_that_compile(compiled):
    _, _, files, classes, done = compiled
    commands = _readme_export_commands()
    outputs = [shlex.split(c)[shlex.split(c).index("-o") + 1] for c in commands]
    assert len(commands) == 3 and len(set(outputs)) == 3
    assert sorted(outputs) == [f.name for f in files]
    assert done.returncode == 0, done.stderr[-4000:]
    assert all(_class_file(classes, f).is_file() for f in files)


def test_a_failed_compile_fails_the_test(tmp_path):
    """The check itself: javac must refuse what the stubs do not declare (the quickstart's removed
    ``drive.pose``), so a stale export cannot pass."""
    plan = shipped_plan(ROUTINES[0], "red")
    path = tmp_path / "Stale.java"
    source = export_roadrunner(plan, form="sampled", class_name="Stale")
    assert "drive.localizer.getPose()" in source
    path.write_text(source.replace("drive.localizer.getPose()", "drive.pose"), encoding="utf-8")
    done = javac([path], tmp_path / "classes")
    assert done.returncode != 0 and "pose" in done.stderr


def test_a_missing_javac_fails_the_test_never_skips_it(monkeypatch, tmp_path):
    monkeypatch.setattr("robot_code_plans.shutil.which", lambda name: None)
    with pytest.raises(pytest.fail.Exception, match="javac is not installed"):
        javac([tmp_path / "A.java"], tmp_path / "classes")
