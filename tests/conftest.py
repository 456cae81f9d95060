import os

# the tests run Exudyn's range-checked build (multibody_model/_exudyn.py); test_multibody checks
# that the fast build the CLI uses gives the same numbers
os.environ.setdefault("CCATMD_EXUDYN_FAST", "0")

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
