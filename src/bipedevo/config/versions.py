"""Config versions: each version's defaults, so that a config loads as it was made.

A changed default or a moved key is a new version, as Gymnasium's Walker2d-v5 stands beside -v4: a
config file states `version = N`; one without it is version 1, bipedevo 0.1.0's, and loads over
v1.toml (every default as 0.1.0 had it) and hashes by 0.1.0's run-id rule, so every run directory
made before versions existed keeps its id, resumes and replays. An older version N loads over
vN.toml and keeps its own run-id rule likewise. The dataclasses' defaults (sections.py) are the
current version's.

A key that leaves the config is retired: an old config holding its neutral value (the one that
changes nothing) loads without it; any other value is refused with the commit that last had it.
"""

from __future__ import annotations

import hashlib
import json
import tomllib
from collections.abc import Iterable, Mapping
from importlib import resources
from typing import Any

from bipedevo.config.fields import ConfigError, merge

VERSION = 4

# what version 2 changed against version 1 (docs/config.md): the loop and the floor every preset
# had set since 0.1.0's hard-floor runs (docs/paper.md, "The floor"), and signed step lengths
CHANGED_IN: dict[int, dict[str, tuple[Any, Any]]] = {
    2: {
        "sim.loop": ("python", "compiled"),
        "sim.contact_timeconst": (0.02, 0.002),
        "sim.touch_margin": (0.0, 0.0005),
        # eq. 6 with signed step lengths: phase 2 at the paper's budget keeps the walk
        # (docs/results.md, section 1)
        "sim.step_length": ("absolute", "signed"),
    },
    3: {},  # no default changed: the choice's keys moved to [choice] (MOVED)
    4: {},  # no default changed: keys moved (MOVED_4), the schedule a plan (_schedule)
}

# version 1's keys that came after runs existed, with the value that reproduces those runs: a v1
# config holding that value hashes as if the key were absent (0.1.0's run-id rule)
V1_LATER_KEYS: dict[tuple[str, ...], Any] = {
    ("sim", "loop"): "python",
    ("sim", "planted_start"): False,
    ("sim", "contact_timeconst"): 0.02,
    ("sim", "touch_margin"): 0.0,
    ("sim", "step_length"): "absolute",
    ("sim", "touch_check"): "control_step",
    ("robustness", "timesteps"): "drawn",
    ("robustness", "floor_step"): 0.0,
    ("robustness", "pushes"): "drawn",
    ("controller", "network", "inputs"): "paper",
    ("robustness", "preferred"): "movability",
    ("robustness", "validation_episodes"): 24,
    ("robustness", "factors"): "all",
    ("robustness", "magnitudes"): "drawn",
    ("robustness", "phase1"): True,
    ("robustness", "phase2_episodes"): 0,
    ("robustness", "push_episodes"): 0,
    ("robustness", "redraw"): "never",
    ("robustness", "draw"): 0,
    ("robustness", "falls"): "kept",
    ("robustness", "push_count"): 1,
    ("robustness", "push_skew"): 1.0,
    ("robustness", "push_timing"): "clock",
    ("robustness", "validation_criterion"): "walked",
    ("robustness", "validation_nominal_walk"): False,
    ("robustness", "validation_pool"): "front",
    ("robustness", "validation_pushes"): 0,
    ("robustness", "validation_push"): 0.0,
    ("robustness", "validation_steps"): 0,
    ("robustness", "floor_rises"): 1,
    ("robustness", "phase1_floor_steps"): 0,
    ("robustness", "phase1_floor_from"): 0,
    ("robustness", "phase1_push_episodes"): 0,
    ("robustness", "phase1_push_from"): 0,
    ("robustness", "phase1_pushed_floor_steps"): 0,
    ("phase2", "min_distance"): 0.0,
    ("robustness", "phase2_combine"): "same",
    ("controller", "network", "placement"): False,
    ("controller", "network", "placement_range"): 0.5,
    ("controller", "oscillator", "touch_threshold"): 0.0,
}

# keys no version has any more: (the neutral value, the commit that last had them). An old config
# at the neutral value loads without the key; another value is refused naming the commit
RETIRED: dict[tuple[str, ...], tuple[Any, str]] = {
    # robustness variants measured once, on which no configuration of docs/results.md builds
    # (studies/LOG.md: "Three episodes at every timestep", "Pushes in the start-up", "A train of
    # three pushes", "Pushes by the step", "At the ends of the ranges, in both phases", "Every
    # episode's distance beside the pushes", "The distance floor with a new draw each
    # generation", "A staircase after a flat start")
    ("robustness", "timesteps"): ("drawn", "6fe0844"),
    ("robustness", "push_skew"): (1.0, "6fe0844"),
    ("robustness", "push_count"): (1, "6fe0844"),
    ("robustness", "push_timing"): ("clock", "6fe0844"),
    ("robustness", "phase2_episodes"): (0, "6fe0844"),
    ("robustness", "phase2_combine"): ("same", "6fe0844"),
    ("robustness", "validation_nominal_walk"): (False, "6fe0844"),
    ("robustness", "phase1_floor_from"): (0, "6fe0844"),
    # the network's balance inputs and foot placement path: no seed more met the robustness
    # target with either (studies/LOG.md, "One perturbation per episode", "Foot placement in
    # the network")
    ("controller", "network", "inputs"): ("paper", "6fe0844"),
    ("controller", "network", "placement"): (False, "6fe0844"),
    ("controller", "network", "placement_range"): (0.5, "6fe0844"),
    # constants of the code since version 4: a divergence guard, the phase reset's swing
    ("sim", "max_speed"): (1000.0, "fa3410e"),
    ("controller", "oscillator", "phase_reset_swing"): (0.1, "fa3410e"),
}
# the version from which a retired key is gone (before it, every config holds it): the older
# versions' run ids hash it at its neutral value
RETIRED_IN: dict[tuple[str, ...], int] = {
    ("sim", "max_speed"): 4,
    ("controller", "oscillator", "phase_reset_swing"): 4,
}


# keys that moved: (the path before version MOVED_IN, the current path). The choice of the
# preferred robot has a section of its own since version 3 (it acts with or without robust
# evaluation)
MOVED_IN = 3
MOVED: dict[tuple[str, ...], tuple[str, ...]] = {
    ("robustness", "preferred"): ("choice", "rule"),
    ("robustness", "validation_episodes"): ("choice", "episodes"),
    ("robustness", "validation_criterion"): ("choice", "criterion"),
    ("robustness", "validation_pool"): ("choice", "pool"),
    ("robustness", "validation_pushes"): ("choice", "pushes"),
    ("robustness", "validation_push"): ("choice", "push"),
    ("robustness", "validation_steps"): ("choice", "steps"),
}


def _nested(
    section: tuple[str, ...], table: str, keys: Iterable[str], suffix: str = ""
) -> dict[tuple[str, ...], tuple[str, ...]]:
    """Each key of section moved into its sub-table `table`, less `suffix`."""
    return {(*section, k): (*section, table, k.removesuffix(suffix)) for k in keys}


_OSCILLATOR_RANGES = (
    "tau", "tau_adapt", "beta", "tonic", "inhibition", "coupling", "feedback", "gain", "initial_u",
    "amplitude", "hip_bias", "knee_bias", "servo_kp", "hip_kd", "knee_kd", "posture_kp",
    "posture_kd", "posture_pitch", "placement_d", "placement_v",
)  # fmt: skip
# version 4: physical constants and decoding ranges in named sub-tables, so that the keys a
# user meets are the experiment's (docs/config.md)
MOVED_4: dict[tuple[str, ...], tuple[str, ...]] = {
    **_nested(
        ("sim",),
        "physics",
        (
            "integrator",
            "gravity",
            "friction",
            "link_radius",
            "foot_radius",
            "joint_damping",
            "armature",
            "joint_limit_timeconst",
            "contact_timeconst",
        ),
    ),
    **_nested(("sim",), "detection", ("touch_margin", "touch_check", "flight_tolerance", "min_swing_time")),
    **_nested(
        ("body",), "dimensions", ("leg_length", "link_density", "upper_body_length", "upper_body_mass")
    ),
    **_nested(("controller", "network"), "ranges", ("weight_range", "output_range"), "_range"),
    **_nested(("controller", "oscillator"), "ranges", [f"{k}_range" for k in _OSCILLATOR_RANGES], "_range"),
    **_nested(
        ("genome",),
        "ranges",
        ("pitch_range", "joint_rate_range", "pitch_rate_range", "forward_speed_range"),
        "_range",
    ),
}
MOVES: dict[int, dict[tuple[str, ...], tuple[str, ...]]] = {MOVED_IN: MOVED, 4: MOVED_4}

# version 4's variants of the oscillator: its five mechanisms' keys as version 3 had them
MECHANISMS: dict[str, dict[str, Any]] = {
    "paper": {
        "drive": "torque",
        "thigh_angle": "relative",
        "posture": False,
        "phase_reset": False,
        "placement": False,
    },
    "servo-v1": {
        "drive": "servo",
        "thigh_angle": "absolute",
        "posture": True,
        "phase_reset": True,
        "placement": True,
    },
}


# version 4: robust evaluation's schedule is a named plan (evaluation/plan.py) and its ranges a
# sub-table. Before it, [robustness] held the ranges and 14 keys of schedule, which every plan
# fixes; an older config maps onto the plan whose keys it holds exactly, and any other schedule
# (a research variant of studies/LOG.md) is refused naming the last commit that ran it
PLAN_IN = 4
PLAN_KEYS = {"plan", "episodes", "ranges"}  # version 4's [robustness]
PLAN_COMMIT = "6ca9f8b"
RANGE_KEYS = (
    "mass",
    "upper_body_mass",
    "friction",
    "torque_limit",
    "push",
    "noise",
    "delay",
    "finest_timestep_divisor",
    "floor_step",
)
PUSH_WINDOW = [0.5, 3.0]  # s: when a push comes; a constant of every plan since version 4


def _schedule(plan: str, episodes: int, phase1_generations: int) -> dict[str, Any]:
    """The 16 schedule keys of version 3's [robustness] that a plan is."""
    out: dict[str, Any] = {
        "episodes": 0 if plan == "nominal" else episodes,
        "combine": "mean",
        "falls": "kept",
        "factors": "all",
        "magnitudes": "drawn",
        "pushes": "drawn",
        "push_window": PUSH_WINDOW,
        "floor_rises": 1,
        "phase1": True,
        "phase1_floor_steps": 0,
        "phase1_push_episodes": 0,
        "phase1_push_from": 0,
        "phase1_pushed_floor_steps": 0,
        "push_episodes": 0,
        "redraw": "never",
        "draw": 0,
    }
    if plan == "curriculum-v1":  # evaluation/plan.py's curriculum, in version 3's keys
        out.update(
            combine="worst-in-phase-2",
            falls="scaled",
            factors="one",
            magnitudes="bounds",
            floor_rises=2,
            phase1=False,
            phase1_floor_steps=1,
            phase1_push_episodes=2,
            phase1_push_from=phase1_generations // 2,
            phase1_pushed_floor_steps=3,
            push_episodes=6,
            redraw="phase1",
        )
    return out


PLAN_NAMES = ("nominal", "drawn-v1", "curriculum-v1", "timestep-v1")
# the plans a version-3 schedule is matched against (timestep-v1 came after version 3: a version-3
# file states its schedule key by key, and 6ca9f8b runs it)
V3_PLANS = ("nominal", "drawn-v1", "curriculum-v1")


def robustness_v4(old: Mapping[str, Any], phase1_generations: int, version: int) -> dict[str, Any]:
    """Version 3's [robustness] (every key present, older defaults beneath) as version 4's:
    its plan, its episodes, its ranges; keys of neither left in for the unknown-key error."""
    rest = dict(old)
    ranges = {k: rest.pop(k) for k in RANGE_KEYS if k in rest}
    episodes = rest.get("episodes", 0)
    best: tuple[int, str, list[tuple[str, Any, Any]]] | None = None
    for plan in V3_PLANS:
        if (plan == "nominal") != (episodes == 0):
            continue
        wanted = _schedule(plan, episodes, phase1_generations)
        differ = [(k, rest.get(k), v) for k, v in wanted.items() if k in rest and _plain(rest[k]) != v]
        if not differ:
            new = {k: v for k, v in rest.items() if k not in wanted}
            new.update(plan=plan, ranges=ranges)
            if plan != "nominal":
                new["episodes"] = episodes
            return new
        if best is None or len(differ) < best[0]:
            best = (len(differ), plan, differ)
    assert best is not None
    _, plan, differ = best
    key, value, wanted_value = differ[0]
    raise ConfigError(
        f"robustness.{key} = {value!r} (config version {version}) is a schedule of robust evaluation "
        f"that no plan of version {PLAN_IN} runs (the nearest, robustness.plan = {plan!r}, has "
        f"{wanted_value!r}): it ran at {PLAN_COMMIT}: `git checkout {PLAN_COMMIT} && pip install -e .` "
        "reruns that config"
    )


def robustness_v3(new: Mapping[str, Any], phase1_generations: int) -> dict[str, Any]:
    """Version 4's [robustness] as version 3 held it (robustness_v4's inverse): what an older
    version's run id hashes."""
    rest = dict(new)
    plan, episodes = rest.pop("plan", "nominal"), rest.pop("episodes", 9)
    return {**rest.pop("ranges", {}), **rest, **_schedule(plan, episodes, phase1_generations)}


def _shape_v3(table: dict[str, Any]) -> None:
    """A version-4 table's robustness, shank range and oscillator variant as version 3 held
    them, in place (robustness_v3, _shape_v4's inverse)."""
    if "robustness" in table:
        generations = table.get("phase1", {}).get("generations", 0)
        table["robustness"] = robustness_v3(table["robustness"], generations)
    dims = table.get("body", {}).get("dimensions", {})
    if "shank" in dims:
        table["body"]["shank_min"], table["body"]["shank_max"] = dims.pop("shank")
    osc = table.get("controller", {}).get("oscillator", {})
    if "variant" in osc:
        osc.update(MECHANISMS[osc.pop("variant")])


def _plain(value: Any) -> Any:
    return list(value) if isinstance(value, tuple) else value


def defaults(version: int) -> dict[str, Any]:
    """Every default of an older version as a nested table (the current one's are the dataclasses')."""
    if not 1 <= version < VERSION:
        raise ValueError(f"no stored defaults for config version {version}")
    text = resources.files("bipedevo.config").joinpath(f"v{version}.toml").read_text("utf-8")
    return tomllib.loads(text)


def version_of(data: Mapping[str, Any], absent: int = 1) -> int:
    """The version a config table states; `absent` where it states none (a file: 1)."""
    version = data.get("version", absent)
    if isinstance(version, bool) or not isinstance(version, int):
        raise ConfigError(f"version = {version!r} must be an integer")
    if not 1 <= version <= VERSION:
        raise ConfigError(
            f"version = {version} is not a config version this bipedevo reads: it reads 1 to {VERSION}"
            + (" (a newer bipedevo wrote it)" if version > VERSION else "")
        )
    return version


def _pop(table: dict[str, Any], path: tuple[str, ...]) -> tuple[bool, Any]:
    *parents, key = path
    for name in parents:
        inner = table.get(name)
        if not isinstance(inner, dict):
            return False, None
        table = inner
    if key not in table:
        return False, None
    return True, table.pop(key)


def _put(table: dict[str, Any], path: tuple[str, ...], value: Any) -> None:
    *parents, key = path
    for name in parents:
        table = table.setdefault(name, {})
    table[key] = value


def _move(table: dict[str, Any], moves: Iterable[tuple[tuple[str, ...], tuple[str, ...]]]) -> list[str]:
    """Each (from, to) key of moves that table holds moved there, in place; the keys it moved."""
    moved = []
    for old, new in moves:
        found, value = _pop(table, old)
        if found:
            _put(table, new, value)
            moved.append(".".join(old))
    return moved


def upgrade(data: Mapping[str, Any], absent: int = 1) -> dict[str, Any]:
    """A config table of any version as the current sections read it: an old version's
    defaults laid under it and its moved keys moved, retired keys checked and dropped, an older
    [robustness] as its plan, `version` kept."""
    version = version_of(data, absent)
    table = json.loads(json.dumps(data))  # a deep copy of plain data: the caller's stays as it was
    for since, moves in MOVES.items():
        moved = _move(table, moves.items())
        if moved and version >= since:
            new = ".".join(moves[tuple(moved[0].split("."))])
            raise ConfigError(f"{moved[0]} is {new} since config version {since}")
    if version >= PLAN_IN:
        _refuse_old_shape(table)
    rb = table.get("robustness")
    if version < PLAN_IN and isinstance(rb, dict) and "plan" in rb and set(rb) - PLAN_KEYS:
        # an older file that states its schedule key by key, laid over a preset that names a
        # plan: the file's keys lie over the preset's, and in its version they are the schedule
        del rb["plan"]
    # a table in version 4's shape (a config of an older version written by this bipedevo)
    planned = not isinstance(rb, dict) or "plan" in rb or "ranges" in rb
    if version >= PLAN_IN and isinstance(rb, dict):
        _refuse_old_robustness(rb)
    if version < VERSION:
        older = defaults(version)
        for since, moves in MOVES.items():
            if version < since:
                _move(older, moves.items())
        _retire(older)
        if planned and version < PLAN_IN:
            older["robustness"] = robustness_v4(older["robustness"], 0, version)
        if version < PLAN_IN:
            _drop_replaced(older, table)
        table = merge(older, table)
        if version < PLAN_IN:
            _shape_v4(table, version)
    _retire(table)
    if version < PLAN_IN and not planned:
        generations = table.get("phase1", {}).get("generations", 0)
        table["robustness"] = robustness_v4(table["robustness"], generations, version)
    table["version"] = version
    return table


def _drop_replaced(older: dict[str, Any], table: Mapping[str, Any]) -> None:
    """An older version's defaults less the keys that table holds in version 4's shape already
    (a config of that version written by this bipedevo): its shank pair, its variant."""
    if "shank" in table.get("body", {}).get("dimensions", {}):
        for key in ("shank_min", "shank_max"):
            older["body"].pop(key, None)
    if "variant" in table.get("controller", {}).get("oscillator", {}):
        for key in MECHANISMS["paper"]:
            older["controller"]["oscillator"].pop(key, None)


def _shape_v4(table: dict[str, Any], version: int) -> None:
    """An older table's shank range and oscillator mechanisms (its defaults beneath it) as
    version 4's pair and variant, in place."""
    body = table.setdefault("body", {})
    if "shank_min" in body or "shank_max" in body:
        body.setdefault("dimensions", {})["shank"] = [body.pop("shank_min"), body.pop("shank_max")]
    osc = table.setdefault("controller", {}).setdefault("oscillator", {})
    held = {k: osc.pop(k) for k in MECHANISMS["paper"] if k in osc}
    if not held:
        return
    for variant, keys in MECHANISMS.items():
        if held == keys:
            osc["variant"] = variant
            return
    nearest = min(MECHANISMS, key=lambda v: sum(held[k] != MECHANISMS[v][k] for k in held))
    key = next(k for k in held if held[k] != MECHANISMS[nearest][k])
    raise ConfigError(
        f"controller.oscillator.{key} = {held[key]!r} (config version {version}) with the other "
        f"mechanisms is no variant of version {PLAN_IN} (the nearest, controller.oscillator.variant = "
        f"{nearest!r}, has {MECHANISMS[nearest][key]!r}): it ran at fa3410e: `git checkout fa3410e "
        "&& pip install -e .` reruns that config"
    )


def _refuse_old_shape(table: Mapping[str, Any]) -> None:
    """A version-4 table holding version 3's shank keys or mechanisms: told what they became."""
    body = table.get("body", {})
    for key in ("shank_min", "shank_max"):
        if isinstance(body, dict) and key in body:
            raise ConfigError(
                f"body.{key} is body.dimensions.shank = [low, high] since config version {PLAN_IN}"
            )
    osc = (
        table.get("controller", {}).get("oscillator", {}) if isinstance(table.get("controller"), dict) else {}
    )
    for key in MECHANISMS["paper"]:
        if isinstance(osc, dict) and key in osc:
            raise ConfigError(
                f"controller.oscillator.{key} is part of controller.oscillator.variant since config "
                f'version {PLAN_IN}: "paper" or "servo-v1" (docs/controllers.md)'
            )


def _retire(table: dict[str, Any]) -> None:
    """The retired keys out of table, in place: refused where not at their neutral value."""
    for path, (neutral, commit) in RETIRED.items():
        found, value = _pop(table, path)
        if found and value != neutral:
            raise ConfigError(
                f"{'.'.join(path)} = {value!r} was retired after {commit}: "
                f"`git checkout {commit} && pip install -e .` reruns that config"
            )


def _refuse_old_robustness(rb: Mapping[str, Any]) -> None:
    """A version-4 [robustness] holding a key of version 3's: told where it went."""
    for key in rb:
        if key in RANGE_KEYS:
            raise ConfigError(f"robustness.{key} is robustness.ranges.{key} since config version {PLAN_IN}")
        if key in _schedule("nominal", 0, 0) and key != "episodes":
            raise ConfigError(
                f"robustness.{key} is part of the plan since config version {PLAN_IN}: set "
                f"robustness.plan to one of {', '.join(map(repr, PLAN_NAMES))} (docs/robustness.md)"
            )


# keys version 4 gained after its first runs (model C and servo joints, issue 63), at the values
# that leave a body as it was: older versions never had them, and a version-4 run that leaves
# them there keeps the id it was made with
LATER_4: dict[tuple[str, ...], Any] = {
    ("body", "actuator"): "torque",
    ("body", "lock_hip_yaw"): False,
    ("body", "servo"): {"no_load_speed": 6.0, "kp": 10.0, "armature": 0.005, "backlash": 0.0},
    ("body", "dimensions", "hip_width"): [0.06, 0.12],
    ("body", "dimensions", "foot_length"): [0.08, 0.16],
    ("body", "dimensions", "servo_mass"): 0.045,
}


def _drop_later_4(table: dict[str, Any], only_neutral: bool) -> None:
    for path, neutral in LATER_4.items():
        inner: Any = table
        for name in path[:-1]:
            inner = inner.get(name, {}) if isinstance(inner, dict) else {}
        found = isinstance(inner, dict) and path[-1] in inner
        if found and (not only_neutral or inner[path[-1]] == neutral):
            inner.pop(path[-1])


def shaped_as(content: Mapping[str, Any], version: int) -> dict[str, Any]:
    """A current config table (to_dict) in the shape an older version wrote it: its keys back
    where that version had them, its retired keys at their neutral values, [choice] inside
    [robustness] before version 3 (the section itself gone)."""
    table = json.loads(json.dumps(content))  # a deep copy of plain data
    if version < PLAN_IN:
        _drop_later_4(table, only_neutral=False)
        _shape_v3(table)
    for since, moves in sorted(MOVES.items(), reverse=True):
        if version < since:
            _move(table, ((new, old) for old, new in moves.items()))
    for path, gone_in in RETIRED_IN.items():
        if version < gone_in:
            _put(table, path, RETIRED[path][0])
    if version == 1:
        for path, (neutral, _) in RETIRED.items():
            _put(table, path, neutral)
    if version < MOVED_IN:
        table.pop("choice", None)
    if version < PLAN_IN:  # the sub-tables version 4 made, empty now
        for *parents, name in {new[:-1] for new in MOVED_4.values()}:
            inner = table
            for key in parents:
                inner = inner.get(key, {})
            if inner.get(name) == {}:
                inner.pop(name)
    return table


def run_content(content: Mapping[str, Any]) -> dict[str, Any]:
    """What a run's id hashes, from the config as a nested table (to_dict): the config less the
    evaluator (where and on how many workers it runs changes nothing) and robust evaluation's
    section when it is off; for an older version, the table its bipedevo hashed (shaped_as;
    version 1: 0.1.0's, no `version`, later keys at their neutral values left out), so its runs
    keep their ids."""
    version = content.get("version", 1)
    table = shaped_as(content, version)
    _drop_later_4(table, only_neutral=True)
    table.pop("evaluator", None)
    if version == 1:
        table.pop("version", None)
    rb = table.get("robustness", {})
    neutral_rule = V1_LATER_KEYS[("robustness", "preferred")]  # the one key that acts with K = 0
    if version >= PLAN_IN:
        # off, the section changes nothing, unless the validated choice draws from its ranges
        if rb.get("plan", "nominal") == "nominal" and table.get("choice", {}).get("rule") != "validated":
            table.pop("robustness", None)
    elif rb.get("episodes", 0) == 0 and rb.get("preferred", neutral_rule) == neutral_rule:
        table.pop("robustness", None)
    if version == 1:
        for (*parents, key), neutral in V1_LATER_KEYS.items():
            inner = table
            for name in parents:
                inner = inner.get(name, {})
            if inner.get(key, neutral) == neutral:
                inner.pop(key, None)
    return table


def run_id(content: Mapping[str, Any]) -> str:
    """The run id of a config table: 12 hex digits of the sha256 of run_content."""
    return hashlib.sha256(json.dumps(run_content(content), sort_keys=True).encode()).hexdigest()[:12]
