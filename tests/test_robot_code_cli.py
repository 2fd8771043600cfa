"""``basebot-plan export`` of Java (cli/exports.py) and the Java names it checks (robot_code.java_names):
the class named after the file, the package, an infeasible routine only with --force."""

from pathlib import Path

import pytest

from basebot_plan.cli import main
from basebot_plan.errors import ParameterError
from basebot_plan.robot_code.java_names import (
    DEFAULT_PACKAGE,
    class_name_for_file,
    java_class_name,
    java_package,
)

TOO_LONG = Path(__file__).resolve().parents[1] / "problems" / "examples" / "infeasible" / "too_long.toml"


@pytest.mark.parametrize(
    ("file", "suggestion"),
    [
        ("my-auto.java", "MyAuto.java"),
        ("2auto.java", "Auto2auto.java"),
        ("class.java", "Class.java"),
        ("red auto.java", "RedAuto.java"),
    ],
)
def test_a_file_name_that_is_no_java_class_says_so_and_suggests_one(file, suggestion):
    with pytest.raises(ParameterError) as raised:
        class_name_for_file(file)
    message = str(raised.value)
    assert repr(file) in message and "not a Java class name" in message and suggestion in message
    assert "class_name" not in message


def test_class_and_package_names():
    assert class_name_for_file("out/RedAuto.java") == "RedAuto"
    with pytest.raises(ParameterError, match=r"must end in \.java.*RedAuto\.java"):
        class_name_for_file("RedAuto.txt")
    assert java_class_name("A$b_1") == "A$b_1"
    assert java_package(DEFAULT_PACKAGE) == DEFAULT_PACKAGE == "org.firstinspires.ftc.teamcode"
    for bad in ("org..a", "org.1a", "org.class", "", None):
        with pytest.raises(ParameterError, match="package must be a Java package name"):
            java_package(bad)


def test_a_class_name_must_be_the_files(tmp_path):
    from basebot_plan.robot_code.pedro import export_pedro
    from basebot_plan.robot_code.roadrunner import export_roadrunner
    from basebot_plan.routines.planner import plan_routine
    from basebot_plan.routines.routine_file import load_routine

    plan = plan_routine(load_routine())
    for export in (export_pedro, export_roadrunner):
        with pytest.raises(
            ParameterError, match=r"class_name 'Other' is not the file's name 'Auto.java'.*Other\.java"
        ):
            export(plan, tmp_path / "Auto.java", class_name="Other")
        assert "public class Auto " in export(plan, tmp_path / "Auto.java", class_name="Auto")
    assert not (tmp_path / "Other.java").exists()


def test_the_command_names_the_option_not_the_argument(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["export", "--format", "pedro", "-o", "my-auto.java"]) == 1
    err = capsys.readouterr().err
    assert "-o/--output 'my-auto.java'" in err and "MyAuto.java" in err and "class_name" not in err
    assert main(["export", "--format", "roadrunner", "-o", "A.java", "--package", "org.1x"]) == 1
    err = capsys.readouterr().err
    assert "--package must be a Java package name" in err and "'org.1x'" in err
    assert not list(tmp_path.iterdir())


def test_another_package_is_declared(tmp_path, capsys):
    out = tmp_path / "Auto.java"
    assert (
        main(["export", "--format", "roadrunner-sampled", "-o", str(out), "--package", "org.team.auto"]) == 0
    )
    assert out.read_text(encoding="utf-8").startswith("package org.team.auto;\n")


@pytest.mark.parametrize("fmt", ["pedro", "roadrunner", "roadrunner-sampled"])
def test_an_infeasible_routine_exports_only_with_force(tmp_path, capsys, fmt):
    out = tmp_path / "TooLong.java"
    assert main(["export", str(TOO_LONG), "--format", fmt, "-o", str(out)]) == 1
    err = capsys.readouterr().err
    assert "is not feasible" in err and "pass --force" in err and "allow_infeasible" not in err
    assert not out.exists()
    assert main(["export", str(TOO_LONG), "--format", fmt, "-o", str(out), "--force"]) == 0
    assert "NOT FEASIBLE: exported with --force" in capsys.readouterr().out
    top = out.read_text(encoding="utf-8").split("*/")[0]
    assert "WARNING: THIS ROUTINE IS NOT FEASIBLE" in top and "over its 30 s limit" in top


def test_a_table_export_of_an_infeasible_routine_needs_no_force(tmp_path):
    assert main(["export", str(TOO_LONG), "-o", str(tmp_path / "plan.csv")]) == 0
