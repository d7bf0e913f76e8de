"""Take a robot out of a run: robot.xml (MJCF) and controller.json, and replay from those alone.

robot.xml is the very MJCF text the run simulated (morphology.compile_model),
so `python -m mujoco.viewer --mjcf robot.xml` shows the robot that was scored.
controller.json holds everything else needed to re-simulate it: the
controller's parameters by name, the initial state, the control period and
the episode rules; docs/export.md describes the schema. replay() reads only
these two files and reproduces the stored quantities and objectives bit for bit.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from bipedevo import genome
from bipedevo.config import SimConfig
from bipedevo.evaluation.phenotype import Blueprint
from bipedevo.interop.robot import EvolvedRobot, controller_document, find_individual, from_export, robot_xml
from bipedevo.simulation import body, objectives
from bipedevo.simulation.morphology import to_mjcf
from bipedevo.simulation.results import RolloutResult
from bipedevo.simulation.status import Status
from bipedevo.store import RunStore, StoreError


def export(run_dir: str | Path, out: str | Path, individual: str | None = None) -> Path:
    store = RunStore(run_dir, readonly=True)
    config = store.load_config()
    row = find_individual(store, individual)
    bits = genome.from_hex(row["genome"], Blueprint(config).layout.total_bits)
    doc = controller_document(config, bits, row)
    store.close()
    morph = body.from_table(doc["body"])
    robot = EvolvedRobot.from_document(doc, to_mjcf(morph, config.sim), "export")
    if config.robustness.plan != "nominal":
        # the row's objectives combine the plan's episodes; beside them the robot's own episode's,
        # what a replay gives and checks its distance against
        own = _quantities(robot.rollout(), config.sim)
        doc["expected"]["episode"] = {k: own[k] for k in ("distance", "efficiency", "movability")}
    qpos, qvel = robot.initial_pose()
    folder = Path(out)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        (folder / "robot.xml").write_text(robot_xml(morph, config.sim, qpos, qvel), encoding="utf-8")
        (folder / "controller.json").write_text(json.dumps(doc, indent=2) + "\n", encoding="utf-8")
    except OSError as exc:
        raise StoreError(f"cannot write the export into {folder}: {exc.strerror or exc}") from exc
    return folder


def _quantities(result: RolloutResult, sim: SimConfig) -> dict[str, Any]:
    values = objectives.evaluate(result)
    cot = objectives.cost_of_transport(result.abs_work, result.mass, result.distance, sim.physics.gravity)
    return {
        "status": Status(int(result.status[0])).label,
        "reason": result.reason[0],
        "distance": float(values["distance"][0]),
        "efficiency": float(values["efficiency"][0]),
        "movability": float(values["movability"][0]),
        "torque_integral": float(result.torque_integral[0]),
        "abs_work": float(result.abs_work[0]),
        "cost_of_transport": float(cot[0]) if np.isfinite(cot[0]) else None,
        "n_steps": len(result.step_lengths[0]),
        "step_lengths": result.step_lengths[0].tolist(),
        "n_touchdowns": len(result.touchdowns[0]),
        "sim_time": float(result.end_time[0]),
    }


def replay(folder: str | Path, trace: bool = False) -> dict[str, Any]:
    """Re-simulate an exported robot from robot.xml and controller.json alone."""
    robot = from_export(folder)
    result = robot.rollout(trace=trace)
    out = _quantities(result, robot.sim)
    # the run's rows hold the objectives combined over its perturbed episodes, where it had any;
    # an export of such a run states its own episode's beside them (export())
    expected = robot.doc.get("expected") or {}
    episode = expected.get("episode")
    if episode:
        expected = {**expected, "distance": episode["distance"]}
    nominal = robot.config.robustness.plan == "nominal" or bool(episode)
    differ = differences(expected, out, distance=nominal)
    if differ:
        out["differs_from_expected"] = differ
    if trace:
        out["trace"] = result.trace
    return out


def differences(expected: dict[str, Any] | None, got: dict[str, Any], distance: bool = True) -> list[str]:
    """What a replay gives otherwise than the export's `expected` figures (the run's own episode),
    as "name: expected -> got": empty where it is the same episode (distance: compared too)."""
    if not expected:
        return []
    out = []
    for name in ("status", "n_steps", "sim_time", *(("distance",) if distance else ())):
        want, have = expected.get(name), got.get(name)
        if want is None or have is None:
            continue
        if name in ("distance", "sim_time"):
            same = abs(float(want) - float(have)) <= 1e-9 * max(1.0, abs(float(want)))
        else:
            same = want == have
        if not same:
            out.append(f"{name}: {want} -> {have}")
    return out
