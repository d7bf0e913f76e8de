"""Foot touchdowns and steps, from a robot's per-control-step foot contacts (for eq. 6).

A touchdown is a foot landing after at least sim.detection.min_swing_time off the floor
(a shorter gap is a bounce of the same contact). A step is a touchdown of the
other foot than the last step's; its length is the forward distance between
the two feet at that moment. The foot that bears the robot at t = 0 counts as
the last step's foot, so the first step is the first landing of the other one.

The rollout only records contacts and foot positions while it runs; events are
found afterwards, per robot, which keeps the step loop short.
"""

from __future__ import annotations

import numpy as np


def touchdowns(
    contact: np.ndarray, foot_x: np.ndarray, times: np.ndarray, support: int, min_swing_time: float
) -> np.ndarray:
    """(k, 3) rows (time, foot, x) of one robot's touchdowns, in time order.

    contact, foot_x: (steps, 2) per control step; support: 0 left, 1 right, -1 both
    feet bearing the robot at t = 0 (they count as on the floor before step 0).
    """
    events: list[tuple[float, int, float]] = []
    for foot in (0, 1):
        on_floor_before = support in (-1, foot)
        series = np.concatenate([[on_floor_before], contact[:, foot]]).astype(np.int8)
        change = np.diff(series)
        lands = np.flatnonzero(change == 1)  # step index of each landing
        lifts = np.flatnonzero(change == -1)
        for k in lands:
            earlier = lifts[lifts < k]
            # in the air since t = 0, a foot has swung long enough; else count its steps off the floor
            swing = np.inf if earlier.size == 0 else times[k] - times[earlier[-1]]
            if swing >= min_swing_time - 1e-12:
                events.append((float(times[k]), foot, float(foot_x[k, foot])))
    events.sort()
    return np.array(events, float).reshape(-1, 3)


def steps(
    events: np.ndarray,
    foot_x: np.ndarray,
    times: np.ndarray,
    support: int,
    signed: bool = False,
    direction: float = 1.0,
) -> np.ndarray:
    """Lengths of the alternating steps among the touchdowns, m: |x_landing - x_other| (what eq. 6
    is computed from), or with signed the landing foot's lead over the other in the direction the
    robot travels (direction: the sign of its displacement; negative when the foot lands behind:
    studies/tools/rescore_signed_steps.py measures what the absolute length lets phase 2 reward)."""
    last = support
    out: list[float] = []
    for t, foot, x in events:
        f = int(foot)
        if f != last:
            k = int(np.searchsorted(times, t - 1e-12))
            lead = x - float(foot_x[k, 1 - f])
            out.append(lead * (1.0 if direction >= 0 else -1.0) if signed else abs(lead))
            last = f
    return np.array(out, float)
