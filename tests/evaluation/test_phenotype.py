"""The blueprint: a config's genome layout, and a run's stored chromosomes read back."""

from __future__ import annotations

import numpy as np

from bipedevo import config, genome
from bipedevo.evaluation.phenotype import Blueprint


def test_a_blueprint_reads_the_chromosomes_of_stored_rows_back_in_order() -> None:
    bp = Blueprint(config.load(preset="quick"))
    bits = bp.layout.random(5, np.random.default_rng(3))
    rows = [{"genome": genome.to_hex(b), "idx": i} for i, b in enumerate(bits)]
    assert bits.shape == (5, bp.layout.total_bits)
    assert np.array_equal(bp.chromosomes(rows), bits)
    assert np.array_equal(bp.chromosomes(rows[::-1]), bits[::-1])
    other = Blueprint(config.load(preset="quick-oscillator"))
    assert other.layout.total_bits != bp.layout.total_bits  # the layout decides the length read
