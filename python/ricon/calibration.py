"""Kinematic calibration and compensation (SCOPE 2.12).

- ``identify(robot, qs, measured, length=1.0)`` — the errors of every DH parameter
  [a, α, d, θ-offset] from measured tool positions (K, 3) or whole poses (K, 4, 4) at joints
  (K, n), by iterated minimum-norm least squares; a pose's orientation error (rad) counts as
  ``length`` metres per radian. A ``Calibration`` with ``delta`` (n, 4), the corrected ``model``,
  RMS residuals before and after, the identifiable ``rank`` and the Borm–Menq ``observability``
  index of the pose set.
- ``observability(robot, qs, measure="positions")`` — rank and index of a set of configurations
  before measuring them (``measure="poses"`` for full poses).
- ``select_poses(robot, candidates, count)`` — which of the candidate configurations to measure:
  greedy D-optimal picks, which raise the observability index over a random choice.
- ``perturbed(robot, delta)`` — the arm with DH errors added (to simulate a real arm).
- ``compensate(nominal, real, q)`` — joints that bring the real arm to the nominal pose at q.
"""

from ricon._ricon import (
    Calibration,
    Observability,
    compensate,
    identify,
    observability,
    perturbed,
    select_poses,
)

__all__ = [
    "Calibration",
    "Observability",
    "compensate",
    "identify",
    "observability",
    "perturbed",
    "select_poses",
]
