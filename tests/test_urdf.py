"""URDF arms from Python: the shipped UR5 and Panda load, agree with RNEA = Lagrange checks
through the Jacobian (finite differences), solve numeric IK, and bad files raise ModelError."""

import numpy as np
import pytest

import ricon
from ricon import data
from ricon.exceptions import ModelError

DATA = data.path("urdf")


def test_shipped_arms_load_and_their_jacobian_is_the_derivative_of_fk():
    for file, base, tip, n in (
        ("ur5_robot.urdf", "base_link", "tool0", 6),
        ("panda.urdf", None, "panda_hand", 7),
    ):
        arm = ricon.models.from_urdf(DATA / file, base, tip)
        assert arm.dof == n
        q = np.random.default_rng(n).uniform(-1, 1, n)
        j = arm.jacobian(q, frame="base")
        h = 1e-6
        for k in range(n):
            dq = np.zeros(n)
            dq[k] = h
            t1, t0 = arm.forward_kinematics(q + dq), arm.forward_kinematics(q - dq)
            np.testing.assert_allclose((t1[:3, 3] - t0[:3, 3]) / (2 * h), j[:3, k], atol=1e-8)
        t = arm.forward_kinematics(q)
        s = arm.inverse_kinematics_numeric(t, np.zeros(n), restarts=5)
        assert s.success and s.position_error < 1e-10


def test_bad_files_raise_model_errors(tmp_path):
    with pytest.raises(ModelError, match="cannot read"):
        ricon.models.from_urdf(tmp_path / "missing.urdf")
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot><link name='a'")
    with pytest.raises(ModelError, match="bad.urdf"):
        ricon.models.from_urdf(bad)
    with pytest.raises(ModelError, match="branches"):
        ricon.models.from_urdf(DATA / "ur5_robot.urdf", "base_link")


def test_link_tables_round_trip(tmp_path):
    for arm in (
        ricon.models.puma560(pedestal=True),
        ricon.models.from_urdf(DATA / "ur5_robot.urdf", "base_link", "tool0"),
    ):
        path = tmp_path / "arm.toml"
        arm.to_link_table(path)
        back = ricon.models.from_link_table(path)
        q = np.random.default_rng(0).uniform(-1, 1, (20, arm.dof))
        np.testing.assert_array_equal(back.forward_kinematics(q), arm.forward_kinematics(q))
        np.testing.assert_array_equal(back.mass_matrix(q), arm.mass_matrix(q))
    bad = tmp_path / "bad.toml"
    bad.write_text('name = "x"\ndof = 1\n[[link]]\nform = "dh"\nkind = "ball"\n')
    with pytest.raises(ModelError, match="ball"):
        ricon.models.from_link_table(bad)


def test_urdf_written_back_reads_to_the_same_arm(tmp_path):
    puma = ricon.models.puma560(pedestal=True)
    path = tmp_path / "puma.urdf"
    text = puma.to_urdf(path)
    assert path.read_text() == text and "<robot" in text
    back = ricon.models.from_urdf(path)
    rng = np.random.default_rng(3)
    q, qd, qdd = rng.uniform(-1, 1, (3, 20, 6))
    np.testing.assert_allclose(back.forward_kinematics(q), puma.forward_kinematics(q), atol=1e-12)
    np.testing.assert_allclose(back.mass_matrix(q), puma.mass_matrix(q), atol=1e-12)
    np.testing.assert_allclose(
        back.inverse_dynamics(q, qd, qdd), puma.inverse_dynamics(q, qd, qdd), atol=1e-11
    )
    with pytest.raises(ModelError, match="cannot write"):
        puma.to_urdf(tmp_path / "missing" / "x.urdf")


def test_bad_files_say_where(tmp_path):
    bad = tmp_path / "where.urdf"
    bad.write_text('<robot name="r">\n  <link name="a">\n  <origin xyz="0 0"/>\n</robot>')
    with pytest.raises(
        ModelError, match=r"where.urdf: 3:3: <origin xyz=\"0 0\">: expected 3 numbers"
    ):
        ricon.models.from_urdf(bad)
