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


def test_the_paper_s_searches_run_as_pymoo_problems() -> None:
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.algorithms.soo.nonconvex.ga import GA
    from pymoo.optimize import minimize

    import bipedevo
    from bipedevo.problems import BipedProblem

    cfg = bipedevo.load_config(preset="quick", overrides={"sim": {"episode_seconds": 1.0}})
    two = minimize(BipedProblem(cfg, phase=2), NSGA2(pop_size=12), ("n_gen", 2), seed=1)
    assert two.F.shape[1] == 2 and (two.F <= 0).all()
    again = bipedevo.evaluate(cfg, genes=np.atleast_2d(two.X)[:1])
    assert np.allclose(-np.atleast_2d(two.F)[0], again.objectives[0, 1:])
    one = minimize(BipedProblem(cfg, phase=1), GA(pop_size=12), ("n_gen", 2), seed=1)
    assert float(one.F[0]) == -bipedevo.evaluate(cfg, genes=np.atleast_2d(one.X)).distance[0]
    with pytest.raises(ValueError, match="phase 3"):
        BipedProblem(cfg, phase=3)
