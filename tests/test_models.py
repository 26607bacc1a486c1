"""Robots by name: the packaged UR5 and Panda, example-robot-data's serial arms, and the
longest-chain rule of from_urdf without a tip."""

from importlib import metadata

import numpy as np
import pytest

import ricon
from ricon import data, models
from ricon.exceptions import ModelError

Q = np.random.default_rng(7).uniform(-1, 1, (20, 7))


def same_arm(a: ricon.ArmModel, b: ricon.ArmModel) -> bool:
    q = Q[:, : a.dof]
    return a.dof == b.dof and np.array_equal(a.forward_kinematics(q), b.forward_kinematics(q))


def test_packaged_arms_are_the_urdf_chains_the_tests_pin():
    ur5 = models.from_urdf(data.path("urdf/ur5_robot.urdf"), "base_link", "tool0")
    panda = models.from_urdf(data.path("urdf/panda.urdf"), tip="panda_hand")
    assert models.ur5().dof == 6 and same_arm(models.ur5(), ur5)
    assert models.panda().dof == 7 and same_arm(models.panda(), panda)


def test_without_a_tip_ties_for_the_longest_chain_list_the_end_links():
    with pytest.raises(ModelError, match=r'\["ee_link", "tool0"\] with 6 moving joints'):
        models.from_urdf(data.path("urdf/ur5_robot.urdf"), "base_link")
    with pytest.raises(ModelError, match=r'\["panda_leftfinger", "panda_rightfinger"\] with 8'):
        models.from_urdf(data.path("urdf/panda.urdf"))


def chain(joints: list[tuple[str, str, str]]) -> str:
    names = [joints[0][0], *(child for _, child, _ in joints)]
    links = "".join(f'<link name="{n}"/>' for n in names)
    body = "".join(
        f'<joint name="j{k}" type="{kind}"><parent link="{p}"/><child link="{c}"/>'
        '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'
        for k, (p, c, kind) in enumerate(joints)
    )
    return f'<robot name="t">{links}{body}</robot>'


def test_without_a_tip_the_longest_chain_in_moving_joints_is_the_arm(tmp_path):
    path = tmp_path / "tree.urdf"
    path.write_text(
        chain(
            [
                ("base", "l1", "revolute"),
                ("l1", "camera", "fixed"),
                ("l1", "l2", "prismatic"),
                ("base", "side", "revolute"),
                ("l2", "flange", "fixed"),
            ]
        )
    )
    assert same_arm(models.from_urdf(path), models.from_urdf(path, tip="flange"))
    path.write_text(chain([("base", "l1", "revolute"), ("l1", "a", "fixed"), ("l1", "b", "fixed")]))
    with pytest.raises(ModelError, match=r'branches into end links \["a", "b"\] with 1 moving'):
        models.from_urdf(path)


def has_robot_data() -> bool:
    try:
        metadata.distribution("example-robot-data")
    except metadata.PackageNotFoundError:
        return False
    return True


@pytest.mark.skipif(not has_robot_data(), reason="needs the robots extra")
def test_example_robot_data_arms_load_by_name():
    names = models.available()
    assert names == sorted(models.ROBOTS)
    for name in names:
        arm = models.load(name)
        q = Q[:, : arm.dof]
        assert arm.dof >= 2 and np.isfinite(arm.forward_kinematics(q)).all(), name
    # The packaged UR5 and Panda are these files.
    assert same_arm(models.load("ur5"), models.ur5())
    assert same_arm(models.load("panda"), models.panda())
    with pytest.raises(ModelError, match="no arm named 'r2d2'.*'ur5'"):
        models.load("r2d2")


def test_without_the_robots_extra_the_error_names_it(monkeypatch):
    def missing(name: str):
        raise metadata.PackageNotFoundError(name)

    monkeypatch.setattr(metadata, "distribution", missing)
    for call in (models.available, lambda: models.load("ur5")):
        with pytest.raises(ModelError, match=r"pip install 'ricon\[robots\]'"):
            call()
