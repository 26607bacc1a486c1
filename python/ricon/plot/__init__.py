"""Plots of robots and their motion (matplotlib, imported only when this module is used)."""

from ricon.plot.arm import arm_3d, configure_3d

__all__ = ["arm_3d", "configure_3d"]
