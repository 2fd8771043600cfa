"""Holonomic controller (reference eq. 34, Algorithm 4.8 step 4; docs/design.md §3), worked by hand.

Tuned gains (§4.3.4): K_axial = 5, K_lateral = 7, K_heading = 6 (1/s), velocity gains 0.
"""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from basebot_plan import ParameterError
from basebot_plan.robot import ControllerGains, HolonomicController

K_AXIAL, K_LATERAL, K_HEADING = 5.0, 7.0, 6.0
ZERO = np.zeros(3)


def b_matrix(theta):
    """Field -> robot rotation, docs/design.md §4: B = [[c, s, 0], [-s, c, 0], [0, 0, 1]]."""
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])


def test_pure_axial_error_in_a_rotated_robot():
    # robot faces field +y; the target is 3 in further along field +y, i.e. 3 in straight ahead
    out = HolonomicController().command([1.0, 5.0, math.pi / 2], ZERO, [1.0, 2.0, math.pi / 2])
    np.testing.assert_allclose(out.pose_error_robot, [3.0, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(out.vel_robot, [K_AXIAL * 3.0, 0.0, 0.0], atol=1e-12)


def test_pure_lateral_error_in_a_rotated_robot():
    # robot faces field +y, so its left (+y robot) is field -x: a target 2 in toward -x is 2 in to the left
    out = HolonomicController().command([-2.0, 0.0, math.pi / 2], ZERO, [0.0, 0.0, math.pi / 2])
    np.testing.assert_allclose(out.pose_error_robot, [0.0, 2.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(out.vel_robot, [0.0, K_LATERAL * 2.0, 0.0], atol=1e-12)


def test_general_pose_error_is_target_seen_from_robot():
    actual, target = [1.0, 2.0, math.pi / 6], [3.0, 5.0, math.pi / 3]
    c, s = math.cos(math.pi / 6), math.sin(math.pi / 6)
    # field offset (2, 3) rotated by -pi/6; heading pi/3 - pi/6
    expected = [c * 2.0 + s * 3.0, -s * 2.0 + c * 3.0, math.pi / 6]
    out = HolonomicController().command(target, ZERO, actual)
    np.testing.assert_allclose(out.pose_error_robot, expected, atol=1e-12)
    gains = np.array([K_AXIAL, K_LATERAL, K_HEADING])
    np.testing.assert_allclose(out.vel_robot, gains * expected, atol=1e-12)


def test_heading_error():
    out = HolonomicController().command([0.0, 0.0, 0.4], ZERO, [0.0, 0.0, 0.1])
    np.testing.assert_allclose(out.vel_robot, [0.0, 0.0, K_HEADING * 0.3], atol=1e-12)


def test_heading_error_is_wrapped_the_short_way():
    # from 3.0 rad to -3.0 rad is +0.283 rad through pi, not -6 rad
    out = HolonomicController().command([0.0, 0.0, -3.0], ZERO, [0.0, 0.0, 3.0])
    short = -3.0 - 3.0 + 2.0 * math.pi
    assert out.pose_error_robot[2] == pytest.approx(short, abs=1e-12)
    assert out.vel_robot[2] == pytest.approx(K_HEADING * short, abs=1e-12)


def test_feedforward_rotated_by_actual_heading_vs_roadrunner():
    # target at the robot's position heading 0 moving 10 in/s along field +x; the robot heads pi/2
    target, vel, actual = [0.0, 0.0, 0.0], [10.0, 0.0, 0.0], [0.0, 0.0, math.pi / 2]
    turn = K_HEADING * (0.0 - math.pi / 2)
    default = HolonomicController().command(target, vel, actual)
    roadrunner = HolonomicController(rotate_feedforward=False).command(target, vel, actual)
    # default: B(pi/2) (10, 0, 0) = (0, -10, 0): field +x is the robot's right
    np.testing.assert_allclose(default.feedforward_vel_robot, [0.0, -10.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(default.vel_robot, [0.0, -10.0, turn], atol=1e-12)
    # RoadRunner: B(0) (10, 0, 0), the target's own-frame velocity
    np.testing.assert_allclose(roadrunner.vel_robot, [10.0, 0.0, turn], atol=1e-12)


poses = st.tuples(st.floats(-72, 72), st.floats(-72, 72), st.floats(-math.pi, math.pi))
vels = st.tuples(st.floats(-50, 50), st.floats(-50, 50), st.floats(-math.pi, math.pi))


@given(target=poses, vel=vels, actual=poses)
def test_roadrunner_switch_differs_exactly_by_the_feedforward_rotation(target, vel, actual):
    default = HolonomicController().command(target, vel, actual)
    roadrunner = HolonomicController(rotate_feedforward=False).command(target, vel, actual)
    np.testing.assert_allclose(default.pose_error_robot, roadrunner.pose_error_robot)
    diff = (b_matrix(actual[2]) - b_matrix(target[2])) @ np.array(vel)
    np.testing.assert_allclose(default.vel_robot - roadrunner.vel_robot, diff, atol=1e-9)


@given(target=poses, vel=vels, heading=st.floats(-math.pi, math.pi))
def test_roadrunner_switch_agrees_when_headings_agree(target, vel, heading):
    target = (target[0], target[1], heading)
    actual = (target[0] - 1.0, target[1] + 2.0, heading)
    default = HolonomicController().command(target, vel, actual)
    roadrunner = HolonomicController(rotate_feedforward=False).command(target, vel, actual)
    np.testing.assert_allclose(default.vel_robot, roadrunner.vel_robot, atol=1e-12)


def test_switch_differs_when_headings_differ():
    args = ([0.0, 0.0, 0.2], [20.0, 5.0, 0.0], [0.0, 0.0, -0.3])
    a = HolonomicController().command(*args).vel_robot
    b = HolonomicController(rotate_feedforward=False).command(*args).vel_robot
    assert np.linalg.norm(a - b) > 1.0


def test_velocity_error_with_velocity_gains():
    gains = ControllerGains(axial_vel_gain=0.5, lateral_vel_gain=0.25, heading_vel_gain=0.1)
    pose = [4.0, -2.0, 0.0]
    out = HolonomicController(gains).command(pose, [10.0, 0.0, 1.0], pose, [8.0, 1.0, 0.5])
    # e_vel = (10 - 8, 0 - 1, 1 - 0.5); command = v_ff + K_vel e_vel (no pose error)
    np.testing.assert_allclose(out.vel_error_robot, [2.0, -1.0, 0.5], atol=1e-12)
    np.testing.assert_allclose(
        out.vel_robot, [10.0 + 0.5 * 2.0, 0.0 - 0.25 * 1.0, 1.0 + 0.1 * 0.5], atol=1e-12
    )


def test_velocity_error_uses_the_rotated_feedforward():
    gains = ControllerGains(axial_vel_gain=1.0, lateral_vel_gain=1.0, heading_vel_gain=1.0)
    # robot heads pi/2: field (0, 10) is robot (10, 0); measured robot (7, 0, 0)
    pose = [0.0, 0.0, math.pi / 2]
    out = HolonomicController(gains).command(pose, [0.0, 10.0, 0.0], pose, [7.0, 0.0, 0.0])
    np.testing.assert_allclose(out.vel_error_robot, [3.0, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(out.vel_robot, [13.0, 0.0, 0.0], atol=1e-12)


def test_missing_actual_velocity_means_zero():
    gains = ControllerGains(axial_vel_gain=0.5)
    pose = [0.0, 0.0, 0.0]
    out = HolonomicController(gains).command(pose, [10.0, 0.0, 0.0], pose)
    np.testing.assert_allclose(out.vel_error_robot, [10.0, 0.0, 0.0])
    np.testing.assert_allclose(out.vel_robot, [15.0, 0.0, 0.0])


def test_vectorised_matches_single_calls_and_broadcasts():
    rng = np.random.default_rng(7)
    n = 25
    target = np.column_stack([rng.uniform(-72, 72, (n, 2)), rng.uniform(-math.pi, math.pi, n)])
    actual = target + rng.normal(0.0, [2.0, 2.0, 0.2], (n, 3))
    vel = rng.uniform(-30, 30, (n, 3))
    ctrl = HolonomicController()
    batch = ctrl.command(target, vel, actual)
    assert batch.vel_robot.shape == batch.pose_error_robot.shape == batch.vel_error_robot.shape == (n, 3)
    for i in range(n):
        np.testing.assert_allclose(ctrl.command(target[i], vel[i], actual[i]).vel_robot, batch.vel_robot[i])
    # one actual pose (3,) against many targets (n, 3)
    one = ctrl.command(target, vel, actual[0])
    assert one.vel_robot.shape == (n, 3)
    np.testing.assert_allclose(one.vel_robot[3], ctrl.command(target[3], vel[3], actual[0]).vel_robot)
    assert ctrl.command(
        target.reshape(5, 5, 3), vel.reshape(5, 5, 3), actual.reshape(5, 5, 3)
    ).vel_robot.shape == (5, 5, 3)


@pytest.mark.parametrize(
    "which", ["target_pose_field", "target_vel_field", "actual_pose_field", "actual_vel_robot"]
)
@pytest.mark.parametrize("bad", [[0.0, math.nan, 0.0], [0.0, 0.0, math.inf], [0.0, 0.0]])
def test_bad_inputs_name_the_argument(which, bad):
    args = {
        "target_pose_field": ZERO,
        "target_vel_field": ZERO,
        "actual_pose_field": ZERO,
        "actual_vel_robot": ZERO,
        which: bad,
    }
    with pytest.raises(ParameterError, match=which):
        HolonomicController().command(**args)


def test_shapes_that_do_not_broadcast():
    with pytest.raises(ParameterError, match="broadcast"):
        HolonomicController().command(np.zeros((2, 3)), np.zeros((3, 3)), ZERO)


def test_bad_construction():
    with pytest.raises(ParameterError, match="gains"):
        HolonomicController(gains=(5.0, 7.0, 6.0))
    with pytest.raises(ParameterError, match="rotate_feedforward"):
        HolonomicController(rotate_feedforward="yes")
    assert HolonomicController().gains == ControllerGains()


def test_heading_feedback_replaces_the_heading_pose_term():
    gains = ControllerGains(heading_vel_gain=0.5)
    target, actual = [1.0, 2.0, 0.3], [0.5, 2.5, 0.1]
    out = HolonomicController(gains).command(target, [10.0, -4.0, 0.5], actual, [9.0, 1.0, 0.4], -0.2)
    plain = HolonomicController(gains).command(target, [10.0, -4.0, 0.5], actual, [9.0, 1.0, 0.4])
    np.testing.assert_allclose(out.vel_robot[:2], plain.vel_robot[:2], atol=1e-12)
    # omega = omega_target + override + K_headingVel (omega_target - omega) = 0.5 - 0.2 + 0.5 * 0.1
    assert out.vel_robot[2] == pytest.approx(0.5 - 0.2 + 0.5 * 0.1, abs=1e-12)
    # without the override the heading term is K_heading * (0.3 - 0.1)
    assert plain.vel_robot[2] == pytest.approx(0.5 + K_HEADING * 0.2 + 0.5 * 0.1, abs=1e-12)


gain = st.floats(0.0, 20.0)
vel_gain = st.floats(0.0, 2.0)
position = st.floats(-80.0, 80.0)
angle = st.floats(-10.0, 10.0)
speed = st.floats(-60.0, 60.0)
vec3 = st.tuples(position, position, angle)
twist3 = st.tuples(speed, speed, st.floats(-4.0, 4.0))


@given(
    st.tuples(gain, gain, gain, vel_gain, vel_gain, vel_gain),
    st.booleans(),
    vec3,
    twist3,
    vec3,
    twist3,
    st.one_of(st.none(), st.floats(-4.0, 4.0)),
)
def test_float_step_equals_the_array_command(gains, rotate_feedforward, target, target_vel, actual, vel, aim):
    # The follower runs step() every loop; command() is the checked array form tested by hand above.
    kp_ax, kp_lat, kp_h, kv_ax, kv_lat, kv_h = gains
    controller = HolonomicController(
        ControllerGains(
            axial_gain_per_s=kp_ax,
            lateral_gain_per_s=kp_lat,
            heading_gain_per_s=kp_h,
            axial_vel_gain=kv_ax,
            lateral_vel_gain=kv_lat,
            heading_vel_gain=kv_h,
        ),
        rotate_feedforward=rotate_feedforward,
    )
    ref = controller.command(target, target_vel, actual, vel, aim).vel_robot
    assert controller.step(target, target_vel, actual, vel, aim) == pytest.approx(ref, rel=1e-9, abs=1e-9)
