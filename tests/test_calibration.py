"""Calibration from Python: injected DH errors identified from noisy positions cut the held-out
error by more than 90 %, and compensation reaches the nominal positions."""

import numpy as np
import pytest

import ricon
from ricon import calibration
from ricon.exceptions import ShapeError


def test_identify_and_compensate():
    puma = ricon.models.puma560()
    rng = np.random.default_rng(1)
    real = calibration.perturbed(puma, rng.uniform(-2e-3, 2e-3, (6, 4)))
    qs = rng.uniform(-1.5, 1.5, (60, 6))
    points = real.forward_kinematics(qs)[:, :3, 3] + rng.normal(0, 2e-5, (60, 3))
    cal = calibration.identify(puma, qs, points)
    assert cal.rms_after < 0.1 * cal.rms_before and cal.delta.shape == (6, 4)
    held = rng.uniform(-1.5, 1.5, (40, 6))
    truth = real.forward_kinematics(held)[:, :3, 3]
    before = np.linalg.norm(puma.forward_kinematics(held)[:, :3, 3] - truth, axis=1)
    after = np.linalg.norm(cal.model.forward_kinematics(held)[:, :3, 3] - truth, axis=1)
    assert after.mean() < 0.1 * before.mean()
    qc = calibration.compensate(puma, cal.model, held[0])
    reached = real.forward_kinematics(np.array(qc))[:3, 3]
    assert np.linalg.norm(reached - puma.forward_kinematics(held[0])[:3, 3]) < 1e-4
    with pytest.raises(ShapeError):
        calibration.identify(puma, np.zeros((5, 5)), np.zeros((5, 3)))


def test_poses_and_pose_selection():
    puma = ricon.models.puma560()
    rng = np.random.default_rng(2)
    real = calibration.perturbed(puma, rng.uniform(-2e-3, 2e-3, (6, 4)))
    qs = rng.uniform(-1.5, 1.5, (40, 6))
    cal = calibration.identify(puma, qs, real.forward_kinematics(qs))
    positions = calibration.observability(puma, qs)
    poses = calibration.observability(puma, qs, measure="poses")
    assert cal.rank == poses.rank > positions.rank
    assert cal.rms_rotation_after < 1e-9 < cal.rms_rotation_before
    assert (
        calibration.identify(puma, qs, real.forward_kinematics(qs)[:, :3, 3]).rms_rotation_after
        is None
    )
    candidates = rng.uniform(-1.5, 1.5, (200, 6))
    pick = calibration.select_poses(puma, candidates, 10)
    assert len(set(pick.tolist())) == 10
    chosen = calibration.observability(puma, candidates[pick]).index
    random = [
        calibration.observability(puma, candidates[rng.choice(200, 10, replace=False)]).index
        for _ in range(10)
    ]
    assert chosen > max(random)


def test_calibration_refuses_bad_measurements():
    puma = ricon.models.puma560()
    qs = np.zeros((2, 6))
    with pytest.raises(ShapeError, match="measured"):
        calibration.identify(puma, qs, np.zeros((2, 4)))
    bad = np.tile(np.eye(4), (2, 1, 1))
    bad[0, 0, 0] = 2.0
    with pytest.raises(ricon.exceptions.RiconError, match="measured"):
        calibration.identify(puma, qs, bad)
    with pytest.raises(ricon.exceptions.ArgumentError, match="measure"):
        calibration.observability(puma, qs, measure="angles")
    with pytest.raises(ricon.exceptions.ArgumentError, match="count"):
        calibration.select_poses(puma, qs, 3)


def test_huge_measurements_are_refused_not_a_panic():
    puma = ricon.models.puma560()
    qs = np.random.default_rng(3).uniform(-1.5, 1.5, (10, 6))
    for scale in (1e160, 1e300):
        with pytest.raises(ricon.exceptions.SingularError, match="no identifiable direction"):
            calibration.identify(puma, qs, np.full((10, 3), scale))
    # Merely absurd measurements give a result or a typed error, never a panic.
    for scale in (1e6, 1e50, 1e100, 1e150):
        try:
            cal = calibration.identify(puma, qs, np.full((10, 3), scale))
        except ricon.exceptions.RiconError:
            continue
        assert np.all(np.isfinite(cal.delta))
