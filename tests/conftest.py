from __future__ import annotations

import numpy as np
import pytest

from bipedevo.config import SimConfig


@pytest.fixture
def sim() -> SimConfig:
    """The package's physics with a short episode: tests look at the first second."""
    return SimConfig(episode_seconds=1.0)


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(12345)
