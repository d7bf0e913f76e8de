"""What a perturbed episode keeps of the nominal one's distance or steps.

One definition for the two stages that compare an episode with its robot's
nominal one: the robustness suite (assess/robustness.py), which reports each
perturbation's fraction kept, and the validated choice of the preferred robot
(evolution/validation.py), which with `choice.criterion = "kept"` counts
the episodes that keep at least KEPT_LINE of it. Both used to hold their own
copy; this module sits in the earliest stage so that neither imports the other.
"""

from __future__ import annotations

import numpy as np

# issue 12's line: a perturbation that leaves a robot less than half its distance stops it
KEPT_LINE = 0.5


def fraction_kept(value: float, nominal: float) -> float:
    """What a perturbed episode keeps of the nominal one's value, capped at 1 (nominal <= 0: 1 if
    it did no worse, else 0)."""
    if nominal <= 0:
        return 1.0 if value >= nominal else 0.0
    return min(1.0, value / nominal)


def keeps_line(value: np.ndarray, nominal: np.ndarray) -> np.ndarray:
    """Elementwise fraction_kept(value, nominal) >= KEPT_LINE, without the division: the cap at 1
    cannot move a fraction across a line below 1."""
    value, nominal = np.asarray(value, float), np.asarray(nominal, float)
    return np.where(nominal > 0, value >= KEPT_LINE * nominal, value >= nominal)
