"""The reduced dynamics of wheeled robots from Python: energy and constraints are conserved,
the omnidirectional robot drives straight under equal torques, and bad models are refused."""

import numpy as np
import pytest

from ricon import mobile, sim
from ricon.exceptions import ModelError, ShapeError


def test_reduced_dynamics_conserve_energy_and_constraints():
    dd = mobile.differential_drive_dynamics()
    assert dd.sizes == (5, 2, 2)
    run = sim.simulate_mobile(dd, np.zeros(5), [0.6, 1.2], np.zeros((5000, 2)), 1e-3)
    assert run.q.shape == (5001, 5) and run.residual.shape == (5000,)
    assert np.ptp(run.energy) < 1e-9 * run.energy[0] and run.residual.max() < 1e-6
    np.testing.assert_allclose(run.energy[0], dd.kinetic_energy(np.zeros(5), [0.6, 1.2]))
    omni = mobile.omni_dynamics(mobile.models.uranus())
    a = omni.acceleration(np.zeros(7), np.zeros(3), np.full(4, 0.5))
    assert a[0] > 0 and abs(a[1]) < 1e-12 and abs(a[2]) < 1e-12
    with pytest.raises(ModelError, match="omnidirectional"):
        mobile.omni_dynamics(mobile.models.car())
    with pytest.raises(ModelError, match="mass"):
        mobile.differential_drive_dynamics(mass=-1.0)
    with pytest.raises(ShapeError):
        sim.simulate_mobile(dd, np.zeros(5), [0.0, 0.0], np.zeros((10, 3)), 1e-3)
