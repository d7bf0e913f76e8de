"""The Python API's simulator for an optimiser of one's own: genes as reals, objectives as an array."""

from __future__ import annotations

import numpy as np
import pytest


def test_evaluate_takes_real_genes_and_returns_the_objectives_as_an_array_with_senses() -> None:
    import bipedevo
    from bipedevo.evaluation.phenotype import Blueprint

    cfg = bipedevo.load_config(preset="quick", overrides={"sim": {"episode_seconds": 1.0}})
    n = bipedevo.gene_count(cfg)
    genes = np.random.default_rng(3).uniform(0.0, 1.0, (6, n))
    by_genes = bipedevo.evaluate(cfg, genes=genes)
    bits = Blueprint(cfg).layout.from_unit(genes)
    by_bits = bipedevo.evaluate(cfg, bits)
    assert np.array_equal(by_genes.objectives, by_bits.objectives)
    assert by_genes.objectives.shape == (6, 3) and by_genes.SENSES == ("max", "max", "max")
    assert np.array_equal(by_genes.objectives[:, 0], by_genes.distance)
    # each gene at its field's ends decodes to the field's ends
    decoded = Blueprint(cfg).layout.decode(Blueprint(cfg).layout.from_unit(np.ones((1, n))))
    assert all(np.allclose(decoded[f.name], f.high) for f in Blueprint(cfg).layout.fields)
    with pytest.raises(ValueError, match="bits or genes"):
        bipedevo.evaluate(cfg)
    with pytest.raises(ValueError, match=r"in \[0, 1\]"):
        bipedevo.evaluate(cfg, genes=genes * 2.0)
