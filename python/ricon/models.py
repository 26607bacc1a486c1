"""Built-in robot models.

:func:`puma560` is the canonical Unimation PUMA 560 in standard DH form:

- kinematics: a2 = 0.4318, a3 = 0.0203, d3 = 0.15005, d4 = 0.4318 m,
  alpha = (90, 0, -90, 90, -90, 0) deg (Paul's twists), the consensus of Corke &
  Armstrong-Helouvry, "A search for consensus among model parameters reported for the PUMA 560
  robot", ICRA 1994; frame 0 at the shoulder, the 0.67183 m pedestal (Armstrong, Khatib & Burdick,
  ICRA 1986) as the optional base transform ``pedestal=True``;
- link masses, centres of mass and inertias: Armstrong, Khatib & Burdick 1986 in standard DH
  frames as given by Corke & Armstrong-Helouvry 1994 (with Tarn's corrections for links 2 and 3);
- actuators (motor inertia, gear ratio, viscous and Coulomb friction at the motor): Corke &
  Armstrong-Helouvry 1994;
- joint limits: Wang & Chen, IEEE Trans. Robotics and Automation 7(4), 1991;
- named configurations qz (zero), qr (ready, arm up), qs (stretched along x), qn (nominal,
  non-singular), as in Corke's Robotics Toolbox.

:func:`from_link_table` reads the TOML link table ``ArmModel.to_link_table`` writes;
:func:`from_urdf` reads any serial arm from a URDF file (base link to tip link, by default the
longest chain in moving joints; fixed joints folded into the placements and the tool,
fixed-attached inertials merged; meshes never read); ``ArmModel.to_urdf`` writes any arm back as
URDF.

:func:`ur5` and :func:`panda` read the URDFs shipped in the package (from ``example-robot-data``
6.0.0, licences alongside in ``ricon/data/urdf``). With the ``robots`` extra installed
(``pip install 'ricon[robots]'``), :func:`available` names the serial arms of
``example-robot-data`` and :func:`load` reads one.
"""

from importlib import metadata
from pathlib import Path

import numpy as np

from ricon import data
from ricon._ricon import PEDESTAL_HEIGHT, ArmModel, from_link_table, from_urdf
from ricon._ricon import puma560 as _puma560
from ricon.exceptions import ModelError

#: Serial arms of ``example-robot-data``: name -> (URDF path under its ``robots`` folder, base,
#: tip). A tip is named only where the longest-chain rule ties (two tool frames on the UR
#: flange, a gripper's fingers) or would take a gripper joint into the arm.
ROBOTS: dict[str, tuple[str, str | None, str | None]] = {
    "double_pendulum": ("double_pendulum_description/urdf/double_pendulum.urdf", None, None),
    "kinova": ("kinova_description/robots/kinova.urdf", None, "j2s6s200_end_effector"),
    "panda": ("panda_description/urdf/panda.urdf", None, "panda_hand"),
    "so100": ("so_arm_description/urdf/so100.urdf", None, "gripper"),
    "ur3": ("ur_description/urdf/ur3_robot.urdf", "base_link", "tool0"),
    "ur5": ("ur_description/urdf/ur5_robot.urdf", "base_link", "tool0"),
    "ur10": ("ur_description/urdf/ur10_robot.urdf", "base_link", "tool0"),
    "xarm7": ("xarm_description/urdf/xarm7.urdf", None, None),
    "z1": ("z1_description/urdf/z1.urdf", None, "gripperStator"),
}


def puma560(pedestal: bool = False) -> ArmModel:
    """The canonical PUMA 560; ``pedestal=True`` raises frame 0 to the shoulder height above the
    floor mounting (0.67183 m)."""
    robot = _puma560()
    if pedestal:
        base = np.eye(4)
        base[2, 3] = PEDESTAL_HEIGHT
        robot.base = base
    return robot


def ur5() -> ArmModel:
    """The Universal Robots UR5 of the packaged URDF, from ``base_link`` to the flange ``tool0``
    (6 revolute joints)."""
    return from_urdf(data.path("urdf/ur5_robot.urdf"), "base_link", "tool0")


def panda() -> ArmModel:
    """The Franka Emika Panda of the packaged URDF, from ``panda_link0`` to ``panda_hand`` (7
    revolute joints; the fingers branch off the hand and are not part of the arm)."""
    return from_urdf(data.path("urdf/panda.urdf"), tip="panda_hand")


def _robots_folder() -> Path:
    """The ``robots`` folder of the installed ``example-robot-data`` (a cmeel package: its files
    live under ``cmeel.prefix/share``), or ModelError naming the extra."""
    try:
        dist = metadata.distribution("example-robot-data")
    except metadata.PackageNotFoundError:
        raise ModelError(
            "the example-robot-data arms need the robots extra: pip install 'ricon[robots]'"
        ) from None
    return Path(str(dist.locate_file("cmeel.prefix/share/example-robot-data/robots")))


def available() -> list[str]:
    """The names :func:`load` accepts: the serial arms of ``example-robot-data`` (sorted);
    ModelError naming the ``robots`` extra when it is not installed."""
    folder = _robots_folder()
    return sorted(name for name, (file, _, _) in ROBOTS.items() if (folder / file).is_file())


def load(name: str) -> ArmModel:
    """The serial arm ``name`` (one of :func:`available`) read from ``example-robot-data``;
    ModelError for an unknown name (listing the known ones) or without the ``robots`` extra."""
    if name not in ROBOTS:
        raise ModelError(f"no arm named {name!r} in example-robot-data; known: {sorted(ROBOTS)}")
    file, base, tip = ROBOTS[name]
    return from_urdf(_robots_folder() / file, base, tip)


__all__ = [
    "available",
    "from_link_table",
    "from_urdf",
    "load",
    "panda",
    "PEDESTAL_HEIGHT",
    "puma560",
    "ROBOTS",
    "ur5",
]
