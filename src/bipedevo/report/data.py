"""What a report reads from a run directory, loaded once."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from bipedevo import genome
from bipedevo.config import Config
from bipedevo.evaluation.evaluators import simulate
from bipedevo.evaluation.phenotype import Blueprint
from bipedevo.simulation.morphology import FOOT_GEOMS, Morphology, compile_model
from bipedevo.simulation.readout import actuated_joint_ids
from bipedevo.simulation.results import RolloutResult
from bipedevo.store import RunStore


@dataclass
class Robot:
    """One robot of the run, re-simulated with its full trace."""

    label: str
    row: dict[str, Any]
    morphology: Morphology
    result: RolloutResult
    points: np.ndarray  # (steps, k, 2): x, z of the stick figure's points per control step
    point_names: list[str]
    # each actuated joint's column of the trace's qpos (joint_columns): after the base's entries
    # (3 planar, model C's 7 free), and apart where backlash adds a play joint
    joint_columns: tuple[int, ...]
    result_dt: float = 0.005  # control period: one stick-figure frame per control step


@dataclass
class RunData:
    directory: Path
    config: Config
    summary: dict[str, Any] | None
    generations: list[dict[str, Any]]
    individuals: dict[str, np.ndarray]  # columns of every evaluated individual
    final_phase2: list[dict[str, Any]]  # the last phase-2 population, with rank
    phase2_history: dict[int, np.ndarray]  # generation -> (pop, 2) objectives, a few generations
    robot: Robot | None

    @property
    def has_phase2(self) -> bool:
        return bool(self.final_phase2)


def stick_points(morph: Morphology, config: Config, qpos: np.ndarray) -> tuple[np.ndarray, list[str]]:
    """(steps, k, 2) x-z positions of feet, knees, hip (and head) for each qpos row: model C's
    seen from the side, as the planar models are."""
    model = compile_model(morph, config.sim)
    data = mujoco.MjData(model)
    names = ["left_foot", "left_knee", "hip", "right_knee", "right_foot"]
    if morph.model != "A":
        names.append("head")
    out = np.zeros((len(qpos), len(names), 2))
    left_foot, right_foot = (model.geom(g).id for g in FOOT_GEOMS)
    # the knee is where the shank's body begins (model C names its bodies by their joints)
    shank = "knee" if morph.spatial else "shank"
    left_knee, right_knee = model.body(f"left_{shank}").id, model.body(f"right_{shank}").id
    for k, q in enumerate(qpos):
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        pts = [
            data.geom_xpos[left_foot],
            data.xpos[left_knee],
            data.xpos[1],
            data.xpos[right_knee],
            data.geom_xpos[right_foot],
        ]
        if morph.model != "A":
            pts.append(data.site("head").xpos)
        out[k] = np.array(pts)[:, [0, 2]]
    return out, names


def _rows(store: RunStore, sql: str, params: tuple[Any, ...] = ()) -> list[dict[str, Any]]:
    return [{k: r[k] for k in r.keys()} for r in store.query(sql, params)]  # noqa: SIM118


def load(directory: str | Path, individual: str | None = None) -> RunData:
    """The run's data; the robot shown is the preferred solution, or individual 'PHASE:GEN:IDX'."""
    store = RunStore(directory, readonly=True)
    config = store.load_config()
    summary = store.read_summary()
    generations = _rows(store, "SELECT * FROM generations ORDER BY phase, generation")
    cols = ("phase", "generation", "shank_length", "distance", "efficiency", "movability", "n_steps")
    raw = store.query(f"SELECT {', '.join(cols)} FROM individuals")
    individuals = {c: np.array([r[c] for r in raw], float) for c in cols}
    last2 = max((g["generation"] for g in generations if g["phase"] == 2), default=None)
    final_phase2: list[dict[str, Any]] = []
    history: dict[int, np.ndarray] = {}
    join = (
        "SELECT d.*, p.slot, p.rank FROM population p JOIN individuals d ON d.phase = 2 "
        "AND d.generation = p.src_generation AND d.idx = p.src_idx WHERE p.phase = 2 AND p.generation = ?"
    )
    if last2 is not None:
        final_phase2 = _rows(store, join + " ORDER BY p.slot", (last2,))
        for g in sorted({0, last2 // 4, last2 // 2, (3 * last2) // 4} - {last2}):
            rows = _rows(store, join, (g,))
            history[g] = np.array([[r["efficiency"], r["movability"]] for r in rows])
    robot = _robot(store, config, summary, individual)
    store.close()
    return RunData(Path(directory), config, summary, generations, individuals, final_phase2, history, robot)


def _robot(
    store: RunStore, config: Config, summary: dict[str, Any] | None, individual: str | None = None
) -> Robot | None:
    """The preferred solution (or the named individual); in a run without phase 2 yet, the best
    robot of phase 1 so far."""
    label = "preferred solution"
    row = (summary or {}).get("preferred")
    if individual is not None:
        from bipedevo.interop.robot import find_individual

        row = find_individual(store, individual)
        row["step_lengths"] = json.loads(row["step_lengths"])
        label = f"robot {individual}"
    if row is None:
        label = "best robot of phase 1"
        best = _rows(
            store, "SELECT * FROM individuals WHERE phase = 1 ORDER BY distance DESC, generation, idx LIMIT 1"
        )
        if not best:
            return None
        row = best[0]
        row["step_lengths"] = json.loads(row["step_lengths"])
    bp = Blueprint(config)
    bits = genome.from_hex(row["genome"], bp.layout.total_bits)
    result = simulate(config, bits[None, :], threads=1, trace=True)
    morph = bp.decode(bits[None, :]).morphologies[0]
    assert result.trace is not None
    steps = round(float(result.end_time[0]) / config.sim.control_dt)
    points, names = stick_points(morph, config, result.trace.qpos[0, :steps])
    return Robot(
        label, row, morph, result, points, names, joint_columns(morph, config), config.sim.control_dt
    )


def joint_columns(morph: Morphology, config: Config) -> tuple[int, ...]:
    """Each actuated joint's column in a trace's qpos, in actuator order."""
    model = compile_model(morph, config.sim)
    return tuple(int(model.jnt_qposadr[j]) for j in actuated_joint_ids(model))
