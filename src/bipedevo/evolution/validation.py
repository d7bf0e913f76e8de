"""Choosing the preferred solution by validation (`choice.rule = "validated"`).

The paper takes the final front's best f_movability as its preferred solution (Sec. III).
Under evaluation with perturbations that rule can prefer a robot that steps most regularly in
the few episodes it evolved on and falls in its own nominal one (studies/LOG.md, "Choosing
the preferred robot"). The validated rule re-simulates every front member over more episodes
than evolution saw and prefers the one that walks (the whole episode, at least four steps and
10 cm) in the most of them; ties go to the longer mean distance over them,
then to the paper's order. Counting walked episodes, not distances: a robot that lunges forward
and falls covers as much ground in a second as a walker in three, and a robot that stands
still is unaffected by a push but does not walk. With `choice.criterion = "kept"` an
episode counts where the robot walked it and kept at least half its nominal distance, the
threshold the robustness suite's target puts on each perturbation: a walker pushed back that
steps on and covers a tenth of its way walked, and kept nothing (ties then go to the episodes
walked, then as before). Measured on the falls sweep's fronts it chooses the same robots: the
walkers a push stops fall (studies/LOG.md, "Counting the distance kept"). With
`choice.criterion = "weakest"` the episodes are grouped by what they perturb (the nominal
episode, each kind of a one-factor episode, the grid's pushes forward, backward and its floor
steps: Scenario.kind) and the member whose smallest share of a group's episodes kept is the
greatest is preferred (ties: the most kept, then as before). The target asks that no single
perturbation keep less than half the distance: a minimum over kinds, which a count over all
episodes can trade away, 40 grid pushes against the 8 places of a floor step it always trips on.

The validation episodes are the run's scenario stream continued (evolution/scenarios.py):
drawn with `episodes = K + V`, the first K are the run's own perturbed episodes, bit for bit,
and the V after them are fresh draws of the same distribution; with `choice.pushes` and
`choice.steps` a grid follows them: the full push forward and backward at evenly spaced times
over the push window, and the full floor step at evenly spaced places (scenarios.validation_grid),
so that the count sees a push at every phase of a gait, which a few drawn times do not. The count
is over the nominal episode, the K, the V and the grid.

The robustness suite (assess/robustness.py: one perturbation at a time, fixed pushes at 1 s and
2 s, a 5 mm floor step 0.3 m ahead) is seen by neither evolution nor this choice (the grid's
times and places lie between the suite's): it stays a held-out test of whichever robot is chosen.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any

import numpy as np

from bipedevo import config as config_mod
from bipedevo.config import ChoiceConfig, Config
from bipedevo.evaluation import plan, scenarios
from bipedevo.simulation.kept import KEPT_LINE, keeps_line
from bipedevo.simulation.results import RolloutResult
from bipedevo.simulation.status import Status
from bipedevo.store import individual_id

# a walked episode: the whole of it, at least four alternating steps and 10 cm from the start
# (assess/run_summary.py's "walks", over the whole episode: stepping in place is not walking)
WALKED_STEPS, WALKED_DISTANCE = 4, 0.1
WALKED = f"the whole episode, ≥ {WALKED_STEPS} steps, ≥ {WALKED_DISTANCE * 100:g} cm"
# a "kept" episode keeps at least the suite's KEPT_LINE of its nominal distance: the target's
# threshold on each perturbation (simulation/kept.py, shared with assess/robustness.py)
KEPT = f"walked and ≥ {KEPT_LINE:g} of its nominal distance kept"
NOMINAL_GROUP = "nominal"  # the unperturbed episode's group for the "weakest" criterion


def validation_episodes(config: Config) -> plan.Episodes:
    """The K perturbed episodes the run's front evolved on (phase 2's last generation's) and the
    V drawn after them."""
    rb = plan.final(config)
    return dataclasses.replace(rb, episodes=rb.episodes + config.choice.episodes)


def walked_whole(result: RolloutResult) -> np.ndarray:
    """Which robots of an episode stepped through it: the whole episode, at least WALKED_STEPS
    steps, however far they went."""
    steps = np.array([len(s) for s in result.step_lengths])
    return (np.asarray(result.status) == int(Status.TIME_LIMIT)) & (steps >= WALKED_STEPS)


def walked(result: RolloutResult) -> np.ndarray:
    """Which robots of an episode walked it: the whole episode, at least WALKED_STEPS steps and
    WALKED_DISTANCE m."""
    return walked_whole(result) & (np.asarray(result.distance) >= WALKED_DISTANCE)


def kept(result: RolloutResult, nominal: RolloutResult) -> np.ndarray:
    """Which robots walked an episode and kept at least KEPT_LINE of their distance in the
    nominal one (the suite's fraction_kept(...) >= KEPT_LINE)."""
    return walked(result) & keeps_line(result.distance, nominal.distance)


def validation_scenarios(config: Config) -> list[scenarios.Scenario]:
    """The validation's perturbed episodes: the run's K and V drawn after them, then the grid
    (`choice.pushes`, `choice.steps`; scenarios.validation_grid)."""
    rb = validation_episodes(config)
    return scenarios.scenarios(config, rb) + scenarios.validation_grid(config)


def grid_on(choice: ChoiceConfig) -> bool:
    """Whether the validation counts a grid (a summary.json from before the keys has none)."""
    return choice.pushes + choice.steps > 0


def perturbation_groups(checked: Sequence[scenarios.Scenario]) -> list[str]:
    """What each validation episode perturbs, the nominal episode first: the groups the
    "weakest" criterion takes its shares over (a drawn episode of every quantity, `factors =
    "all"`, is "all")."""
    return [NOMINAL_GROUP, *(s.kind for s in checked)]


def group_shares(kept_each: np.ndarray, groups: Sequence[str]) -> dict[str, np.ndarray]:
    """Each group's share of its episodes each robot kept, the groups in the episodes' order.
    kept_each: (episodes, robots) bool, one row a group label."""
    kept_each = np.asarray(kept_each, dtype=bool)
    if kept_each.shape[0] != len(groups):
        raise ValueError(f"{kept_each.shape[0]} episodes and {len(groups)} group labels")
    label = np.array(groups)
    return {name: kept_each[label == name].mean(axis=0) for name in dict.fromkeys(groups)}


def weakest_shares(kept_each: np.ndarray, groups: Sequence[str]) -> tuple[np.ndarray, list[str]]:
    """Each robot's smallest share of a group's episodes kept (group_shares), and that group (the
    first in the episodes' order where shares tie)."""
    return _weakest(group_shares(kept_each, groups))


def _weakest(by_group: dict[str, np.ndarray]) -> tuple[np.ndarray, list[str]]:
    names, shares = list(by_group), np.array(list(by_group.values()))  # (groups, robots)
    weakest = shares.argmin(axis=0)  # argmin takes the first of equal shares
    return shares.min(axis=0), [names[g] for g in weakest]


def validate(config: Config, bits: np.ndarray, threads: int) -> dict[str, Any]:
    """Each robot's episodes walked, episodes kept and mean distance (m) over its validation
    episodes, whether it walked its nominal episode, its share of episodes kept of each kind of
    perturbation (group_shares) and the smallest of them (weakest_shares) with its kind."""
    checked = validation_scenarios(config)
    nominal, perturbed = scenarios.episodes(config, plan.NOMINAL, bits, threads, checked)
    everyone = (nominal, *perturbed)
    walked_each = [walked(r) for r in everyone]  # the nominal episode's first
    kept_each = np.array([kept(r, nominal) for r in everyone])
    shares = group_shares(kept_each, perturbation_groups(checked))
    weakest, weakest_of = _weakest(shares)
    return {
        "walked": np.sum(walked_each, axis=0).astype(int),
        "kept": kept_each.sum(axis=0).astype(int),
        "mean_distance": np.mean([r.distance for r in everyone], axis=0),
        "walked_nominal": walked_each[0],
        "weakest": weakest,
        "weakest_of": weakest_of,
        "shares": shares,
    }


def choose(
    walked_episodes: Sequence[int],
    mean_distance: Sequence[float],
    kept_episodes: Sequence[int] | None = None,
    weakest: Sequence[float] | None = None,
) -> int:
    """The index of the member that walked the most episodes (given kept_episodes: that kept the
    most, ties to the most walked), ties to the longer mean distance, then to the earlier member
    (the front comes sorted by the paper's rule: best f_movability, then f_efficiency, then
    slot); given weakest (each member's smallest share kept over what the episodes perturb),
    the member whose share is the greatest first, ties as before. A front in which nobody
    walked any keeps the paper's choice."""
    if len(walked_episodes) == 0:
        raise ValueError("an empty front has no preferred solution")
    if max(walked_episodes) == 0:
        return 0
    first = walked_episodes if kept_episodes is None else kept_episodes
    share = [0.0] * len(walked_episodes) if weakest is None else weakest
    return max(
        range(len(walked_episodes)),
        key=lambda j: (
            float(share[j]),
            int(first[j]),
            int(walked_episodes[j]),
            float(mean_distance[j]),
            -j,
        ),
    )


def choice_config(config: Config, **keys: Any) -> Config:
    """config with the validated choice's keys (`[choice]`) set to keys, through the checked
    loader, so that a finished run chosen from again is refused what a config would be (a grid on
    a run with no push or floor step, say): ConfigError naming it."""
    choice = dataclasses.replace(config.choice, rule="validated", **keys)
    return config_mod.loads(config_mod.dumps(dataclasses.replace(config, choice=choice)))


def _counts(choice: ChoiceConfig) -> tuple[bool, bool]:
    """Whether the rule counts the episodes kept, and whether by the weakest kind's share."""
    by_weakest = choice.criterion == "weakest"
    return choice.criterion == "kept" or by_weakest, by_weakest


def choose_by(found: dict[str, Any], choice: ChoiceConfig) -> int:
    """The member validate()'s counts found prefer by the choice's rule (its criterion): choose()
    given what the rule counts."""
    by_kept, by_weakest = _counts(choice)
    return choose(
        list(found["walked"]),
        list(found["mean_distance"]),
        list(found["kept"]) if by_kept else None,
        list(found["weakest"]) if by_weakest else None,
    )


def validate_front(
    config: Config, members: list[dict[str, Any]], bits: np.ndarray, threads: int
) -> tuple[dict[str, Any], dict[str, Any]]:
    """The preferred member of the front (members, sorted by the paper's rule, and their
    chromosomes bits) and summary.json's record of the choice: the rule, the episodes, the
    paper's own choice and every member's episodes walked, episodes kept and mean distance."""
    found = validate(config, bits, threads)
    choice = config.choice
    chosen = choose_by(found, choice)
    by_kept, by_weakest = _counts(choice)
    pool = choice.pool == "population"
    who = "member of the front or the final population" if pool else "front member"
    if by_weakest:
        rule = (
            f"the {who} whose smallest share of validation episodes kept ({KEPT}) over what "
            "they perturb is the greatest; ties: the most kept, the most walked, the longer mean "
            "distance, then the best f_movability"
        )
    elif by_kept:
        rule = (
            f"the {who} that keeps its walk ({KEPT}) in the most validation episodes; ties: "
            "the most walked, then the longer mean distance, then the best f_movability"
        )
    else:
        rule = (
            f"the {who} that walks ({WALKED}) in the most validation episodes; ties: the "
            "longer mean distance, then the best f_movability"
        )
    grid = {"grid_pushes": 2 * choice.pushes, "grid_steps": choice.steps} if grid_on(choice) else {}
    record = {
        "rule": rule,
        "criterion": choice.criterion,
        "episodes": {
            "nominal": 1,
            "evolved_on": plan.final(config).perturbed_episodes,
            "fresh": choice.episodes,
            **grid,
        },
        **({"grid_push": config.grid_push} if choice.pushes else {}),  # N·s
        **({"pool": "population"} if pool else {}),
        "movability_choice": individual_id(members[0]),
        "members": [
            {
                "robot": individual_id(m),
                "walked": int(w),
                "kept": int(k),
                "mean_distance": float(d),
                **({"weakest": float(share), "weakest_of": str(of)} if by_weakest else {}),
            }
            for m, w, k, d, share, of in zip(
                members,
                found["walked"],
                found["kept"],
                found["mean_distance"],
                found["weakest"],
                found["weakest_of"],
                strict=True,
            )
        ],
    }
    return members[chosen], record
