import numpy as np
import pytest

import ricon


@pytest.fixture
def puma() -> ricon.ArmModel:
    return ricon.models.puma560()


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(12345)
