"""Numeric IK from Python: agrees with the closed form from nearby seeds, solves batches in
parallel and along a path with warm starts, honours the mask, and refuses bad input."""

import numpy as np
import pytest

import ricon
from ricon import data
from ricon.exceptions import ArgumentError, NonFiniteError, ShapeError

PUMA = ricon.models.puma560()


def test_numeric_matches_the_closed_form_from_a_nearby_seed():
    rng = np.random.default_rng(2)
    limits = np.asarray(PUMA.limits)
    q = rng.uniform(np.maximum(limits[:, 0], -3) * 0.8, np.minimum(limits[:, 1], 3) * 0.8)
    t = PUMA.forward_kinematics(q)
    s = PUMA.inverse_kinematics_numeric(t, q + 0.05)
    assert s.success and s.reason == "" and s.status == "converged"
    assert s.position_error <= 1e-10 and s.rotation_error <= 1e-10
    closed = PUMA.inverse_kinematics_all(t)
    nearest = min(closed, key=lambda b: np.linalg.norm(np.angle(np.exp(1j * (b.q - q)))))
    np.testing.assert_allclose(np.angle(np.exp(1j * (s.q - nearest.q))), 0.0, atol=1e-6)


def test_batches_warm_starts_and_masks():
    path = np.linspace([0.2, -0.6, 0.4, 0.3, 0.6, -0.2], [0.9, -0.2, -0.3, -0.4, 1.0, 0.5], 300)
    poses = PUMA.forward_kinematics(path)
    cold = PUMA.inverse_kinematics_numeric(poses, path[0])
    warm = PUMA.inverse_kinematics_numeric(poses, path[0], warm_start=True)
    assert cold.q.shape == (300, 6) and cold.success.all() and warm.success.all()
    assert warm.iterations.sum() < cold.iterations.sum()
    single = PUMA.inverse_kinematics_numeric(poses[7], path[0])
    np.testing.assert_array_equal(single.q, cold.q[7])
    point = np.eye(4)
    point[:3, 3] = [0.4, 0.2, 0.3]
    s = PUMA.inverse_kinematics_numeric(point, np.full(6, 0.1), mask=(True,) * 3 + (False,) * 3)
    assert s.success
    np.testing.assert_allclose(PUMA.forward_kinematics(s.q)[:3, 3], point[:3, 3], atol=1e-10)
    far = np.eye(4)
    far[0, 3] = 5.0
    miss = PUMA.inverse_kinematics_numeric(far)
    assert not miss.success and "did not converge" in miss.reason
    assert miss.status == "iteration_limit"
    assert cold.status.shape == (300,) and (cold.status == "converged").all()


def test_bad_input():
    with pytest.raises(NonFiniteError):
        PUMA.inverse_kinematics_numeric(np.eye(4), np.full(6, np.nan))
    with pytest.raises(ShapeError):
        PUMA.inverse_kinematics_numeric(np.eye(3))
    with pytest.raises(ShapeError):
        PUMA.inverse_kinematics_numeric(np.stack([np.eye(4)] * 3), np.zeros((2, 6)))
    with pytest.raises(ArgumentError, match="damping"):
        PUMA.inverse_kinematics_numeric(np.eye(4), damping="newton")
    with pytest.raises(ArgumentError):
        PUMA.inverse_kinematics_numeric(np.eye(4), position_tolerance=0.0)


def test_tables():
    table = ricon.SinCosTable(256)
    x = np.linspace(-10, 10, 100_001)
    err = max(np.abs(table.sin(x) - np.sin(x)).max(), np.abs(table.cos(x) - np.cos(x)).max())
    assert 0.9 * table.bound <= err <= table.bound * (1 + 1e-9)
    assert table.bound == pytest.approx((2 * np.pi / 256) ** 2 / 8)
    seeds = ricon.SeedTable(PUMA, samples=5000, cell=0.1, seed=2)
    q = np.array([0.4, -0.6, 0.3, 0.2, 0.5, 0.1])
    t = PUMA.forward_kinematics(q)
    s0 = seeds.seed(t)
    # The seed's tool position lies within a few cells of the target's.
    assert np.linalg.norm(PUMA.forward_kinematics(s0)[:3, 3] - t[:3, 3]) < 0.5
    assert PUMA.inverse_kinematics_numeric(t, s0, restarts=3).success
    with pytest.raises(ArgumentError):
        ricon.SinCosTable(1)
    with pytest.raises(NonFiniteError):
        seeds.seed(np.full((4, 4), np.nan))


def test_posture_picks_among_a_redundant_arms_solutions():
    panda = ricon.models.from_urdf(data.path("urdf/panda.urdf"), tip="panda_hand")
    lo, hi = np.array(panda.limits).T
    centre, span = (lo + hi) / 2, hi - lo
    rng = np.random.default_rng(4)
    q = lo + span * rng.uniform(0.1, 0.9, (20, 7))
    t = panda.forward_kinematics(q)
    plain = panda.inverse_kinematics_numeric(t, q)
    central = panda.inverse_kinematics_numeric(t, q, posture="limits")
    assert central.success.all() and (central.position_error < 1e-10).all()

    def cost(x):
        return (((x - centre) / span) ** 2).sum(axis=1)

    assert (cost(central.q) <= cost(plain.q) + 1e-12).all()
    assert cost(central.q).mean() < 0.9 * cost(plain.q).mean()
    rest = np.zeros(7)
    near = panda.inverse_kinematics_numeric(t[0], q[0], posture=rest, posture_weights=np.ones(7))
    assert near.success and np.linalg.norm(near.q) <= np.linalg.norm(q[0])
    with pytest.raises(ricon.exceptions.ArgumentError, match="posture"):
        panda.inverse_kinematics_numeric(t[0], posture="centre")
    with pytest.raises(ricon.exceptions.ShapeError, match="posture"):
        panda.inverse_kinematics_numeric(t[0], posture=np.zeros(6))
    with pytest.raises(ricon.exceptions.ArgumentError, match="posture_weights"):
        panda.inverse_kinematics_numeric(t[0], posture_weights=np.ones(7))


def test_seed_table_looks_up_a_batch_as_single_poses():
    puma = ricon.models.puma560()
    table = ricon.SeedTable(puma, samples=2000)
    t = puma.forward_kinematics(np.random.default_rng(5).uniform(-1, 1, (30, 6)))
    seeds = table.seed(t)
    assert seeds.shape == (30, 6)
    for k in range(30):
        np.testing.assert_array_equal(seeds[k], table.seed(t[k]))
    with pytest.raises(ShapeError):
        table.seed(np.zeros((3, 4)))
