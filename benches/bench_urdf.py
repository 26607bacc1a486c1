"""ricon's URDF arms against Pinocchio: the UR5 and the Panda of ``ricon/data/urdf`` loaded by both,
FK, base-frame Jacobian, RNEA and mass matrix compared to 1e-10 on seeded random states, then
timed side by side. Pinocchio merges fixed-attached links as ricon does; the Panda's fingers
(prismatic joints off the chain) are locked and given zero inertia so both see the same arm.
Run by ``make bench``."""

import pathlib

import numpy as np
import pinocchio as pin
from bench_kinematics import best_time, print_table

import ricon
from ricon import data

DATA = data.path("urdf")
ARMS = [("ur5_robot.urdf", "base_link", "tool0"), ("panda.urdf", "panda_link0", "panda_hand")]


def pinocchio_arm(path: pathlib.Path, tip: str):
    full = pin.buildModelFromUrdf(str(path))
    fingers = [i for i, n in enumerate(full.names) if "finger" in n]
    for i in fingers:
        full.inertias[i] = pin.Inertia.Zero()
    model = pin.buildReducedModel(full, fingers, pin.neutral(full)) if fingers else full
    return model, model.createData(), model.getFrameId(tip)


def timings(file, ours, model, data, q, qd, qdd) -> list:
    return [
        (
            f"{file}: FK",
            best_time(lambda: ours.forward_kinematics(q)),
            "pin framesForwardKinematics",
            best_time(lambda: pin.framesForwardKinematics(model, data, q)),
        ),
        (
            f"{file}: RNEA",
            best_time(lambda: ours.inverse_dynamics(q, qd, qdd)),
            "pin rnea",
            best_time(lambda: pin.rnea(model, data, q, qd, qdd)),
        ),
        (
            f"{file}: mass matrix",
            best_time(lambda: ours.mass_matrix(q)),
            "pin crba",
            best_time(lambda: pin.crba(model, data, q)),
        ),
    ]


def main() -> None:
    rng = np.random.default_rng(0)
    rows = []
    for file, base, tip in ARMS:
        ours = ricon.models.from_urdf(DATA / file, base, tip)
        model, data, frame = pinocchio_arm(DATA / file, tip)
        n = ours.dof
        assert model.nq == n, (model.nq, n)
        worst = 0.0
        for _ in range(50):
            q, qd, qdd = (rng.uniform(-2, 2, n) for _ in range(3))
            pin.framesForwardKinematics(model, data, q)
            worst = max(
                worst, np.abs(ours.forward_kinematics(q) - data.oMf[frame].homogeneous).max()
            )
            pin.computeJointJacobians(model, data, q)
            j = pin.getFrameJacobian(model, data, frame, pin.LOCAL_WORLD_ALIGNED)
            worst = max(worst, np.abs(ours.jacobian(q, frame="base") - j).max())
            tau = pin.rnea(model, data, q, qd, qdd)
            worst = max(worst, np.abs(ours.inverse_dynamics(q, qd, qdd) - tau).max())
            m = pin.crba(model, data, q)
            m = np.triu(m) + np.triu(m, 1).T
            worst = max(worst, np.abs(ours.mass_matrix(q) - m).max())
        assert worst < 1e-10, f"{file}: largest difference {worst:.2e}"
        print(f"{file} ({n} joints): FK, Jacobian, RNEA, M == Pinocchio to {worst:.1e}")
        rows += timings(file, ours, model, data, *(rng.uniform(-1, 1, n) for _ in range(3)))
    print()
    print_table(rows)


if __name__ == "__main__":
    main()
