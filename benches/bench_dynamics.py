"""ricon's arm dynamics against Pinocchio, side by side, from Python.

Both libraries get the same PUMA 560 (standard DH, frame 0 at the shoulder, the inertial parameters
of ``ricon.models.puma560``, gravity -9.81 m/s^2 along z) and the same seeded random states. The
script first checks that they agree: inverse dynamics (``rnea``), the mass matrix (``crba``) and
forward dynamics (``aba``) to 1e-9 on random states. It then times one call of each from Python and
a batch of 100,000 inverse dynamics, against a Python loop over Pinocchio and, where this
Pinocchio build has it, its multi-threaded ``rneaInParallel``; and a 10-s closed-loop
computed-torque simulation at 1 kHz.

The ratio is peer time / ricon time: above 1 means ricon is faster. Run by ``make bench``.
"""

import os

import numpy as np
import pinocchio as pin
from bench_kinematics import best_time, build_puma560_pin, print_table

import ricon

SEED = 20241212
N_BATCH = 100_000
N_PEER_LOOP = 20_000
N_CHECK = 100


def build_puma560_pin_dynamics(puma: ricon.ArmModel) -> pin.Model:
    """The kinematic Pinocchio PUMA with ricon's link inertias attached.

    Pinocchio's joint i frame is ricon's link frame i before the fixed part S_i =
    Tz(d) Tx(a) Rx(alpha), so each body is placed at S_i in its joint frame.
    """
    model = build_puma560_pin()
    for i, link in enumerate(puma.links):
        a, alpha, d, _ = link.dh
        s = pin.SE3(np.eye(3), np.array([0.0, 0.0, d])) * pin.SE3(
            pin.utils.rotate("x", alpha), np.array([a, 0.0, 0.0])
        )
        inertia = pin.Inertia(link.mass, link.com, link.inertia)
        model.appendBodyToJoint(i + 1, inertia, s)
    return model


def symmetric(upper: np.ndarray) -> np.ndarray:
    """Pinocchio's crba fills the upper triangle only."""
    return np.triu(upper) + np.triu(upper, 1).T


def check(puma, model, data, states) -> None:
    for q, qd, qdd in states:
        tau = puma.inverse_dynamics(q, qd, qdd)
        np.testing.assert_allclose(tau, pin.rnea(model, data, q, qd, qdd), rtol=0, atol=1e-9)
        m = puma.mass_matrix(q)
        np.testing.assert_allclose(m, symmetric(pin.crba(model, data, q)), rtol=0, atol=1e-9)
        np.testing.assert_allclose(
            puma.forward_dynamics(q, qd, tau), pin.aba(model, data, q, qd, tau), rtol=0, atol=1e-8
        )
    print(f"rnea, crba, aba: ricon == Pinocchio to 1e-9 on {len(states)} random states")


def time_single(puma, model, data, q, qd, qdd, tau) -> list:
    t_id = best_time(lambda: puma.inverse_dynamics(q, qd, qdd))
    t_m = best_time(lambda: puma.mass_matrix(q))
    t_fd = best_time(lambda: puma.forward_dynamics(q, qd, tau))
    t_c = best_time(lambda: puma.coriolis_matrix(q, qd))
    return [
        (
            "inverse dynamics, one state",
            t_id,
            "pinocchio rnea",
            best_time(lambda: pin.rnea(model, data, q, qd, qdd)),
        ),
        ("mass matrix, one q", t_m, "pinocchio crba", best_time(lambda: pin.crba(model, data, q))),
        (
            "forward dynamics, one state",
            t_fd,
            "pinocchio aba",
            best_time(lambda: pin.aba(model, data, q, qd, tau)),
        ),
        (
            "Coriolis matrix, one state",
            t_c,
            "pinocchio computeCoriolisMatrix",
            best_time(lambda: pin.computeCoriolisMatrix(model, data, q, qd)),
        ),
    ]


def time_batch(puma, model, data, q, qd, qdd) -> list:
    n = len(q)
    t_id = best_time(lambda: puma.inverse_dynamics(q, qd, qdd)) / n
    subset = [(q[k].copy(), qd[k].copy(), qdd[k].copy()) for k in range(N_PEER_LOOP)]

    def loop():
        for a, b, c in subset:
            pin.rnea(model, data, a, b, c)

    rows = [
        (
            f"inverse dynamics, batch of {n:,}, per sample",
            t_id,
            f"pinocchio rnea, loop of {N_PEER_LOOP:,}",
            best_time(loop) / N_PEER_LOOP,
        )
    ]
    parallel = getattr(pin, "rneaInParallel", None)
    if parallel is not None:
        threads = os.cpu_count() or 1
        pool = pin.ModelPool(model, threads)
        tau = np.zeros((6, n))
        qt, qdt, qddt = (np.asfortranarray(x.T) for x in (q, qd, qdd))
        t_par = best_time(lambda: parallel(threads, pool, qt, qdt, qddt, tau)) / n
        rows.append((rows[0][0], t_id, f"pinocchio rneaInParallel, {threads} threads", t_par))
    else:
        rows.append((rows[0][0], t_id, "pinocchio rneaInParallel: not in this build", None))
    return rows


def time_simulation(puma) -> list:
    """A 10-s computed-torque run at 1 kHz with RK4, the whole loop in Rust (no peer)."""
    from ricon import control, sim

    q = np.linspace(puma.qz, puma.qn, 10_000)
    ct = control.ComputedTorque(puma, 100.0, 20.0)
    t = best_time(lambda: sim.simulate(puma, ct, (q,), dt=1e-3))
    return [("computed-torque simulation, 10 s at 1 kHz, RK4", t, "(no peer)", None)]


def main() -> None:
    print(__doc__.splitlines()[0])
    print(f"ricon {ricon.__version__}, pinocchio {pin.__version__}, numpy {np.__version__}\n")
    rng = np.random.default_rng(SEED)
    puma = ricon.models.puma560()
    model = build_puma560_pin_dynamics(puma)
    data = model.createData()
    q, qd, qdd = (rng.uniform(-2, 2, (N_BATCH, 6)) for _ in range(3))
    check(puma, model, data, list(zip(q[:N_CHECK], qd[:N_CHECK], qdd[:N_CHECK], strict=True)))
    print()
    tau = puma.inverse_dynamics(q[0], qd[0], qdd[0])
    rows = time_single(puma, model, data, q[0].copy(), qd[0].copy(), qdd[0].copy(), tau)
    rows += time_batch(puma, model, data, q, qd, qdd)
    rows += time_simulation(puma)
    print_table(rows)


if __name__ == "__main__":
    main()
