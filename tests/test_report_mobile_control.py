"""The mobile planning and control chapter's reported numbers, checked independently."""

import numpy as np

from ricon.mobile import planning
from ricon.report import mobile_control as chapter
from ricon.report.mobile import HITCHES


def test_parking_ends_at_the_goal():
    r = chapter.experiment_parking()
    np.testing.assert_allclose(r.path[-1], r.goal, atol=1e-9)
    assert abs(r.curvature[0]) < 1e-12 and abs(r.curvature[-1]) < 1e-12
    for name, run in r.runs.items():
        assert r.final_lateral_error(name) == abs(run.error[-1, 1]) < 1e-2
        assert abs(run.error[0, 1]) > 0.5  # started 0.6 m to the side
    # Samson's law and pure pursuit steer the rear axle, which ends near the goal.
    for name in ("Samson (chained)", "pure pursuit"):
        assert np.linalg.norm(r.runs[name].state[-1, :2] - r.goal[:2]) < 0.2


def test_figure_eight_lyapunov_function_is_kanayamas():
    r = chapter.experiment_figure_eight(duration=8.0)
    e = r.run.error
    ky = chapter.KANAYAMA[1]
    lyapunov = (e[:, 0] ** 2 + e[:, 1] ** 2) / 2 + (1 - np.cos(e[:, 2])) / ky
    np.testing.assert_allclose(r.run.lyapunov, lyapunov, rtol=1e-12, atol=1e-300)
    assert r.largest_rise == np.diff(r.run.lyapunov).max() < 1e-10
    # Close to eight orders of magnitude in 6 s (7.6).
    assert r.run.lyapunov[np.searchsorted(r.run.t, 6.0)] < 1e-7 * r.run.lyapunov[0]


def test_trailer_last_axle_is_the_chained_forms_origin():
    r = chapter.experiment_trailers()
    # The chained coordinates of the 2-trailer are taken at its last axle: z1 = x, z5 = y.
    z = planning.ChainedForm.trailers(HITCHES).to_chained(r.park.state[-1])
    assert abs(r.park_distance - np.hypot(z[0], z[-1])) < 1e-15
    assert r.park_distance < 2e-3
    assert abs(r.follow.error[0, 0]) > 0.9  # started 1 m off the route
    assert abs(r.follow.error[-1, 0]) < 0.05


def test_backstepped_velocity_error_decays_at_k4():
    r = chapter.experiment_backstepping(duration=3.0)
    run = r.runs["backstepping, exact model"]
    for t in (0.1, 0.3, 0.5):
        k = np.searchsorted(run.t, t)
        ratio = run.velocity_error[k] / run.velocity_error[0]
        np.testing.assert_allclose(ratio, np.exp(-10.0 * t), rtol=0.05)
    for name in r.runs:
        error = r.runs[name].error
        np.testing.assert_array_equal(r.position_error(name), np.hypot(error[:, 0], error[:, 1]))
