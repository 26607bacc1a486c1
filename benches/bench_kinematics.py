"""ricon against Pinocchio and the Robotics Toolbox for Python, side by side, from Python.

All three libraries get the same PUMA 560 (standard DH, frame 0 at the shoulder, d1 = 0, no base
or tool transform) and the same seeded random inputs. The script first checks that they agree:

- forward kinematics: ricon == Pinocchio ``data.oMi[6]`` == RTB ``fkine`` (ETS and DH paths);
- the base-frame Jacobian [v; w]: ricon == Pinocchio ``LOCAL_WORLD_ALIGNED`` == RTB ``jacob0``;
- closed-form IK: every one of ricon's eight labelled branches equals RTB ``ikine_a`` with the
  same label, modulo 2 pi (poses where either reports failure or the wrist is near-singular are
  skipped);
- ricon's batch calls equal its single calls.

It then times, best of several ``timeit`` repeats:

1. one forward kinematics from Python (Pinocchio ``forwardKinematics``, RTB ``ets.fkine`` and the
   DH ``fkine``);
2. one Jacobian (Pinocchio ``computeJointJacobians`` + ``getJointJacobian``, RTB ``jacob0``);
3. a batch of 100,000 configurations: one ricon call against a Python loop over Pinocchio (timed
   on a subset, per sample). The Pinocchio FK loop only calls ``forwardKinematics`` and does not
   read the pose back, which favours Pinocchio. ricon's batches run on all cores;
4. closed-form IK: ricon's ``"lun"`` branch and all eight branches against RTB ``ikine_a``
   (which has no all-branch call, so eight calls), and ricon's all-branch IK of 100,000 poses.

The ratio is peer time / ricon time: above 1 means ricon is faster. Run by ``make bench``.
"""

import os
import platform
import timeit
from collections.abc import Callable

import numpy as np
import pinocchio as pin
import roboticstoolbox as rtb
from spatialmath import SE3

import ricon

SEED = 20240611
N_BATCH = 100_000  # configurations / poses in a batch
N_PEER_LOOP = 20_000  # of which a Python loop over Pinocchio times this many
N_RTB_IK = 100  # poses for the RTB ikine_a estimate of the batch (x 8 branches)
N_CHECK = 100  # random configurations for the FK and Jacobian cross-checks
N_CHECK_IK = 20  # random poses for the IK cross-check (x 8 branches)
REPEAT = 7  # timeit repeats, the best is kept
MIN_TIME = 0.05  # seconds per repeat, at least
WRIST_NEAR_SINGULAR = 1e-6  # |sin q5| below this skips the IK cross-check
LABELS = ["lun", "luf", "ldn", "ldf", "run", "ruf", "rdn", "rdf"]
PIN_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
EE = 6  # Pinocchio joint index of the last joint (0 is the universe)


# --- the three models ---------------------------------------------------------------------------


def build_puma560_pin() -> pin.Model:
    """The DH PUMA 560 as a Pinocchio model: data.oMi[6] is the DH T6 (the last DH frame is I)."""
    d = [0.0, 0.0, 0.15005, 0.4318, 0.0, 0.0]
    a = [0.0, 0.4318, 0.0203, 0.0, 0.0, 0.0]
    alpha = np.deg2rad([90.0, 0.0, -90.0, 90.0, -90.0, 0.0])

    def dh_frame(i: int) -> pin.SE3:
        tz = pin.SE3(np.eye(3), np.array([0.0, 0.0, d[i]]))
        tx = pin.SE3(np.eye(3), np.array([a[i], 0.0, 0.0]))
        rx = pin.SE3(pin.utils.rotate("x", alpha[i]), np.zeros(3))
        return tz * tx * rx

    model = pin.Model()
    parent = 0
    for i in range(6):
        placement = pin.SE3.Identity() if i == 0 else dh_frame(i - 1)
        parent = model.addJoint(parent, pin.JointModelRZ(), placement, f"j{i + 1}")
    return model


def build_puma560_rtb() -> tuple[rtb.DHRobot, rtb.ETS]:
    """RTB's DH PUMA 560 with frame 0 at the shoulder (RTB stores d1 = 0.672), and its ETS."""
    dh = rtb.models.DH.Puma560()
    dh.links[0].d = 0.0
    # A fresh DHRobot, since the ETS of a robot is cached when it is built.
    fresh = rtb.DHRobot([rtb.RevoluteDH(d=L.d, a=L.a, alpha=L.alpha) for L in dh.links])
    return dh, fresh.ets()


# --- timing and formatting ----------------------------------------------------------------------


def best_time(fn: Callable[[], object]) -> float:
    """Best time of one call to fn in seconds, over REPEAT repeats of at least MIN_TIME each."""
    number = 1
    while (elapsed := timeit.timeit(fn, number=number)) < MIN_TIME:
        number = max(2 * number, int(1.2 * number * MIN_TIME / max(elapsed, 1e-9)))
    return min(timeit.repeat(fn, number=number, repeat=REPEAT)) / number


def fmt_time(seconds: float) -> str:
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("us", 1e-6)):
        if seconds >= scale:
            return f"{seconds / scale:8.2f} {unit}"
    return f"{seconds / 1e-9:8.1f} ns"


def print_table(rows: list[tuple[str, float, str, float | None]]) -> None:
    """Rows of (operation, ricon time, peer, peer time or None); one line per peer."""
    header = f"{'operation':<46} {'ricon':>11}   {'peer':<42} {'peer time':>11} {'ratio':>8}"
    print(header)
    print("-" * len(header))
    previous = None
    for op, t_ricon, peer, t_peer in rows:
        first = op != previous
        previous = op
        left = f"{op:<46} {fmt_time(t_ricon):>11}" if first else " " * 58
        if t_peer is None:
            print(f"{left}   {peer}")
        else:
            print(f"{left}   {peer:<42} {fmt_time(t_peer):>11} {t_peer / t_ricon:7.1f}x")


# --- peers' per-call functions ------------------------------------------------------------------


def pin_fk(model: pin.Model, data: pin.Data, q: np.ndarray) -> np.ndarray:
    pin.forwardKinematics(model, data, q)
    return data.oMi[EE].homogeneous


def pin_jacobian(model: pin.Model, data: pin.Data, q: np.ndarray) -> np.ndarray:
    pin.computeJointJacobians(model, data, q)
    return pin.getJointJacobian(model, data, EE, PIN_LWA)


def wrap(angle: np.ndarray) -> np.ndarray:
    """Angles to [-pi, pi)."""
    return (angle + np.pi) % (2 * np.pi) - np.pi


# --- cross-checks -------------------------------------------------------------------------------


def check_fk_and_jacobian(puma, model, data, dh, ets, qs: np.ndarray) -> None:
    fk_batch = puma.forward_kinematics(qs)
    jac_batch = puma.jacobian(qs)
    for k, q in enumerate(qs):
        t = puma.forward_kinematics(q)
        np.testing.assert_array_equal(fk_batch[k], t, err_msg="ricon FK batch != single")
        np.testing.assert_allclose(t, pin_fk(model, data, q), rtol=0, atol=1e-12)
        np.testing.assert_allclose(t, ets.fkine(q).A, rtol=0, atol=1e-12)
        np.testing.assert_allclose(t, dh.fkine(q).A, rtol=0, atol=1e-12)
        j = puma.jacobian(q, frame="base")
        np.testing.assert_array_equal(jac_batch[k], j, err_msg="ricon Jacobian batch != single")
        np.testing.assert_allclose(j, pin_jacobian(model, data, q), rtol=0, atol=1e-12)
        np.testing.assert_allclose(j, ets.jacob0(q), rtol=0, atol=1e-12)
        np.testing.assert_allclose(j, dh.jacob0(q), rtol=0, atol=1e-12)
    print(f"FK and Jacobian: ricon == Pinocchio == RTB (ETS, DH) to 1e-12 on {len(qs)} random q")


def check_ik(puma, dh, poses: np.ndarray) -> None:
    batch = puma.inverse_kinematics_all(poses)
    assert list(batch.config) == LABELS, batch.config
    compared = skipped = 0
    for k, t in enumerate(poses):
        branches = puma.inverse_kinematics_all(t)
        for j, (label, sol) in enumerate(zip(LABELS, branches, strict=True)):
            assert sol.config == label, (sol.config, label)
            np.testing.assert_array_equal(batch.q[k, j], sol.q, err_msg="ricon IK batch != single")
            assert batch.success[k, j] == sol.success
            ref = dh.ikine_a(SE3(t, check=False), label)
            both = sol.success and ref.success and np.all(np.isfinite(ref.q))
            near_singular = min(abs(np.sin(sol.q[4])), abs(np.sin(ref.q[4]))) < WRIST_NEAR_SINGULAR
            if not both or sol.wrist_singular or near_singular:
                skipped += 1
                continue
            err = np.abs(wrap(sol.q - ref.q)).max()
            assert err < 1e-8, f"pose {k}, branch {label}: ricon {sol.q} RTB {ref.q} ({err:.3g})"
            compared += 1
    print(
        f"IK: ricon == RTB ikine_a (mod 2 pi, 1e-8) on {compared} branch solutions of "
        f"{len(poses)} random poses x 8 labels ({skipped} skipped)"
    )


# --- timings ------------------------------------------------------------------------------------


def time_single(puma, model, data, dh, ets, q: np.ndarray) -> list:
    out4 = np.empty((4, 4))
    out6 = np.empty((6, 6))
    t_fk = best_time(lambda: puma.forward_kinematics(q))
    t_fk_out = best_time(lambda: puma.forward_kinematics(q, out=out4))
    t_jac = best_time(lambda: puma.jacobian(q))
    t_jac_out = best_time(lambda: puma.jacobian(q, out=out6))
    t_pin_fk = best_time(lambda: pin.forwardKinematics(model, data, q))
    # Like for like: the pose as a (4, 4) array, which is what ricon's call returns.
    t_pin_pose = best_time(lambda: pin_fk(model, data, q))
    t_pin_jac = best_time(lambda: pin_jacobian(model, data, q))
    t_ets_fk = best_time(lambda: ets.fkine(q))
    t_ets_jac = best_time(lambda: ets.jacob0(q))
    t_dh_fk = best_time(lambda: dh.fkine(q))
    t_dh_jac = best_time(lambda: dh.jacob0(q))
    rows = []
    for op, t in (("FK, one q", t_fk), ("FK, one q, out=", t_fk_out)):
        rows += [
            (op, t, "pinocchio forwardKinematics", t_pin_fk),
            (op, t, "pinocchio FK + oMi[6].homogeneous", t_pin_pose),
            (op, t, "RTB ets.fkine", t_ets_fk),
            (op, t, "RTB DH fkine", t_dh_fk),
        ]
    for op, t in (("Jacobian, one q", t_jac), ("Jacobian, one q, out=", t_jac_out)):
        rows += [
            (op, t, "pinocchio computeJointJacobians+get", t_pin_jac),
            (op, t, "RTB ets.jacob0", t_ets_jac),
            (op, t, "RTB DH jacob0", t_dh_jac),
        ]
    return rows


def time_batch(puma, model, data, qs: np.ndarray) -> list:
    n = len(qs)
    subset = [q.copy() for q in qs[:N_PEER_LOOP]]
    out_fk = np.empty((n, 4, 4))
    out_jac = np.empty((n, 6, 6))

    def pin_fk_loop() -> None:
        for q in subset:
            pin.forwardKinematics(model, data, q)

    def pin_jac_loop() -> None:
        for q in subset:
            pin.computeJointJacobians(model, data, q)
            pin.getJointJacobian(model, data, EE, PIN_LWA)

    t_pin_fk = best_time(pin_fk_loop) / len(subset)
    t_pin_jac = best_time(pin_jac_loop) / len(subset)
    t_fk = best_time(lambda: puma.forward_kinematics(qs)) / n
    t_fk_out = best_time(lambda: puma.forward_kinematics(qs, out=out_fk)) / n
    t_jac = best_time(lambda: puma.jacobian(qs)) / n
    t_jac_out = best_time(lambda: puma.jacobian(qs, out=out_jac)) / n
    peer_fk = f"pinocchio, Python loop of {len(subset):,}"
    peer_jac = f"pinocchio, Python loop of {len(subset):,}"
    return [
        (f"FK, batch of {n:,}, per sample", t_fk, peer_fk, t_pin_fk),
        (f"FK, batch of {n:,}, out=, per sample", t_fk_out, peer_fk, t_pin_fk),
        (f"Jacobian, batch of {n:,}, per sample", t_jac, peer_jac, t_pin_jac),
        (f"Jacobian, batch of {n:,}, out=, per sample", t_jac_out, peer_jac, t_pin_jac),
    ]


def time_ik(puma, dh, poses: np.ndarray) -> list:
    t = poses[0]
    # RTB gets its poses as SE3, made outside the timing (ikine_a takes arrays only from RTB 1.5).
    t_se3 = SE3(t, check=False)
    few = [SE3(pose, check=False) for pose in poses[:N_RTB_IK]]

    def rtb_all_labels() -> None:
        for label in LABELS:
            dh.ikine_a(t_se3, label)

    def rtb_loop() -> None:
        for pose in few:
            for label in LABELS:
                dh.ikine_a(pose, label)

    # RTB ikine_a always checks its solution by FK, so ricon is timed against it with residuals.
    t_one = best_time(lambda: puma.inverse_kinematics(t, "lun", residuals=True))
    t_all = best_time(lambda: puma.inverse_kinematics_all(t, residuals=True))
    t_rtb_one = best_time(lambda: dh.ikine_a(t_se3, "lun"))
    t_rtb_all = best_time(rtb_all_labels)
    t_batch = best_time(lambda: puma.inverse_kinematics_all(poses))
    t_batch_checked = best_time(lambda: puma.inverse_kinematics_all(poses, residuals=True))
    t_rtb_batch = timeit.timeit(rtb_loop, number=1) / len(few) * len(poses)
    n = len(poses)
    return [
        ("IK 'lun', one pose, residuals", t_one, "RTB ikine_a 'lun'", t_rtb_one),
        ("IK all 8 branches, one pose, residuals", t_all, "RTB ikine_a x 8 labels", t_rtb_all),
        (f"IK all 8, batch of {n:,} poses", t_batch, "(no peer)", None),
        (
            f"IK all 8, batch of {n:,}, residuals",
            t_batch_checked,
            f"RTB ikine_a x 8, est. from {len(few)} poses",
            t_rtb_batch,
        ),
    ]


def time_numeric_ik(puma, ets, rng) -> list[tuple[str, float, str, float | None]]:
    """Numeric IK from random starts: the median time per pose (each call timed) and the worst
    pose error, ricon at 1e-10 against the Toolbox's C++ ik_LM and Python ikine_LM, the same
    poses (within the joint limits) and starts; and ricon's parallel batch of 10,000."""
    limits = np.asarray(puma.limits)
    lo, hi = np.maximum(limits[:, 0], -np.pi) * 0.9, np.minimum(limits[:, 1], np.pi) * 0.9
    truth = rng.uniform(lo, hi, size=(200, 6))
    starts = rng.uniform(lo, hi, size=(200, 6))
    poses = puma.forward_kinematics(truth)

    def median_time(solve) -> tuple[float, list]:
        times, results = [], []
        for t, q0 in zip(poses, starts, strict=True):
            start = timeit.default_timer()
            results.append(solve(t, q0))
            times.append(timeit.default_timer() - start)
        return float(np.median(times)), results

    ours, sols = median_time(lambda t, q0: puma.inverse_kinematics_numeric(t, q0, restarts=10))
    worst = max(float(s.position_error) for s in sols if s.success)
    rate = np.mean([bool(s.success) for s in sols])
    it = iter(poses)
    peer, peer_sols = median_time(lambda _t, q0: ets.ik_LM(next(it), q0=q0, slimit=11))
    peer_rate = np.mean([bool(s.success) for s in peer_sols])
    it = iter(poses)
    slow, _ = median_time(lambda _t, q0: ets.ikine_LM(next(it), q0=q0, slimit=11))
    batch_t = rng.uniform(lo, hi, size=(10_000, 6))
    batch_poses = puma.forward_kinematics(batch_t)
    batch_q0 = rng.uniform(lo, hi, size=(10_000, 6))
    t_batch = best_time(lambda: puma.inverse_kinematics_numeric(batch_poses, batch_q0, restarts=10))
    print(
        f"numeric IK from random starts: ricon solves {rate:.1%} at 1e-10 (worst position "
        f"error {worst:.1e} m); Toolbox ik_LM {peer_rate:.1%} at its default tolerance"
    )
    return [
        ("numeric IK, random start, median per pose", ours, "RTB ik_LM (C++)", peer),
        ("", ours, "RTB ikine_LM (Python)", slow),
        ("numeric IK, batch of 10,000 (parallel)", t_batch, "(no peer)", None),
    ]


def main() -> None:
    print(__doc__.splitlines()[0])
    print(
        f"ricon {ricon.__version__}, pinocchio {pin.__version__}, "
        f"roboticstoolbox {rtb.__version__}, numpy {np.__version__}; "
        f"Python {platform.python_version()}, {os.cpu_count()} CPUs"
    )
    print(f"best of {REPEAT} timeit repeats; ratio = peer / ricon, >1 means ricon is faster\n")

    rng = np.random.default_rng(SEED)
    puma = ricon.models.puma560()
    model = build_puma560_pin()
    data = model.createData()
    dh, ets = build_puma560_rtb()
    qs = rng.uniform(-np.pi, np.pi, size=(N_BATCH, 6))
    poses = puma.forward_kinematics(qs)

    check_fk_and_jacobian(puma, model, data, dh, ets, qs[:N_CHECK])
    check_ik(puma, dh, poses[:N_CHECK_IK])
    print()

    rows = time_single(puma, model, data, dh, ets, qs[0].copy())
    rows += time_batch(puma, model, data, qs)
    rows += time_ik(puma, dh, poses)
    rows += time_numeric_ik(puma, ets, rng)
    print_table(rows)


if __name__ == "__main__":
    main()
