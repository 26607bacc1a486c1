"""Closed-form PUMA 560 inverse kinematics: FK∘IK on every branch, geometric labels, batches."""

import numpy as np
import pytest

import ricon
from ricon import transforms as tf
from ricon.exceptions import ArgumentError, InvalidTransformError, ModelError, NonFiniteError


def geometric_label(puma, q):
    """The branch label read off the link frames: arm in front of / behind the shoulder, elbow
    above / below the shoulder–wrist line, and the sign of q5 (Robotics Toolbox convention)."""
    frames = puma.link_frames(q)
    shoulder, elbow, wrist = frames[1][:3, 3], frames[2][:3, 3], frames[4][:3, 3]
    x1 = np.array([np.cos(q[0]), np.sin(q[0]), 0.0])
    reach = (wrist - shoulder) @ x1
    arm = "r" if reach >= 0 else "l"
    # Height of the elbow above the shoulder–wrist line, in the arm plane (x1, z0).
    e = np.array([(elbow - shoulder) @ x1, elbow[2] - shoulder[2]])
    w = np.array([reach, wrist[2] - shoulder[2]])
    above = np.sign(w[0]) * (w[0] * e[1] - w[1] * e[0]) > 0
    return arm + ("u" if above else "d") + ("f" if np.sin(q[4]) > 0 else "n")


def test_every_branch_reproduces_the_pose_with_its_label(puma, rng):
    qs = rng.uniform(-np.pi, np.pi, (200, 6))
    for q in qs:
        T = puma.forward_kinematics(q)
        sols = puma.inverse_kinematics_all(T, residuals=True)
        assert [s.config for s in sols] == ["lun", "luf", "ldn", "ldf", "run", "ruf", "rdn", "rdf"]
        for s in sols:
            assert s.success and s.reason is None
            np.testing.assert_allclose(puma.forward_kinematics(s.q), T, atol=1e-10)
            assert s.position_error < 1e-10 and s.rotation_error < 1e-10
            assert geometric_label(puma, s.q) == s.config
        own = puma.inverse_kinematics(T, geometric_label(puma, q))
        diff = np.angle(np.exp(1j * (own.q - q)))
        assert np.abs(diff).max() < 1e-8


def test_qn_is_the_toolbox_ruf_branch(puma):
    s = puma.inverse_kinematics(puma.forward_kinematics(puma.qn), "ruf", respect_limits=True)
    assert s.success
    np.testing.assert_allclose(np.angle(np.exp(1j * (s.q - puma.qn))), 0, atol=1e-12)


def test_batch_is_identical_to_single(puma, rng):
    qs = rng.uniform(-np.pi, np.pi, (600, 6))
    Ts = puma.forward_kinematics(qs)
    allb = puma.inverse_kinematics_all(Ts, residuals=True)
    one = puma.inverse_kinematics(Ts, "rdf")
    assert allb.q.shape == (600, 8, 6) and allb.success.shape == (600, 8)
    assert one.q.shape == (600, 6) and one.config == "rdf"
    for i in (0, 299, 599):
        single = puma.inverse_kinematics_all(Ts[i], residuals=True)
        for k, s in enumerate(single):
            np.testing.assert_array_equal(allb.q[i, k], s.q)
            assert allb.position_error[i, k] == s.position_error
        np.testing.assert_array_equal(one.q[i], single[7].q)


def test_unreachable_poses_fail_with_a_reason_never_silently(puma):
    far = puma.inverse_kinematics(tf.trans(1.5, 0, 0), "lun")
    assert not far.success and np.all(np.isnan(far.q))
    assert "reaches from" in far.reason and far.failure_code == 2 and far.status == "out_of_reach"
    inside = puma.inverse_kinematics(tf.trans(0.05, 0.0, 0.3), "run")
    assert not inside.success and "shoulder offset" in inside.reason and inside.failure_code == 1
    batch = puma.inverse_kinematics_all(
        np.stack([tf.trans(1.5, 0, 0), puma.forward_kinematics(puma.qn)])
    )
    assert not batch.success[0].any() and batch.success[1].all()
    assert set(batch.failure_code[0]) == {2}
    assert batch.status.shape == (2, 8) and set(batch.status[0]) == {"out_of_reach"}
    assert set(batch.status[1]) == {"solved"} and inside.status == "inside_shoulder_offset"
    assert ricon.IKSolution.REASONS[2] == "out of reach"


def test_wrist_singularity_keeps_joint_4(puma):
    q = np.array([0.3, 0.5, -0.4, 1.0, 0.0, -0.7])
    T = puma.forward_kinematics(q)
    s = puma.inverse_kinematics(T, geometric_label(puma, np.r_[q[:4], -1e-3, q[5]]), theta4_ref=1.0)
    assert s.wrist_singular and s.success
    np.testing.assert_allclose(s.q, q, atol=1e-12)
    np.testing.assert_allclose(puma.forward_kinematics(s.q), T, atol=1e-12)


def test_joint_limits_and_options(puma):
    T = puma.forward_kinematics(puma.qn)
    sols = puma.inverse_kinematics_all(T, respect_limits=True)
    for s in sols:
        if s.success:
            puma.check_limits(s.q)
            assert s.status == "solved"
        else:
            assert "outside its limits" in s.reason and s.failure_code == 3
            assert s.status == "joint_limit"
    fast = puma.inverse_kinematics(T, "ruf")
    assert fast.position_error is None and fast.rotation_error is None and fast.success
    plain = puma.inverse_kinematics_all(puma.forward_kinematics(np.tile(puma.qn, (3, 1))))
    assert plain.position_error is None and plain.rotation_error is None
    # A checked branch's residual is that of FK of its q computed here.
    s = puma.inverse_kinematics(T, "ruf", residuals=True)
    moved = np.linalg.norm(puma.forward_kinematics(s.q)[:3, 3] - T[:3, 3])
    assert abs(s.position_error - moved) < 1e-15 and s.position_error < 1e-12


def test_bad_input(puma):
    with pytest.raises(ArgumentError, match="three letters"):
        puma.inverse_kinematics(np.eye(4), "lux")
    bad = np.eye(4)
    bad[0, 0] = 2.0
    with pytest.raises(InvalidTransformError):
        puma.inverse_kinematics(bad)
    bad = np.eye(4)
    bad[1, 3] = np.nan
    with pytest.raises(NonFiniteError):
        puma.inverse_kinematics_all(np.stack([np.eye(4), bad]))
    with pytest.raises(NonFiniteError):
        puma.inverse_kinematics(np.eye(4), theta4_ref=np.nan)
    arm = ricon.ArmModel([ricon.Link("revolute", a=0.3), ricon.Link("revolute", a=0.2)])
    assert not arm.has_closed_form_ik
    with pytest.raises(ModelError, match="6 joints"):
        arm.inverse_kinematics(np.eye(4))
