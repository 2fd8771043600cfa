"""The Limelight curve from a CSV: measurements made from known A, B, C (with and without noise) give
them back; bad files are refused naming the file, the column and the line."""

import numpy as np
import pytest

from basebot_plan.errors import LogFormatError, ParameterError
from basebot_plan.robot.vision import CurveFit
from basebot_plan.tune.limelight import fit_limelight, read_limelight_csv

# the reference's tuned curve (§2.5 eq. 21), and a steeper one in ticks/s
CURVES = {"tuned": (0.2273, -0.868, 0.49), "ticks": (900.0, -0.45, 1500.0)}


def write_csv(path, ta, speed, *, extra=True):
    """A CSV as a team would write it: a comment, the header with an extra column, blank lines."""
    lines = ["# practice field, known curve", "shot,speed,ta_percent" if extra else "ta_percent,speed"]
    for i, (t, v) in enumerate(zip(map(float, ta), map(float, speed), strict=True)):
        lines.append(f"{i},{v!r},{t!r}" if extra else f"{t!r},{v!r}")
        if i == 3:
            lines.append("")
    path.write_text("\n".join(lines) + "\n")
    return path


def curve_samples(a, b, c, *, n=60, noise=0.0, seed=0):
    rng = np.random.default_rng(seed)
    ta = np.sort(rng.uniform(0.2, 5.0, n))
    return ta, a * np.exp(b * ta) + c + noise * rng.standard_normal(n)


@pytest.mark.parametrize("name", sorted(CURVES))
def test_exact_samples_give_the_curve_back(name, tmp_path):
    a, b, c = CURVES[name]
    ta, speed = curve_samples(a, b, c)
    path = write_csv(tmp_path / "shots.csv", ta, speed)
    np.testing.assert_array_equal(read_limelight_csv(path)[0], ta)
    fit = fit_limelight(path)
    assert isinstance(fit, CurveFit) and fit.n_samples == 60
    assert (fit.a, fit.b, fit.c) == pytest.approx((a, b, c), rel=1e-6)
    # the same from arrays
    assert fit_limelight((ta, speed)).b == pytest.approx(b, rel=1e-6)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_noisy_samples_recover_the_curve(seed, tmp_path):
    a, b, c = CURVES["tuned"]
    # 0.002 of noise on speeds spanning 0.49-0.68, 120 samples: the linearised least-squares standard
    # errors are 0.5 % (A), 1 % (B), 0.09 % (C); the bounds are 4-5 of them
    ta, speed = curve_samples(a, b, c, n=120, noise=0.002, seed=seed)
    fit = fit_limelight(write_csv(tmp_path / "shots.csv", ta, speed, extra=False))
    assert fit.a == pytest.approx(a, rel=0.025)
    assert fit.b == pytest.approx(b, rel=0.04)
    assert fit.c == pytest.approx(c, rel=0.005)
    assert fit.residual_rms == pytest.approx(0.002, rel=0.2)


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("# only a comment\n", "no header row"),
        ("ta_percent,power\n1,2\n", "column 'speed' missing"),
        ("ta_percent,speed,speed\n1,2,3\n", "column 'speed' appears 2 times"),
        ("ta_percent,speed\n", "no data rows"),
        ("ta_percent,speed\n1.0,0.6\n2.0,fast\n", r"line 3: column 'speed': 'fast' is not a finite number"),
        ("# c\nta_percent,speed\n1.0,nan\n", r"line 3: column 'speed': 'nan'"),
        ("ta_percent,speed\n1.0\n", r"line 2: column 'speed': '' is not"),
    ],
)
def test_bad_files_are_refused_naming_file_column_line(tmp_path, text, match):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(LogFormatError, match=match) as info:
        read_limelight_csv(path)
    assert str(path) in str(info.value)


def test_unreadable_and_bad_arguments(tmp_path):
    with pytest.raises(LogFormatError, match="cannot read Limelight CSV"):
        read_limelight_csv(tmp_path / "missing.csv")
    (tmp_path / "latin1.csv").write_bytes(b"ta_percent,speed\n1,0.5\xe9\n")
    with pytest.raises(LogFormatError, match="line 2: Limelight CSV is not UTF-8"):
        read_limelight_csv(tmp_path / "latin1.csv")
    with pytest.raises(ParameterError, match="path"):
        read_limelight_csv(3)
    with pytest.raises(ParameterError, match="path_or_arrays"):
        fit_limelight(3.0)
    # what the curve fit refuses reaches the caller
    path = write_csv(tmp_path / "two.csv", [1.0, 2.0], [0.6, 0.55])
    with pytest.raises(ParameterError, match="at least 3"):
        fit_limelight(path)
    path = write_csv(tmp_path / "big.csv", [1.0, 2.0, 120.0], [0.6, 0.55, 0.5])
    with pytest.raises(ParameterError, match="ta_percent must be within"):
        fit_limelight(path)
