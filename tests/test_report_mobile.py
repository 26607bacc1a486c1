"""The mobile chapter's reported numbers, checked against robot geometry and mechanics."""

import numpy as np

from ricon import mobile
from ricon.report import mobile as chapter


def test_robot_types_are_campions_classes():
    r = chapter.experiment_robots()
    types = {name: (m, s) for name, m, s in r.types}
    assert types == {
        "differential drive": (2, 0),
        "cart on a castor": (2, 0),
        "car": (1, 1),
        "tricycle": (1, 1),
        "Uranus": (3, 0),
    }
    # In a steady left turn the trailers follow inside the tractor's heading.
    heads = r.trailer_state[2:]
    assert heads[0] > heads[1] > heads[2] > 0


def test_uranus_rates_follow_the_mecanum_geometry():
    r = chapter.experiment_uranus()
    radius, lx, ly = 0.1, 0.3, 0.25
    np.testing.assert_allclose(r.rates[0], np.full(4, 0.5 / radius), atol=1e-12)
    np.testing.assert_allclose(
        r.rates[3], (lx + ly) / radius * np.array([-1, 1, -1, 1]), atol=1e-12
    )
    # The left-null pattern is no rigid motion: orthogonal to every motion's wheel rates.
    J = mobile.models.uranus().actuated_inverse(np.eye(3))
    np.testing.assert_allclose(J @ r.null, 0.0, atol=1e-12)
    assert abs(np.linalg.norm(r.null) - 1) < 1e-12
    assert r.residual > 0.01


def test_dead_reckoning_matches_the_truth_until_the_wheel_slips():
    r = chapter.experiment_dead_reckoning()
    np.testing.assert_allclose(r.clean, r.truth, atol=1e-12)
    assert r.clean_residual.max() < 1e-12
    assert r.residual[~r.slip].max() < 1e-12
    assert r.residual[r.slip].min() > 1e-2
    assert r.end_error == np.linalg.norm(r.slipping[-1, :2] - r.truth[-1, :2]) > 0.5
    # Before the slip both estimates agree exactly.
    before = r.t <= 8.0
    np.testing.assert_array_equal(r.slipping[before], r.clean[before])


def test_mobile_dynamics_conserve_energy_and_balance_power():
    r = chapter.experiment_mobile_dynamics(steps=2000)
    plant = mobile.differential_drive_dynamics()
    for run in (r.free, r.driven):
        energy = [plant.kinetic_energy(q, nu) for q, nu in zip(run.q, run.nu, strict=True)]
        np.testing.assert_allclose(run.energy, energy, rtol=1e-12)
    # The torques' work from the wheel-angle increments, each torque held over its step.
    work = np.sum(r.tau * np.diff(r.driven.q[:, 3:5], axis=0))
    assert abs(r.work[-1] - work) < 1e-12
    assert np.abs(r.drift).max() < 1e-12
    assert r.balance < 1e-10
