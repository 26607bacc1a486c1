"""Trajectories
============

Joint and Cartesian trajectories for the PUMA 560: the 4-3-4 textbook case, time scheduling
under limits, Taylor's bounded-deviation line, and a taught program executed in simulation."""

import numpy as np

import ricon
from ricon import control, data, sim
from ricon import trajectory as tj

deg = np.pi / 180

# 4-3-4 rest to rest through 0, 10, 80, 90 degrees in 1, 2, 1 s.
t434 = tj.four_three_four(np.array([0.0, 10.0, 80.0, 90.0]) * deg, [1.0, 2.0, 1.0])
v, a = t434.velocity([1.0, 3.0])[:, 0] / deg, t434.acceleration([1.0, 3.0])[:, 0] / deg
print(f"4-3-4 at lift-off and set-down: velocity {v} deg/s, acceleration {a} deg/s²")

# The shortest spline through via points under velocity, acceleration and jerk limits.
via = np.array([[0.0, 0.0], [0.8, -0.4], [1.2, 0.6], [0.5, 1.0]])
s = tj.schedule(via, v_max=[1.0, 1.5], a_max=[2.0, 3.0], j_max=[10.0, 15.0])
print(
    f"scheduled: {s.trajectory.duration:.3f} s, intervals {np.round(s.durations, 3)}, {s.binding}"
)

# A 0.4 m straight line within 0.1 mm, knots placed by Taylor's midpoint tests.
puma = ricon.models.puma560()
T0 = puma.forward_kinematics(np.array([0.3, -0.6, 0.5, 0.4, 0.8, -0.2]))
T1 = T0.copy()
T1[:3, 3] += [0.25, 0.25, -0.2]
path = tj.taylor(puma, T0, T1, delta=1e-4)
print(f"Taylor: {len(path.r)} knots, true largest deviation {path.max_deviation * 1e3:.3f} mm")

# A taught program from TOML, played back and executed under computed torque.
program = tj.Program.load(data.path("programs/pick_and_place.toml"))
traj = program.play(puma)
res = sim.simulate(puma, control.ComputedTorque(puma, 400.0, 40.0), traj, dt=1e-3)
print(f"{program.name}: {len(program)} points, {traj.duration:.2f} s, ", end="")
print(f"largest tracking error {np.abs(res.error).max():.1e} rad")
