import numpy as np
import pytest

from turbine import load_turbine
from turbine.devices import make_devices


@pytest.fixture(scope="session")
def nrel():
    return load_turbine()


@pytest.fixture(scope="session")
def nrel_elastodyn_shapes():
    return load_turbine(mode_shape_source="elastodyn")


@pytest.fixture
def rng():
    return np.random.default_rng(20141213)


def devices(kind, turbine, **kw):
    return make_devices(kind, turbine, **kw)
