"""Arm model, forward kinematics and Jacobians from Python, against independent references."""

import numpy as np
import pytest

import ricon
from ricon import transforms as tf
from ricon.exceptions import ArgumentError, JointLimitError, ModelError, NonFiniteError, ShapeError

A2, A3, D3, D4 = 0.4318, 0.0203, 0.15005, 0.4318


def dh(a, alpha, d, theta):
    """Paul's A matrix written out element by element."""
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array(
        [
            [ct, -st * ca, st * sa, a * ct],
            [st, ct * ca, -ct * sa, a * st],
            [0, sa, ca, d],
            [0, 0, 0, 1],
        ]
    )


def puma_fk_reference(q):
    table = [
        (0, np.pi / 2, 0),
        (A2, 0, 0),
        (A3, -np.pi / 2, D3),
        (0, np.pi / 2, D4),
        (0, -np.pi / 2, 0),
        (0, 0, 0),
    ]
    T = np.eye(4)
    for (a, alpha, d), qi in zip(table, q, strict=True):
        T = T @ dh(a, alpha, d, qi)
    return T


def test_fk_matches_element_wise_a_matrices(puma, rng):
    qs = rng.uniform(-np.pi, np.pi, (200, 6))
    batch = puma.forward_kinematics(qs)
    for q, T in zip(qs, batch, strict=True):
        np.testing.assert_allclose(T, puma_fk_reference(q), atol=1e-14)
        np.testing.assert_array_equal(puma.forward_kinematics(q), T)


def test_named_configurations_and_model_table(puma):
    np.testing.assert_allclose(
        puma.forward_kinematics(puma.qz)[:3, 3], [A2 + A3, -D3, D4], atol=1e-15
    )
    assert set(puma.configurations) == {"qz", "qr", "qs", "qn"}
    np.testing.assert_array_equal(puma.qn, [0, np.pi / 4, np.pi, 0, np.pi / 4, 0])
    text = str(puma)
    assert "PUMA 560 (6 joints)" in text and "0.43180" in text and "0.15005" in text
    assert puma._repr_html_().startswith("<pre>")
    assert puma.dof == 6 and len(puma.links) == 6
    link = puma.links[1]
    assert link.mass == 17.4 and link.dh == (A2, 0.0, 0.0, 0.0)
    np.testing.assert_allclose(link.com, [-0.3638, 0.006, 0.2275])
    assert link.actuator["gear_ratio"] == 107.815
    with pytest.raises(AttributeError):
        _ = puma.no_such_configuration


def test_pedestal_base_and_tool(rng):
    raised = ricon.models.puma560(pedestal=True)
    q = rng.uniform(-1, 1, 6)
    plain = ricon.models.puma560()
    np.testing.assert_allclose(
        raised.forward_kinematics(q),
        tf.trans(0, 0, 0.67183) @ plain.forward_kinematics(q),
        atol=1e-15,
    )
    tool = tf.trans(0, 0, 0.1) @ tf.rotx(0.3)
    plain.tool = tool
    np.testing.assert_allclose(
        plain.forward_kinematics(q), ricon.models.puma560().forward_kinematics(q) @ tool, atol=1e-15
    )


def fd_jacobian(robot, q, h=1e-6):
    """Central differences of FK: linear rows from p, angular rows from vex(Ṙ Rᵀ)."""
    T0 = robot.forward_kinematics(q)
    J = np.zeros((6, len(q)))
    for i in range(len(q)):
        dq = np.zeros(len(q))
        dq[i] = h
        dT = (robot.forward_kinematics(q + dq) - robot.forward_kinematics(q - dq)) / (2 * h)
        W = dT[:3, :3] @ T0[:3, :3].T
        J[:, i] = [*dT[:3, 3], W[2, 1], W[0, 2], W[1, 0]]
    return J


def mixed_arm():
    """Every link form and joint kind, with base and tool transforms."""
    origin = tf.trans(0.05, -0.1, 0.2) @ tf.rpy(0.3, -0.2, 0.9)
    links = [
        ricon.Link("revolute", a=0.1, alpha=0.7, d=0.3, offset=0.2),
        ricon.Link("revolute", convention="mdh", a=0.25, alpha=-1.2, d=0.05),
        ricon.Link("prismatic", a=0.02, alpha=0.4, d=0.1, theta=0.3),
        ricon.Link("revolute", convention="placement", origin=origin, axis=[0, -1, 0]),
        ricon.Link(
            "prismatic", convention="placement", origin=tf.trans(0.1, 0, 0.05), axis=[1, 2, -2]
        ),
        ricon.Link("revolute", convention="placement", origin=origin, axis=[0, 0, -1]),
    ]
    return ricon.ArmModel(
        links,
        name="mixed",
        base=tf.rpy(0.1, 0.2, -0.3) @ tf.trans(0.5, 0.2, 0.1),
        tool=tf.trans(0, 0.03, 0.12),
    )


@pytest.mark.parametrize("make", [ricon.models.puma560, mixed_arm])
def test_jacobians_agree_with_each_other_and_finite_differences(make, rng):
    robot = make()
    for q in rng.uniform(-2, 2, (20, robot.dof)):
        J = robot.jacobian(q)
        np.testing.assert_allclose(J, fd_jacobian(robot, q), atol=1e-8)
        np.testing.assert_allclose(robot.jacobian(q, method="paul"), J, atol=1e-13)
        R = robot.forward_kinematics(q)[:3, :3]
        Jt = robot.jacobian(q, frame="tool")
        np.testing.assert_allclose(np.vstack([R @ Jt[:3], R @ Jt[3:]]), J, atol=1e-13)
        np.testing.assert_allclose(robot.jacobian(q, frame="tool", method="paul"), Jt, atol=1e-13)
    qs = rng.uniform(-2, 2, (300, robot.dof))
    batch = robot.jacobian(qs)
    assert batch.shape == (300, 6, robot.dof)
    np.testing.assert_array_equal(batch[123], robot.jacobian(qs[123]))


def test_jacobian_dot_matches_finite_differences(puma, rng):
    for _ in range(20):
        q, qd = rng.uniform(-2, 2, 6), rng.uniform(-2, 2, 6)
        h = 1e-6
        fd = (puma.jacobian(q + h * qd) - puma.jacobian(q - h * qd)) / (2 * h) @ qd
        np.testing.assert_allclose(puma.jacobian_dot(q, qd), fd, atol=1e-7)
    qs, qds = rng.uniform(-2, 2, (5, 6)), rng.uniform(-2, 2, (5, 6))
    np.testing.assert_array_equal(puma.jacobian_dot(qs, qds)[3], puma.jacobian_dot(qs[3], qds[3]))


def test_manipulability_and_sr_inverse(puma, rng):
    q = rng.uniform(-2, 2, 6)
    J = puma.jacobian(q)
    s = np.linalg.svd(J, compute_uv=False)
    assert np.isclose(puma.manipulability(q), np.sqrt(np.linalg.det(J @ J.T)), rtol=1e-10)
    assert np.isclose(puma.manipulability(q, "min_singular"), s.min(), rtol=1e-10)
    assert np.isclose(puma.manipulability(q, "inverse_condition"), s.min() / s.max(), rtol=1e-10)
    assert puma.manipulability(puma.qz) < 1e-12  # the wrist is singular at qz
    w = np.sqrt(np.linalg.det(J @ J.T))
    k0, w0 = 0.01, 2 * w
    Jstar, k = ricon.sr_inverse(J, k0, w0)
    assert np.isclose(k, k0 * (1 - w / w0) ** 2)
    np.testing.assert_allclose(Jstar, J.T @ np.linalg.inv(J @ J.T + k * np.eye(6)), atol=1e-9)
    Jstar, k = ricon.sr_inverse(J, k0, w / 2)
    assert k == 0.0
    np.testing.assert_allclose(Jstar, np.linalg.inv(J), atol=1e-9)


def test_resolved_rate_step(puma):
    xdot = np.array([0.1, -0.05, 0.02, 0.0, 0.1, 0.0])
    q_next, qd, k = puma.resolved_rate_step(puma.qn, xdot, 1e-3)
    np.testing.assert_allclose(puma.jacobian(puma.qn) @ qd, xdot, atol=1e-12)
    np.testing.assert_allclose(q_next, puma.qn + 1e-3 * qd, atol=1e-15)
    assert k == 0.0
    with pytest.raises(ricon.exceptions.SingularError, match="singular"):
        puma.resolved_rate_step(puma.qz, xdot, 1e-3)
    q_next, qd, k = puma.resolved_rate_step(puma.qz, xdot, 1e-3, k0=1e-3, w0=1e-2)
    assert np.isclose(k, 1e-3) and np.all(np.isfinite(qd))
    with pytest.raises(ArgumentError, match="both"):
        puma.resolved_rate_step(puma.qz, xdot, 1e-3, k0=1e-3)
    with pytest.raises(ArgumentError, match="dt"):
        puma.resolved_rate_step(puma.qn, xdot, 0.0)


def test_link_frames(puma, rng):
    q = rng.uniform(-2, 2, 6)
    frames = puma.link_frames(q)
    assert frames.shape == (8, 4, 4)
    np.testing.assert_array_equal(frames[0], np.eye(4))
    np.testing.assert_allclose(frames[-1], puma.forward_kinematics(q), atol=1e-15)
    assert puma.link_frames(rng.uniform(-2, 2, (3, 6))).shape == (3, 8, 4, 4)


def test_bad_input(puma):
    with pytest.raises(ShapeError, match=r"q: expected shape \(6,\) or \(N, 6\), got \(5,\)"):
        puma.forward_kinematics(np.zeros(5))
    with pytest.raises(ShapeError):
        puma.forward_kinematics(np.zeros((2, 3, 6)))
    q = np.zeros((10, 6))
    q[7, 2] = np.inf
    with pytest.raises(NonFiniteError, match="row 7: q: element 2 is inf"):
        puma.forward_kinematics(q)
    with pytest.raises(JointLimitError, match=r"q\[1\]"):
        puma.check_limits([0, -2.0, 0, 0, 0, 0])
    with pytest.raises(ModelError, match="link 0"):
        ricon.Link("revolute", a=np.nan)
    with pytest.raises(ModelError, match="limits"):
        ricon.Link("revolute", limits=(1.0, -1.0))
    with pytest.raises(ArgumentError, match="kind"):
        ricon.Link("spherical")
    with pytest.raises(ArgumentError, match="placement"):
        ricon.Link("revolute", axis=[1, 0, 0])
    with pytest.raises(ModelError, match="at least one link"):
        ricon.ArmModel([])
    with pytest.raises(ArgumentError, match="frame"):
        puma.jacobian(puma.qn, frame="elbow")
    with pytest.raises(ShapeError, match="out"):
        puma.forward_kinematics(puma.qn, out=np.empty((3, 3)))
    with pytest.raises(ricon.exceptions.InvalidTransformError):
        puma.base = np.ones((4, 4))


def test_inertial_parameters_are_validated():
    with pytest.raises(ModelError, match="not symmetric"):
        ricon.Link("revolute", mass=1.0, inertia=[[1, 0.5, 0], [0, 1, 0], [0, 0, 1]])
    with pytest.raises(ModelError, match="positive semi-definite"):
        ricon.Link("revolute", mass=1.0, inertia=[1.0, 1.0, -0.5])
    with pytest.raises(ModelError, match="mass"):
        ricon.Link("revolute", mass=-1.0)


def test_drive_parameters_are_validated():
    for field, value, message in [
        ("gear_ratio", np.nan, "gear_ratio = NaN"),
        ("gear_ratio", 0.0, "gear_ratio = 0, expected ≠ 0"),
        ("motor_inertia", -1e-4, "motor_inertia"),
        ("viscous", -0.1, "viscous"),
    ]:
        with pytest.raises(ModelError, match=message):
            ricon.Link("revolute", **{field: value})
    with pytest.raises(ModelError, match="coulomb_negative"):
        ricon.Link("revolute", coulomb=(0.1, 0.2))
    # A negative ratio is a reversed drive, as on the PUMA's first joint.
    assert ricon.Link("revolute", gear_ratio=-62.6).actuator["gear_ratio"] == -62.6


def test_complex_and_text_input_is_refused(puma):
    q = np.zeros(6)
    for bad in [q + 1j, (q + 0j).astype(np.complex64), [0, 0, 0, 0, 0, 1j], ["0"] * 6]:
        with pytest.raises(TypeError, match="q: expected"):
            puma.forward_kinematics(bad)
    with pytest.raises(TypeError, match="expected an array of real numbers, got complex128"):
        puma.forward_kinematics(np.zeros((3, 6)) + 0j)
    # Real input of any numeric kind still converts.
    np.testing.assert_array_equal(
        puma.forward_kinematics(np.zeros(6, dtype=np.int32)), puma.forward_kinematics(q)
    )


def test_plain_resolved_rate_refuses_a_near_singular_jacobian(puma):
    # 1e-13 rad from the wrist singularity the LU solve succeeds with rates near 1e16 rad/s.
    q = puma.qn.copy()
    q[4] = 1e-13
    xdot = np.array([0.1, -0.05, 0.02, 0.0, 0.1, 0.0])
    s = np.linalg.svd(puma.jacobian(q), compute_uv=False)
    assert s.min() / s.max() < 1e-10
    with pytest.raises(ricon.exceptions.SingularError, match="σmin/σmax"):
        puma.resolved_rate_step(q, xdot, 1e-3)
    q[4] = 0.1
    _, qd, _ = puma.resolved_rate_step(q, xdot, 1e-3)
    np.testing.assert_allclose(puma.jacobian(q) @ qd, xdot, atol=1e-12)
