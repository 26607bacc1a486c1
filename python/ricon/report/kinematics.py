"""Kinematics chapter: the PUMA 560 at its named configurations, the eight inverse-kinematics
branches of one pose, and resolved-rate motion past the wrist singularity."""

from __future__ import annotations

import html
import time

import numpy as np

import ricon
from ricon.report import Chapter, Context, Section

TITLE = "Kinematics of the PUMA 560"
STEPS = 3

#: Singularity-robust inverse gains for the wrist-singularity path (Nakamura & Hanafusa 1986).
SR_K0 = 2e-3
SR_W0 = 4e-3


def _deg(q: np.ndarray) -> list[str]:
    """Degrees to two decimals, with round-off below the last digit shown as 0.00, not -0.00."""
    return [f"{d if abs(d) >= 5e-3 else 0.0:7.2f}" for d in np.degrees(q)]


def named_configurations(ctx: Context, puma: ricon.ArmModel) -> Section:
    import matplotlib.pyplot as plt

    from ricon.plot import arm_3d, configure_3d

    names = list(puma.configurations)
    fig = plt.figure(figsize=(4 * len(names), 4.2))
    rows = [["config", *[f"q{i + 1} (deg)" for i in range(6)], "x (m)", "y (m)", "z (m)"]]
    for i, name in enumerate(names):
        q = puma.configurations[name]
        ax = fig.add_subplot(1, len(names), i + 1, projection="3d")
        arm_3d(ax, puma, q)
        configure_3d(ax, 0.75, name)
        p = puma.forward_kinematics(q)[:3, 3]
        rows.append([name, *_deg(q), *[f"{v:.4f}" for v in p]])
    return Section(
        "Named configurations",
        "<p>Stick figures join the origins of frames 0–6; the tool frame is drawn in "
        "red/green/blue (x/y/z). Frame 0 is at the shoulder.</p>",
        figure=ctx.save(fig, "kinematics_configurations.png"),
        table=rows,
    )


def eight_branches(ctx: Context, puma: ricon.ArmModel) -> tuple[Section, str]:
    import matplotlib.pyplot as plt

    from ricon.plot import arm_3d, configure_3d

    T = puma.forward_kinematics(puma.qn)
    solutions = puma.inverse_kinematics_all(T, residuals=True)
    fig = plt.figure(figsize=(16, 8.4))
    rows = [["branch", *[f"q{i + 1} (deg)" for i in range(6)], "pos. err (m)", "rot. err (rad)"]]
    for i, s in enumerate(solutions):
        ax = fig.add_subplot(2, 4, i + 1, projection="3d")
        arm_3d(ax, puma, s.q, color=f"C{i}")
        configure_3d(ax, 0.75, s.config)
        rows.append([s.config, *_deg(s.q), f"{s.position_error:.1e}", f"{s.rotation_error:.1e}"])
    worst = max(max(s.position_error, s.rotation_error) for s in solutions)
    text = (
        "<p>The pose of the nominal configuration qn, solved in closed form (Paul &amp; Zhang "
        "1986). Each branch is labelled by its geometry: arm right/left of the shoulder, elbow "
        "above/below the shoulder–wrist line, wrist flipped or not (the Robotics Toolbox's "
        f"labels). Every branch reproduces the pose; the largest residual is {worst:.1e}.</p>"
    )
    section = Section(
        "All eight inverse-kinematics branches of one pose",
        text,
        figure=ctx.save(fig, "kinematics_ik_branches.png"),
        table=rows,
    )
    return section, f"all 8 IK branches of the qn pose reproduce it to {worst:.1e}"


def singular_path(puma: ricon.ArmModel, offset: float = 2e-3, speed: float = 0.1):
    """Resolved-rate motion along x at constant speed, passing ``offset`` (m) from a point where
    the wrist is singular, with the plain and the singularity-robust inverse Jacobian."""
    q_mid = puma.qn.copy()
    q_mid[4] = 0.0
    T_mid = puma.forward_kinematics(q_mid)
    dt, duration = 1e-3, 2.0
    start = T_mid.copy()
    start[0, 3] -= speed * duration / 2
    start[1, 3] += offset
    q0 = puma.inverse_kinematics(start, "ruf").q
    xdot = np.array([speed, 0.0, 0.0, 0.0, 0.0, 0.0])
    t = np.arange(0.0, duration, dt)
    runs = {}
    for label, gains in (("plain inverse", {}), ("SR inverse", {"k0": SR_K0, "w0": SR_W0})):
        q, rates, damping = q0.copy(), np.full((len(t), 6), np.nan), np.zeros(len(t))
        qs = np.full((len(t), 6), np.nan)
        for k in range(len(t)):
            qs[k] = q
            try:
                q, rates[k], damping[k] = puma.resolved_rate_step(q, xdot, dt, **gains)
            except ricon.exceptions.SingularError:
                break
        ideal = start[:3, 3][None, :] + np.outer(t, xdot[:3])
        reached = puma.forward_kinematics(np.nan_to_num(qs))[:, :3, 3]
        error = np.linalg.norm(reached - ideal, axis=1)
        error[np.isnan(qs[:, 0])] = np.nan
        runs[label] = {"q": qs, "rates": rates, "damping": damping, "error": error}
    w = puma.manipulability(np.nan_to_num(runs["SR inverse"]["q"]))
    return t, runs, w


def singularity_section(ctx: Context, puma: ricon.ArmModel) -> tuple[Section, list[str]]:
    import matplotlib.pyplot as plt

    t, runs, w = singular_path(puma)
    fig, axes = plt.subplots(2, 2, figsize=(13, 8), sharex=True)
    for label, style in (("plain inverse", "-"), ("SR inverse", "--")):
        r = runs[label]
        for j, c in ((3, "C0"), (5, "C1")):
            axes[0, 0].semilogy(
                t, np.abs(r["rates"][:, j]), style, color=c, label=f"q{j + 1}, {label}"
            )
        axes[0, 1].plot(t, np.degrees(r["q"][:, 4]), style, label=label)
        axes[1, 0].semilogy(t, r["error"] + 1e-12, style, label=label)
    axes[1, 1].plot(t, w, label="manipulability w (SR run)")
    axes[1, 1].axhline(SR_W0, color="k", lw=0.8, ls=":", label=f"w0 = {SR_W0}")
    axes[1, 1].plot(t, runs["SR inverse"]["damping"] / SR_K0 * SR_W0, label="damping k (scaled)")
    titles = [
        "|joint rate| of the wrist roll joints (rad/s)",
        "q5 (deg)",
        "tool position error from the line (m)",
        "manipulability and SR damping",
    ]
    for ax, title in zip(axes.flat, titles, strict=True):
        ax.set_title(title, fontsize=10)
        ax.legend(fontsize=8)
        ax.grid(True, alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("time (s)")
    peak_plain = np.nanmax(np.abs(runs["plain inverse"]["rates"][:, [3, 5]]))
    peak_sr = np.nanmax(np.abs(runs["SR inverse"]["rates"][:, [3, 5]]))
    err_sr = np.nanmax(runs["SR inverse"]["error"])
    text = (
        "<p>The tool moves at 0.1 m/s along x with fixed orientation, on a line passing 2 mm "
        "from a configuration where the wrist is singular (q5 = 0, axes 4 and 6 aligned). "
        "Resolved-rate control integrates q̇ = J⁻¹ẋ at 1 kHz. With the plain inverse, joints 4 "
        "and 6 must turn half a revolution while q5 passes near zero, and their rates peak at "
        f"{peak_plain:.1f} rad/s. The singularity-robust inverse J* = Jᵀ(JJᵀ + kI)⁻¹ with "
        f"k = k0(1 − w/w0)² below w0 (k0 = {SR_K0}, w0 = {SR_W0}) keeps them below "
        f"{peak_sr:.2f} rad/s, at the price of a tracking error of at most {err_sr * 1e3:.1f} mm "
        "near the singularity.</p>"
    )
    section = Section(
        "Joint rates past the wrist singularity: plain vs singularity-robust inverse",
        text,
        figure=ctx.save(fig, "kinematics_wrist_singularity.png"),
    )
    summary = [
        f"wrist singularity: peak wrist rate {peak_plain:.1f} rad/s (plain inverse) vs "
        f"{peak_sr:.2f} rad/s (SR inverse, max error {err_sr * 1e3:.1f} mm)"
    ]
    return section, summary


def batch_timing(puma: ricon.ArmModel, n: int = 100_000) -> str:
    q = np.random.default_rng(1).uniform(-np.pi, np.pi, (n, 6))
    T = puma.forward_kinematics(q)
    start = time.perf_counter()
    puma.inverse_kinematics_all(T)
    solved = time.perf_counter() - start
    sol = puma.inverse_kinematics_all(T, residuals=True)
    checked = time.perf_counter() - start - solved
    worst = float(np.nanmax(sol.position_error[sol.success]))
    return (
        f"all 8 IK branches of {n:,} random poses in {solved * 1e3:.0f} ms, parallel "
        f"({checked * 1e3:.0f} ms with every branch checked by FK: worst residual {worst:.1e} m)"
    )


def build(ctx: Context) -> Chapter:
    puma = ricon.models.puma560()
    model = Section(
        "The model",
        "<p>Standard DH parameters of Corke &amp; Armstrong-Hélouvry (1994); see "
        "<code>ricon.models.puma560</code> for the source of every number.</p>"
        f"<pre>{html.escape(str(puma))}</pre>",
    )
    configs = named_configurations(ctx, puma)
    branches, branch_summary = eight_branches(ctx, puma)
    singular, singular_summary = singularity_section(ctx, puma)
    summary = [branch_summary, *singular_summary, batch_timing(puma)]
    return Chapter(TITLE, [model, configs, branches, singular], summary)
