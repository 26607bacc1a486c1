"""Wheeled-robot planning from Python: planned paths meet their postures, the flat reference
drives a unicycle along its outputs, the car reference is a feasible car motion, and the chained
sinusoid moves z3 by πab/ω²."""

import numpy as np
import pytest

from ricon.exceptions import ArgumentError, SingularError
from ricon.mobile import planning as P


def figure_eight(duration=30.0, dt=1e-3, size=3.0, period=20.0):
    t = np.arange(0.0, duration, dt)
    w = 2 * np.pi / period
    s1, c1, s2, c2 = np.sin(w * t), np.cos(w * t), np.sin(2 * w * t), np.cos(2 * w * t)
    p = size * np.column_stack([s1, 0.5 * s2])
    dp = size * w * np.column_stack([c1, c2])
    ddp = size * w**2 * np.column_stack([-s1, -2 * s2])
    dddp = size * w**3 * np.column_stack([-c1, -4 * c2])
    return t, p, P.flat_reference(p, dp, ddp, dddp)


def wrapped(d):
    d = np.array(d, dtype=float)
    d[..., 2] = (d[..., 2] + np.pi) % (2 * np.pi) - np.pi
    return d


def test_flat_reference_drives_the_unicycle_along_its_outputs():
    t, p, (pose, v, omega, accel) = figure_eight(duration=10.0)
    dt = t[1]
    # Integrating the inputs (trapezoid on θ, then on x, y) gives back the outputs.
    theta = pose[0, 2] + np.concatenate([[0.0], np.cumsum(0.5 * (omega[1:] + omega[:-1]) * dt)])
    np.testing.assert_allclose(theta, pose[:, 2], atol=1e-5)
    vel = v[:, None] * np.column_stack([np.cos(theta), np.sin(theta)])
    xy = p[0] + np.vstack([[0.0, 0.0], np.cumsum(0.5 * (vel[1:] + vel[:-1]) * dt, axis=0)])
    np.testing.assert_allclose(xy, p, atol=1e-5)
    np.testing.assert_allclose(accel[1:-1, 0], np.gradient(v, dt)[1:-1], atol=1e-5)
    np.testing.assert_allclose(accel[1:-1, 1], np.gradient(omega, dt)[1:-1], atol=1e-4)
    with pytest.raises(ArgumentError, match="speed"):
        P.flat_reference(np.zeros((5, 2)), np.zeros((5, 2)), np.zeros((5, 2)))


def test_car_reference_is_a_feasible_car_motion():
    t, p, _ = figure_eight(duration=10.0)
    w, size, dt = 2 * np.pi / 20, 3.0, t[1]
    s1, c1, s2, c2 = np.sin(w * t), np.cos(w * t), np.sin(2 * w * t), np.cos(2 * w * t)
    dp = size * w * np.column_stack([c1, c2])
    ddp = size * w**2 * np.column_stack([-s1, -2 * s2])
    dddp = size * w**3 * np.column_stack([-c1, -4 * c2])
    pose, v, phi, phi_rate = P.car_reference(p, dp, ddp, dddp, 2.5)
    # θ̇ = v tan φ / L and φ̇ = dφ/dt, by finite differences of the returned states.
    np.testing.assert_allclose(
        np.gradient(pose[:, 2], dt)[1:-1], (v * np.tan(phi) / 2.5)[1:-1], atol=1e-5
    )
    np.testing.assert_allclose(np.gradient(phi, dt)[1:-1], phi_rate[1:-1], atol=1e-5)


def test_planned_paths_meet_their_postures():
    start, goal = np.array([0.0, 0.0, 0.0]), np.array([4.0, 1.0, 0.3])
    spiral = P.cubic_spiral(start, goal)
    np.testing.assert_allclose(spiral.pose(spiral.length), goal, atol=1e-9)
    assert spiral.curvature(0.0) == pytest.approx(0.0, abs=1e-12)
    assert spiral.curvature(spiral.length) == pytest.approx(0.0, abs=1e-12)
    s = np.linspace(0, spiral.length, 2001)
    heading = spiral.pose(s)[:, 2]
    np.testing.assert_allclose(np.gradient(heading, s)[1:-1], spiral.curvature(s)[1:-1], atol=1e-4)
    for g in ([3.0, 2.0, 1.0], [-2.0, 0.5, 0.2], [0.5, -3.0, 3.0]):
        d, rs = P.dubins(start, g, 1.0), P.reeds_shepp(start, g, 1.0)
        np.testing.assert_allclose(wrapped(np.subtract(d.end, g)), 0.0, atol=1e-9)
        np.testing.assert_allclose(wrapped(rs.pose(rs.length) - g), 0.0, atol=1e-9)
        assert d.length >= rs.length - 1e-12 >= np.hypot(g[0], g[1]) - 1e-9
    with pytest.raises(ArgumentError):
        P.dubins(start, goal, 0.0)


def test_chained_sinusoid_moves_z3_by_pi_a_b_over_omega_squared():
    a, b, w = 0.7, 1.3, 2.0
    path = P.sinusoid_inputs([0.0, 0.0, 0.0], a, b, w, 2 * np.pi / w)
    z = path.state(path.duration)
    assert z[2] == pytest.approx(np.pi * a * b / w**2, rel=1e-12)
    steer = P.steer_polynomial([0.0, 0.0, 0.0, 0.0], [2.0, 0.1, 0.4, 0.6], 3.0)
    np.testing.assert_allclose(steer.state(3.0), [2.0, 0.1, 0.4, 0.6], atol=1e-9)
    form = P.ChainedForm.trailers([1.0, 1.2])
    x = [0.3, -0.2, 0.4, 0.2, 0.1]
    np.testing.assert_allclose(form.to_state(form.to_chained(x)), x, atol=1e-12)
    with pytest.raises(SingularError):
        P.ChainedForm.car(2.5).to_chained([0.0, 0.0, 0.0, 1.7])
