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
:func:`from_urdf` reads any serial arm from a URDF file (base link to tip link; fixed joints
folded into the placements and the tool, fixed-attached inertials merged; meshes never read);
``ArmModel.to_urdf`` writes any arm back as URDF.
"""

import numpy as np

from ricon._ricon import PEDESTAL_HEIGHT, ArmModel, from_link_table, from_urdf
from ricon._ricon import puma560 as _puma560


def puma560(pedestal: bool = False) -> ArmModel:
    """The canonical PUMA 560; ``pedestal=True`` raises frame 0 to the shoulder height above the
    floor mounting (0.67183 m)."""
    robot = _puma560()
    if pedestal:
        base = np.eye(4)
        base[2, 3] = PEDESTAL_HEIGHT
        robot.base = base
    return robot


__all__ = ["from_link_table", "from_urdf", "PEDESTAL_HEIGHT", "puma560"]
