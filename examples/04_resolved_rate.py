"""Resolved-rate motion
====================

Resolved-rate motion past the wrist singularity: plain vs singularity-robust inverse.

The tool moves along x with fixed orientation on a line passing 2 mm from a pose where the wrist
is singular (q5 = 0). The plain inverse Jacobian asks joints 4 and 6 for a half turn in a few
milliseconds; the singularity-robust inverse of Nakamura & Hanafusa bounds the rates and pays with
a small path error.
"""

import numpy as np

import ricon

puma = ricon.models.puma560()
q_singular = puma.qn.copy()
q_singular[4] = 0.0
start = puma.forward_kinematics(q_singular)
start[0, 3] -= 0.1  # begin 10 cm before the singular pose
start[1, 3] += 0.002  # and pass 2 mm beside it
q0 = puma.inverse_kinematics(start, "ruf").q
xdot = np.array([0.1, 0.0, 0.0, 0.0, 0.0, 0.0])  # 0.1 m/s along x
dt, steps = 1e-3, 2000

for label, gains in (("plain inverse", {}), ("SR inverse", {"k0": 2e-3, "w0": 4e-3})):
    q, peak = q0.copy(), 0.0
    for _ in range(steps):
        q, rates, k = puma.resolved_rate_step(q, xdot, dt, **gains)
        peak = max(peak, float(np.abs(rates[[3, 5]]).max()))
    goal = start[:3, 3] + xdot[:3] * dt * steps
    error = np.linalg.norm(puma.forward_kinematics(q)[:3, 3] - goal)
    print(
        f"{label:13}: peak wrist rate {peak:7.2f} rad/s, final position error {error * 1e3:.2f} mm"
    )
