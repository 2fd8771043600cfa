"""Tests of ``basebot-plan shot``: values worked from the reference's numbers, errors, the real command."""

import json
import math
import subprocess
import sys

import pytest

from basebot_plan.cli import main

# Reference §1.4, typed here so the expectations do not come from the code under test.
G, THETA, Y = 32.2, math.radians(48.0), 3.875
D_WHEEL, K_EMP, K_MAGIC, T_REV = 0.315, 1.2, 120.0, 28 * 1.25


def hand(d, y=Y):
    """(v0, rpm, ticks/s) by eq. 9, 13 and 14."""
    v0 = math.sqrt(G * d * d / (2 * math.cos(THETA) ** 2 * (d * math.tan(THETA) - y)))
    rpm = K_MAGIC * v0 / (math.pi * D_WHEEL) * K_EMP
    return v0, rpm, rpm * T_REV / 60.0


def test_shot_json_values(capsys):
    assert main(["shot", "--distance-ft", "8", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    v0, rpm, ticks = hand(8.0)
    assert out["launch_speed_ft_s"] == pytest.approx(v0, rel=1e-12)
    assert out["motor_rpm"] == pytest.approx(rpm, rel=1e-12)
    assert out["ticks_per_s"] == pytest.approx(ticks, rel=1e-12)
    assert out["margin_ft"] == pytest.approx(8 * math.tan(THETA) - Y, rel=1e-12)
    assert out["time_of_flight_s"] == pytest.approx(8 / (v0 * math.cos(THETA)), rel=1e-12)
    assert out["height_ft"] == Y
    assert out["within_flywheel_limit"] is True  # 1819 ticks/s < 2800 * 0.95


def test_shot_json_with_height(capsys):
    assert main(["shot", "--distance-ft", "10", "--height-ft", "2.5", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["ticks_per_s"] == pytest.approx(hand(10.0, 2.5)[2], rel=1e-12)


def test_shot_text(capsys):
    assert main(["shot", "--distance-ft", "8"]) == 0
    text = capsys.readouterr().out
    v0, rpm, ticks = hand(8.0)
    assert f"{v0:.3f} ft/s" in text and f"{rpm:.1f} rpm" in text and f"{ticks:.1f} ticks/s" in text


def test_shot_above_flywheel_limit_warns(capsys):
    # 40 ft with a 1 ft target: v0 = 36.4 ft/s -> about 3090 ticks/s, above 2660 usable
    assert hand(40.0, 1.0)[2] > 2800 * 0.95
    assert main(["shot", "--distance-ft", "40", "--height-ft", "1"]) == 0
    assert "WARNING" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["--distance-ft", "3"], ["not below", "distance_ft=3"]),
        (["--distance-ft", "8", "--height-ft", "9"], ["not below", "height_ft=9"]),
        (["--distance-ft", "-2"], ["distance_ft"]),
        (["--distance-ft", "nan"], ["distance_ft"]),
    ],
)
def test_shot_errors_are_one_line_exit_1(capsys, argv, words):
    assert main(["shot", *argv]) == 1
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("basebot-plan: error: ")
    for word in words:
        assert word in lines[0]


def test_shot_via_subprocess():
    ok = subprocess.run(
        [sys.executable, "-m", "basebot_plan", "shot", "--distance-ft", "6", "--json"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert ok.returncode == 0, ok.stderr
    assert json.loads(ok.stdout)["ticks_per_s"] == pytest.approx(hand(6.0)[2], rel=1e-12)
    bad = subprocess.run(
        [sys.executable, "-m", "basebot_plan", "shot", "--distance-ft", "2"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert bad.returncode == 1
    assert bad.stderr.startswith("basebot-plan: error: ") and "not below" in bad.stderr


def test_version_flag(capsys):
    from importlib.metadata import version

    with pytest.raises(SystemExit) as info:
        main(["--version"])
    assert info.value.code == 0
    assert capsys.readouterr().out.strip() == f"basebot-plan {version('basebot-plan')}"


def test_path_command_times_and_checks_a_path(capsys, tmp_path):
    import json
    import math

    import numpy as np

    from basebot_plan import plan_path

    out = tmp_path / "path.png"
    assert main(["path", "-w=-12,-63,90", "-w=-12,12,135", "--json", "-o", str(out)]) == 0
    result = json.loads(capsys.readouterr().out)
    expected = plan_path(np.array([[-12.0, -63.0, math.pi / 2], [-12.0, 12.0, math.radians(135.0)]]))
    assert result["duration_s"] == pytest.approx(expected.duration, rel=1e-12)
    assert result["ok"] is True
    assert result["limits"]["wheel_speed"]["worst_ratio"] <= 1.005
    assert out.stat().st_size > 0
    assert [p.name for p in tmp_path.iterdir()] == ["path.png"]  # written atomically, no temp file left


def test_path_command_rejects_bad_waypoints(capsys):
    assert main(["path", "-w", "0,0,0", "-w", "0,0,0"]) == 1
    err = capsys.readouterr().err
    assert err.startswith("basebot-plan: error:") and "coincide" in err
    with pytest.raises(SystemExit) as info:
        main(["path", "-w", "0,0"])
    assert info.value.code == 2
    assert "x_in,y_in,heading_deg[,tangent_deg]" in capsys.readouterr().err


def test_path_command_takes_a_tangent_per_waypoint(capsys):
    import json
    import math

    import numpy as np

    from basebot_plan import plan_path

    assert main(["path", "-w=-48,-48,0", "-w", "0,-30,30,60", "-w", "40,10,60", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    expected = plan_path(
        np.array([[-48.0, -48.0, 0.0], [0.0, -30.0, math.radians(30)], [40.0, 10.0, math.radians(60)]]),
        tangents_rad=[None, math.radians(60.0), None],
    )
    assert result["duration_s"] == pytest.approx(expected.duration, rel=1e-12)
