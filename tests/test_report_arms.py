"""The any-arm chapter's reported numbers, checked by fresh forward kinematics."""

import numpy as np
import pytest

from ricon import models
from ricon.report import arms as chapter


def _position_error(arm, q, poses):
    return np.linalg.norm(arm.forward_kinematics(q)[:, :3, 3] - poses[:, :3, 3], axis=1)


def test_numeric_ik_solutions_reach_their_poses():
    r = chapter.experiment_numeric_ik(count=300)
    error = _position_error(models.puma560(), r.q[r.success], r.poses[r.success])
    np.testing.assert_allclose(r.position_error[r.success], error, atol=1e-15)
    assert error.max() <= 1e-10
    assert r.rate == r.success.mean() > 0.98
    assert r.closed_best.max() < 1e-9


def test_near_singular_solves_converge_and_stay_converged():
    r = chapter.experiment_near_singular()
    for q5 in chapter.Q5:
        assert r.error[q5] < 1e-10
        capped = r.capped_error[q5]
        # Past the iterations it needed, a higher cap changes nothing.
        np.testing.assert_array_equal(capped[r.iterations[q5] - 1 :], r.error[q5])
        assert capped[0] > 1e-4  # one step from 0.05 rad off is not enough


def test_posture_moves_towards_the_range_centres_and_keeps_the_pose():
    r = chapter.experiment_posture(count=50)
    panda = models.from_urdf(chapter.PANDA, tip="panda_hand")
    lo, hi = np.asarray(panda.limits).T
    error = _position_error(panda, r.central[r.both], r.poses[r.both])
    assert error.max() == pytest.approx(r.worst, abs=1e-15) and r.worst < 1e-9
    spread = np.sqrt(np.mean(((r.central - (lo + hi) / 2) / (hi - lo)) ** 2, axis=1))
    np.testing.assert_allclose(r.after, spread[r.both], rtol=1e-12)
    assert r.after.mean() < r.before.mean()
    assert r.rose < 0.1 * r.both.sum()


def test_calibration_cuts_the_held_out_error():
    r = chapter.experiment_calibration(draws=1)
    truth = r.real.forward_kinematics(r.held)[:, :3, 3]
    for model, error in ((models.puma560(), r.before), (r.identified, r.after)):
        reached = model.forward_kinematics(r.held)[:, :3, 3]
        np.testing.assert_allclose(error, np.linalg.norm(reached - truth, axis=1), atol=1e-15)
    assert r.cut == pytest.approx(1 - r.after.mean() / r.before.mean()) and r.cut > 0.99
    assert r.before.mean() > 1e-3 and r.after.mean() < 1e-4  # millimetres to microns
    assert 0 < r.rank < 24 and 0 < r.observability
