import os

import numpy as np
import pytest
from hypothesis import settings

from eosma.kinematics import get_robot

# The command line compiles an algorithm's helpers in a second process on a first run
# (eosma.precompile); in tests, which run on every core already, only its own tests do.
os.environ.setdefault("EOSMA_PRECOMPILE", "0")

# Generated-input tests: a small, fixed set of examples by default; HYPOTHESIS_PROFILE=long
# for a longer random search on demand.
settings.register_profile("fast", max_examples=30, deadline=None, derandomize=True,
                          database=None)
settings.register_profile("long", max_examples=1000, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "fast"))


@pytest.fixture(scope="session")
def arm():
    return get_robot("paper7dof")


@pytest.fixture
def rng():
    return np.random.default_rng(12345)

