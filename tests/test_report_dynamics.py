"""The dynamics chapter's reported numbers, checked against fresh library calls and physics."""

import numpy as np
import pytest

import ricon
from ricon.report import dynamics as chapter


@pytest.fixture(scope="module")
def arm() -> ricon.ArmModel:
    return ricon.models.puma560()


def test_gravity_peaks_are_the_largest_torques_on_the_grid(arm):
    r = chapter.experiment_gravity(arm, size=21)
    q = np.zeros((r.q2.size, 6))
    q[:, 1], q[:, 2] = r.q2.ravel(), r.q3.ravel()
    g = arm.gravity_torque(q)
    assert r.peaks == (np.abs(g[:, 1]).max(), np.abs(g[:, 2]).max())
    # Gravity torque is the torque that holds the arm at rest.
    rest = np.zeros_like(q)
    np.testing.assert_allclose(r.torque[0].ravel(), arm.inverse_dynamics(q, rest, rest)[:, 1])
    assert r.peaks[0] > r.peaks[1] > 0  # the shoulder carries the forearm too


def test_conditioning_is_the_condition_number_of_the_mass_matrix(arm):
    r = chapter.experiment_conditioning(arm, size=11)
    q = np.zeros(6)
    q[1], q[2] = r.q2[3, 4], r.q3[3, 4]
    assert np.isclose(r.rigid[3, 4], np.linalg.cond(arm.mass_matrix(q)), rtol=1e-12)
    # The reflected motor inertia adds to the diagonal and evens the matrix out.
    assert r.driven.max() < r.rigid.min()


def test_equations_check_reports_agreement_to_round_off(arm):
    r = chapter.experiment_equations(arm, n=3000, k=500)
    assert (r.n, r.k) == (3000, 500)
    assert r.worst < 1e-10 and r.roundtrip < 1e-8


def test_tracking_errors_are_the_reference_minus_the_simulated_joints(arm):
    r = chapter.experiment_tracking(arm)
    reference = chapter.tracking_reference(arm)
    for name, error in r.error.items():
        np.testing.assert_array_equal(error, reference.position(r.t[name]) - r.q[name])
        per_joint = np.sqrt(np.mean(error**2, axis=0))
        assert r.rms[name] == np.linalg.norm(per_joint)
    rms = r.rms
    # Each added model term helps; the exact model tracks best.
    assert rms["PD"] > rms["PD + gravity"] > rms["computed torque"]
    assert rms["computed torque, +20 % mass"] > rms["computed torque"]
    assert min(rms, key=rms.__getitem__) == "computed torque"
