"""Arm controllers (SCOPE 6.2), each a ``Controller`` that ``ricon.sim.simulate`` runs in Rust or
that a real-time loop can ``step``.

- ``PD(kp, kd)``, ``PID(kp, ki, kd)``: independent-joint control, e = q_d − q;
- ``PDGravity(robot, kp, kd)``: PD plus the gravity torque of ``robot`` (Takegaki & Arimoto 1981);
- ``ComputedTorque(robot, kp, kd)``: τ = M̂(q̈_d + Kd ė + Kp e) + Ĉq̇ + ĝ with ``robot`` as the model
  (pass a model with parameter errors to study robustness);
- ``FeedForward(robot, kp, kd)``: the model torque of the desired motion plus PD.

Gains are per joint (arrays) or one value for all joints (then ``PD`` and ``PID`` need ``dof=``).
"""

from ricon._ricon import PD, PID, ComputedTorque, Controller, FeedForward, PDGravity

__all__ = ["PD", "PID", "ComputedTorque", "Controller", "FeedForward", "PDGravity"]
