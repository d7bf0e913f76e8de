"""The one definition of what an episode keeps, shared by the suite and the validated choice."""

from __future__ import annotations

import numpy as np

from bipedevo.assess import robustness
from bipedevo.evolution import validation
from bipedevo.simulation.kept import KEPT_LINE, fraction_kept, keeps_line


def test_the_fraction_kept_is_capped_at_one_and_judges_a_nominal_of_zero_or_less_by_no_worse() -> None:
    assert fraction_kept(0.5, 2.0) == 0.25
    assert fraction_kept(3.0, 2.0) == 1.0  # going further than nominal keeps all of it
    assert fraction_kept(-0.1, 0.0) == 0.0 and fraction_kept(0.0, 0.0) == 1.0
    assert fraction_kept(-0.2, -0.3) == 1.0 and fraction_kept(-0.4, -0.3) == 0.0


def test_keeps_line_is_the_scalar_fraction_against_the_line_elementwise() -> None:
    rng = np.random.default_rng(12)
    nominal = np.concatenate([rng.uniform(-1.0, 3.0, 400), [0.0, 0.0, 1.0, 2.0]])
    value = np.concatenate([rng.uniform(-1.0, 4.0, 400), [0.0, -1e-9, 0.5, 0.999999]])
    expected = [fraction_kept(v, n) >= KEPT_LINE for v, n in zip(value, nominal, strict=True)]
    assert keeps_line(value, nominal).tolist() == expected
    assert expected[-4:] == [True, False, True, False]  # exactly half keeps; just under does not


def test_both_stages_use_the_shared_definition() -> None:
    assert KEPT_LINE == 0.5  # issue 12's target line
    assert robustness.fraction_kept is fraction_kept
    assert validation.keeps_line is keeps_line
