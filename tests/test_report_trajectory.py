"""The trajectory chapter's reported numbers, checked on fine grids and by fresh kinematics."""

import numpy as np
import pytest

import ricon
from ricon.report import trajectory as chapter


@pytest.fixture(scope="module")
def arm() -> ricon.ArmModel:
    return ricon.models.puma560()


def _peaks(traj, n=100_001):
    """Peak |velocity|, |acceleration| and |jerk| per joint, as fractions of the limits."""
    t = np.linspace(traj.start, traj.end, n)
    limits = (chapter.V_MAX, chapter.A_MAX, chapter.J_MAX)
    values = (traj.velocity(t), traj.acceleration(t), traj.jerk(t))
    return [np.abs(v).max(axis=0) / lim for v, lim in zip(values, limits, strict=True)]


def test_schemes_just_meet_their_limits():
    r = chapter.experiment_schemes()
    points = chapter.pick_and_place_points()
    for name, traj in r.trajectories.items():
        reached = traj.position(traj.breaks)
        # Every scheme passes the four points at knots (the spline adds knots of its own).
        assert all(np.abs(reached - p).max(axis=1).min() < 1e-12 for p in points)
        np.testing.assert_array_equal(r.samples[name][1], traj.velocity(r.t[name]))
    for name in ("4-3-4", "3-5-3"):
        v, a, _ = _peaks(r.trajectories[name])
        # Stretched until the fastest joint meets its velocity or acceleration limit.
        assert max(v.max(), np.sqrt(a.max())) == pytest.approx(1.0, abs=1e-5)
    v, a, j = _peaks(r.trajectories["scheduled spline"])
    assert max(v.max(), a.max(), j.max()) <= 1.0 + 1e-6
    b = r.binding
    assert b.kind == "acceleration"
    reached = abs(r.trajectories["scheduled spline"].acceleration(b.time)[b.joint])
    assert reached == pytest.approx(chapter.A_MAX[b.joint], rel=1e-4)


def _distance_from_line(p, a, b):
    """Distance of the points p from the infinite line through a and b (a lower bound)."""
    u = (b - a) / np.linalg.norm(b - a)
    return np.linalg.norm(np.cross(p - a, u), axis=1)


def test_line_deviations_are_the_tool_distances(arm):
    r = chapter.experiment_line(arm)
    assert r.length == pytest.approx(np.linalg.norm([0.05, 0.45, -0.2]))
    for run in r.runs.values():
        tool = arm.forward_kinematics(run.q)[:, :3, 3]
        np.testing.assert_array_equal(run.position, tool)
        assert np.all(run.deviation >= _distance_from_line(tool, r.a, r.b) - 1e-15)
        np.testing.assert_allclose(tool[[0, -1]], [r.a, r.b], atol=1e-9)
    assert r.runs["Paul (IK every 0.5 ms)"].deviation.max() < 1e-12
    for delta in (1e-3, 1e-4):
        assert r.runs[f"Taylor, δ = {delta * 1e3:g} mm"].deviation.max() <= delta
    assert r.runs["joint interpolation"].deviation.max() > 0.01


def test_program_error_is_the_played_reference_minus_the_simulation(arm):
    r = chapter.experiment_program(arm)
    np.testing.assert_array_equal(r.error, r.played.position(r.t) - r.q)
    assert r.worst_error == np.abs(r.error).max() < 1e-3
    for run in r.modes.values():
        tool = arm.forward_kinematics(run.q)[:, :3, 3]
        length = np.linalg.norm(np.diff(tool, axis=0), axis=1).sum()
        assert run.path_length == pytest.approx(length, rel=1e-12)
        # Every mode starts and ends at the first and last taught points.
        np.testing.assert_allclose(tool[[0, -1]], r.taught[[0, -1], :3, 3], atol=1e-6)
    straight = np.linalg.norm(np.diff(r.taught[:, :3, 3], axis=0), axis=1).sum()
    ctp = r.modes["CTP (straight lines)"].path_length
    # CTP's tool runs the straight lines between the taught points: the shortest path.
    assert ctp == pytest.approx(straight, rel=1e-9)
    assert ctp == min(m.path_length for m in r.modes.values())
