"""Any-arm chapter: numeric against closed-form IK on 10,000 random PUMA poses, numeric IK
approaching the wrist singularity, a posture objective on the redundant Panda, and a calibration
run with held-out poses."""

from __future__ import annotations

import pathlib
import time

import numpy as np

from ricon import calibration, models
from ricon.report import Chapter, Context, Section

TITLE = "Any arm: numeric IK, redundancy and calibration"
STEPS = 4


def _poses(puma, rng, count):
    limits = np.asarray(puma.limits)
    lo, hi = np.maximum(limits[:, 0], -np.pi) * 0.9, np.minimum(limits[:, 1], np.pi) * 0.9
    return lo, hi, rng.uniform(lo, hi, size=(count, 6))


def ik_section(ctx: Context) -> tuple[Section, list[str]]:
    import matplotlib.pyplot as plt

    puma = models.puma560()
    rng = np.random.default_rng(0)
    lo, hi, truth = _poses(puma, rng, 10_000)
    poses = puma.forward_kinematics(truth)
    start = time.perf_counter()
    closed = puma.inverse_kinematics_all(poses, residuals=True)
    t_closed = time.perf_counter() - start
    starts = rng.uniform(lo, hi, size=(10_000, 6))
    start = time.perf_counter()
    numeric = puma.inverse_kinematics_numeric(poses, starts, restarts=10)
    t_numeric = time.perf_counter() - start
    fig, (left, right) = plt.subplots(1, 2, figsize=(14, 5))
    left.hist(np.log10(numeric.iterations + 1), bins=40)
    left.set_xlabel("log₁₀(iterations + 1), all starts")
    left.set_ylabel("poses")
    left.set_title("numeric IK from random starts, 10,000 PUMA poses")
    ok = numeric.success
    right.semilogy(np.sort(numeric.position_error[ok]), label="numeric, position error (m)")
    best = np.nanmin(np.where(closed.success, closed.position_error, np.nan), axis=1)
    right.semilogy(np.sort(best), label="closed form, best branch (m)")
    right.set_xlabel("poses, sorted")
    right.legend()
    for ax in (left, right):
        ax.grid(True, alpha=0.3)
    rate = ok.mean()
    text = (
        "<p>The same 10,000 reachable poses solved by the closed form (all eight branches, in "
        f"parallel, {t_closed * 1e3:.0f} ms) and by damped least squares from random starts with "
        f"up to 10 restarts ({t_numeric * 1e3:.0f} ms in parallel): {rate:.2%} solved at "
        "1e-10 m and rad. The closed form gives every branch at once; the numeric solver works "
        "for any arm, with limits, masks and warm starts.</p>"
    )
    lines = [
        f"numeric IK on 10,000 random PUMA poses: {rate:.2%} at 1e-10 in {t_numeric * 1e3:.0f} ms "
        f"(closed form, all 8 branches: {t_closed * 1e3:.0f} ms)"
    ]
    return Section("Numeric and closed-form IK", text, ctx.save(fig, "arms_ik.png")), lines


def singular_section(ctx: Context) -> tuple[Section, list[str]]:
    import matplotlib.pyplot as plt

    puma = models.puma560()
    q = np.array([0.3, -0.4, 0.5, 0.2, 0.0, 0.1])
    fig, ax = plt.subplots(figsize=(10, 5))
    lines = []
    for q5 in (0.5, 0.05, 5e-3, 5e-4):
        q[4] = q5
        target = puma.forward_kinematics(q)
        seed = q + 0.05
        iterations = []
        for cap in range(1, 41):
            s = puma.inverse_kinematics_numeric(target, seed, max_iterations=cap)
            iterations.append(max(float(s.position_error), 1e-17))
        ax.semilogy(range(1, 41), iterations, marker="o", ms=3, label=f"q5 = {q5:g} rad")
        s = puma.inverse_kinematics_numeric(target, seed)
        lines.append(
            f"numeric IK at q5 = {q5:g}: {int(s.iterations)} iterations "
            f"to {float(s.position_error):.0e} m"
        )
    ax.set_xlabel("iteration cap")
    ax.set_ylabel("position error (m)")
    ax.set_title("convergence approaching the wrist singularity (seed 0.05 rad off)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    text = (
        "<p>Sugihara's damping λ = E + w̄ vanishes with the error, so the step becomes Gauss–Newton "
        "near a regular solution and converges quadratically; approaching the wrist singularity "
        "(q5 → 0) the small singular value slows the last digits, and the acceptance test keeps "
        "every step a descent.</p>"
    )
    return Section("Near singularities", text, ctx.save(fig, "arms_singular.png")), lines


def posture_section(ctx: Context) -> tuple[Section, list[str]]:
    import matplotlib.pyplot as plt

    urdf = pathlib.Path(__file__).parents[3] / "data" / "urdf" / "panda.urdf"
    panda = models.from_urdf(urdf, tip="panda_hand")
    lo, hi = np.asarray(panda.limits).T
    centre, span = (lo + hi) / 2, hi - lo
    rng = np.random.default_rng(7)
    q = lo + span * rng.uniform(0.05, 0.95, (300, 7))
    poses = panda.forward_kinematics(q)
    starts = lo + span * rng.uniform(0.05, 0.95, (300, 7))
    plain = panda.inverse_kinematics_numeric(poses, starts, restarts=10)
    central = panda.inverse_kinematics_numeric(poses, starts, restarts=10, posture="limits")
    both = plain.success & central.success

    def spread(x: np.ndarray) -> np.ndarray:
        return np.sqrt(np.mean(((x - centre) / span) ** 2, axis=1))

    before, after = spread(plain.q[both]), spread(central.q[both])
    rose = int((after > before + 1e-9).sum())
    fig, ax = plt.subplots(figsize=(7, 6))
    ax.scatter(before, after, s=10)
    top = max(before.max(), after.max())
    ax.plot([0, top], [0, top], "k--", lw=1, label="no change")
    ax.set_xlabel("RMS distance from the limits' centres, plain solve (fraction of range)")
    ax.set_ylabel('with posture="limits"')
    ax.legend()
    ax.grid(True, alpha=0.3)
    worst = central.position_error[both].max()
    text = (
        "<p>The Panda has seven joints for a six-dimensional task, so each pose is reached along a "
        f"one-parameter self-motion. From the same random starts on {both.sum()} random poses, "
        '<code>posture="limits"</code> moves along it, once the pose is met, to the configuration '
        "nearest the centre of the joint ranges (Newton steps in the Jacobian's null space): the "
        f"mean RMS distance falls from {before.mean():.3f} to {after.mean():.3f} of the range, "
        f"{'never rising' if rose == 0 else f'rising for {rose}'}, and every pose stays met "
        f"(worst error {worst:.1e} m; "
        f"{np.median(central.iterations):.0f} iterations median against "
        f"{np.median(plain.iterations):.0f}).</p>"
    )
    lines = [f"Panda posture: distance from limit centres {before.mean():.3f} → {after.mean():.3f}"]
    return Section(
        "Redundancy: a posture on the self-motion", text, ctx.save(fig, "arms_posture.png")
    ), lines


def _held_out_error(model, real, held: np.ndarray) -> np.ndarray:
    truth = real.forward_kinematics(held)[:, :3, 3]
    return np.linalg.norm(model.forward_kinematics(held)[:, :3, 3] - truth, axis=1)


def calibration_section(ctx: Context) -> tuple[Section, list[str]]:
    import matplotlib.pyplot as plt

    puma = models.puma560()
    rng = np.random.default_rng(3)
    real = calibration.perturbed(puma, rng.uniform(-2e-3, 2e-3, (6, 4)))

    def measure(qs: np.ndarray) -> np.ndarray:
        return real.forward_kinematics(qs)[:, :3, 3] + rng.normal(0, 2e-5, (len(qs), 3))

    qs = rng.uniform(-1.5, 1.5, (60, 6))
    cal = calibration.identify(puma, qs, measure(qs))
    held = rng.uniform(-1.5, 1.5, (200, 6))
    before = _held_out_error(puma, real, held)
    after = _held_out_error(cal.model, real, held)
    # Few measurements: chosen from 500 candidates against drawn at random.
    candidates = rng.uniform(-1.5, 1.5, (500, 6))
    counts = [6, 8, 10, 15, 20, 30]
    chosen, drawn = [], []

    def error(qs: np.ndarray) -> float:
        return _held_out_error(calibration.identify(puma, qs, measure(qs)).model, real, held).mean()

    for k in counts:
        pick = candidates[calibration.select_poses(puma, candidates, k)]
        chosen.append(np.median([error(pick) for _ in range(8)]))
        drawn.append(
            np.median([error(candidates[rng.choice(500, k, replace=False)]) for _ in range(8)])
        )
    ratio = np.array(drawn) / np.array(chosen)
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 4.8))
    bins = np.logspace(-6, -1.5, 50)
    ax.hist(before, bins=bins, alpha=0.7, label="nominal model")
    ax.hist(after, bins=bins, alpha=0.7, label="identified from 60 positions")
    ax.set_xscale("log")
    ax.set_xlabel("position error on 200 held-out poses (m)")
    ax.set_ylabel("poses")
    ax.legend()
    bx.semilogy(counts, np.array(drawn) * 1e6, "o-", label="random poses")
    bx.semilogy(counts, np.array(chosen) * 1e6, "s-", label="chosen by select_poses")
    bx.set_xlabel("measured poses K")
    bx.set_ylabel("mean held-out position error (µm),\nmedian of 8 noise draws")
    bx.legend()
    for axis in (ax, bx):
        axis.grid(True, alpha=0.3)
    cut = 1 - after.mean() / before.mean()
    text = (
        "<p>A PUMA with errors of up to 2 mm and 2 mrad on every DH parameter, measured with "
        "20 µm noise. Left: from 60 random poses the identification (iterated least squares in "
        f"the {cal.rank} directions identifiable from positions, observability index "
        f"{cal.observability:.3f}) cuts the held-out position error by {cut:.1%}. Right: with few "
        "measurements, the poses chosen by <code>select_poses</code> (greedy D-optimal picks from "
        f"500 candidates) leave up to {ratio.max():.1f}× less error than random ones; the gain "
        "shrinks as more poses are measured.</p>"
    )
    lines = [
        f"calibration: held-out error {before.mean() * 1e3:.2f} mm → {after.mean() * 1e6:.1f} µm "
        f"({cut:.1%} less), rank {cal.rank}, O₁ {cal.observability:.3f}; chosen poses up to "
        f"{ratio.max():.1f}× better than random"
    ]
    return Section("Calibration", text, ctx.save(fig, "arms_calibration.png")), lines


def build(ctx: Context) -> Chapter:
    ik, s0 = ik_section(ctx)
    singular, s1 = singular_section(ctx)
    posture, s2 = posture_section(ctx)
    cal, s3 = calibration_section(ctx)
    return Chapter(TITLE, [ik, singular, posture, cal], [*s0, *s1, *s2, *s3])
