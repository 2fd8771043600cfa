"""The interactive viewer: its argument checks, and the HTML file in headless Chromium (Debian's
chromium and chromium-driver; .ci/run installs them) opened from disk with the network blocked."""

import os
from pathlib import Path

import numpy as np
import pytest

from basebot_plan.errors import ParameterError
from basebot_plan.footprint import footprint_corners
from basebot_plan.outputs.viewer import DIV_ID, FIELD_RGB, FOOTPRINT_TRACE, view_routine
from basebot_plan.routines.planner import plan_routine
from basebot_plan.routines.routine_file import load_routine

CHROMIUM = Path("/usr/bin/chromium")
CHROMEDRIVER = Path("/usr/bin/chromedriver")


@pytest.fixture(scope="module")
def plan():
    return plan_routine(load_routine())


@pytest.fixture(scope="module")
def html_file(plan, tmp_path_factory):
    return view_routine(plan, tmp_path_factory.mktemp("viewer") / "routine.html")


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    missing = [str(p) for p in (CHROMIUM, CHROMEDRIVER) if not p.exists()]
    if missing:
        pytest.skip(
            f"headless Chromium is not installed ({', '.join(missing)} missing): "
            "apt-get install -y chromium chromium-driver"
        )
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    for flag in (
        "--headless=new",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-dev-shm-usage",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--window-size=1400,1400",
        # Every host name fails to resolve: a file that fetched anything (a CDN's plotly.js) would
        # log an error and draw nothing.
        "--host-resolver-rules=MAP * ~NOTFOUND",
        f"--user-data-dir={tmp_path_factory.mktemp('chromium-profile')}",
    ):
        options.add_argument(flag)
    options.binary_location = str(CHROMIUM)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(options=options, service=Service(str(CHROMEDRIVER)))
    driver.set_script_timeout(10)
    yield driver
    driver.quit()


@pytest.fixture(scope="module")
def page(browser, html_file):
    from selenium.webdriver.support.ui import WebDriverWait

    browser.get(html_file.resolve().as_uri())
    WebDriverWait(browser, 10).until(
        lambda d: d.execute_script(
            f"const gd = document.getElementById('{DIV_ID}');"
            "return !!(window.Plotly && gd && gd._fullLayout && gd.querySelector('.main-svg'));"
        )
    )
    return browser


def _footprint_x(driver) -> list[float]:
    return driver.execute_script(
        f"const gd = document.getElementById('{DIV_ID}');"
        f"return Array.from(gd.data.find(t => t.name === '{FOOTPRINT_TRACE}').x);"
    )


def test_the_file_is_self_contained_and_small(html_file):
    import re

    text = html_file.read_text(encoding="utf-8")
    # plotly.js itself names its CDN (topojsonURL, for geo maps only): look at the tags, not the text.
    assert re.findall(r"<script[^>]*>", text) == ["<script>"] * 3
    assert "<link" not in text
    assert html_file.stat().st_size < 10e6


def test_the_page_draws_the_field_without_errors(page, tmp_path):
    import matplotlib.image

    shot = tmp_path / "viewer.png"
    assert page.save_screenshot(str(shot))
    severe = [entry for entry in page.get_log("browser") if entry["level"] == "SEVERE"]
    assert severe == []
    rgb = matplotlib.image.imread(shot)[..., :3] * 255.0
    mat = (np.abs(rgb - np.array(FIELD_RGB)) <= 3.0).all(axis=-1)
    # The 144 in field is drawn several hundred pixels across in a 1400 px window.
    assert mat.sum() > 100_000, f"only {mat.sum()} pixels of the field's colour"


def test_the_slider_moves_the_footprint(page, plan):
    """Animating to a later frame moves the footprint to the plan's pose then (footprint_corners is
    the oracle), and back to the first frame moves it back."""
    before = _footprint_x(page)
    time_s = round(plan.total_time_s / 2.0, 1)
    animate = (
        "const done = arguments[arguments.length - 1];"
        f"const gd = document.getElementById('{DIV_ID}');"
        "Plotly.animate(gd, [arguments[0]], {mode: 'immediate', frame: {duration: 0, redraw: false},"
        " transition: {duration: 0}}).then(() => done(true), e => done(String(e)));"
    )
    assert page.execute_async_script(animate, f"{time_s:.2f}") is True
    after = _footprint_x(page)
    assert not np.allclose(before, after, atol=0.5)
    expected = footprint_corners(plan.trajectory.sample(np.array([time_s])).pose_field, plan.trajectory.robot)
    np.testing.assert_allclose(after[:4], expected[0, :, 0], atol=1e-2)
    assert page.execute_async_script(animate, "0.00") is True
    np.testing.assert_allclose(_footprint_x(page), before, atol=1e-9)
    assert [e for e in page.get_log("browser") if e["level"] == "SEVERE"] == []


def test_bad_arguments_are_named(plan, tmp_path):
    with pytest.raises(ParameterError, match="plan must be a RoutinePlan"):
        view_routine(object(), tmp_path / "x.html")
    with pytest.raises(ParameterError, match=r"\.html"):
        view_routine(plan, tmp_path / "x.png")
    with pytest.raises(ParameterError, match="frame_every_s"):
        view_routine(plan, tmp_path / "x.html", frame_every_s=0.0)
    with pytest.raises(ParameterError, match="does not exist"):
        view_routine(plan, tmp_path / "missing" / "x.html")
    assert not os.listdir(tmp_path)


def test_a_followed_log_adds_its_path_and_tracking_error(plan, tmp_path):
    from basebot_plan.outputs.viewer import routine_figure

    log = plan.follow()
    fig = routine_figure(plan, followed=log)
    names = {trace.name for trace in fig.data}
    assert {"followed", "tracking error (in)", FOOTPRINT_TRACE, "shot pose"} <= names
    frames_t = [float(frame.name) for frame in fig.frames]
    assert frames_t[0] == 0.0 and frames_t[-1] == pytest.approx(plan.total_time_s, abs=5e-3)
    assert np.diff(frames_t).max() <= 0.1 + 1e-9
    shots = next(trace for trace in fig.data if trace.name == "shot pose")
    assert len(shots.hovertext) == len(plan.shots) > 0
    for shot, text in zip(plan.shots, shots.hovertext, strict=True):
        assert f"{shot.ticks_per_s:.0f} ticks/s" in text
    with pytest.raises(ParameterError, match="followed must be a FollowLog"):
        view_routine(plan, tmp_path / "x.html", followed="log")


def test_the_path_hover_names_each_point_s_leg(plan):
    """Every marker on the path says which action it belongs to: the leg whose [start, end] holds its
    time, read from the plan's timeline here independently of the viewer's lookup."""
    from basebot_plan.outputs.viewer import routine_figure

    fig = routine_figure(plan)
    speed = next(trace for trace in fig.data if trace.name == "speed")
    times = np.array([float(row[0]) for row in speed.customdata])
    labels = [str(row[2]) for row in speed.customdata]
    assert {leg.kind.value for leg in plan.timeline} >= {"shoot", "intake"}
    for time_s, label in zip(times, labels, strict=True):
        holding = [leg for leg in plan.timeline if leg.start_s - 1e-9 <= time_s <= leg.end_s + 1e-9]
        assert holding, f"no leg holds t = {time_s}"
        assert label in {f"action {leg.index}: {leg.label}" for leg in holding}
    assert f"score {plan.estimated_score}" in fig.layout.title.text
