"""One evolved robot, from a run directory or an export folder, ready to simulate, view or render.

Everything that takes a robot further (replay, the viewer, video, the Gymnasium
environment) loads it here, so that they all simulate exactly the robot the run
scored: the MJCF text the run compiled, the controller's parameters from
controller.json's content, the initial state and the episode rules.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from bipedevo import config as config_mod
from bipedevo import engine, genome
from bipedevo.config import Config, SimConfig
from bipedevo.controllers import Controller, make_controller
from bipedevo.evaluation.phenotype import Blueprint
from bipedevo.interop.schema import SCHEMA, ExportError, check_document, flat_simulation
from bipedevo.simulation import body
from bipedevo.simulation.morphology import Morphology, to_mjcf
from bipedevo.simulation.numpy_loop import EpisodeStepper
from bipedevo.simulation.readout import observation_names
from bipedevo.simulation.results import InitialState, RolloutResult
from bipedevo.store import RunStore, StoreError, individual_id

CONTROLLER_FILE, ROBOT_FILE = "controller.json", "robot.xml"
# walkers shipped with the package, so that a new user can watch one at once: `example`, the
# quick preset's seed-0 preferred robot of 0.1.0 (model A, the network; 23 steps, 2.04 m in 5 s,
# version 1's soft floor), and `example-b`, the quick-oscillator preset's seed-0 preferred robot
# (model B, the oscillator, today's preset; 38 steps, 5.35 m in 5 s)
EXAMPLE = "example"
EXAMPLE_DATA = Path(__file__).resolve().parents[1] / "examples_data"
EXAMPLE_WALKER = EXAMPLE_DATA / "quick-seed1-walker"
EXAMPLE_WALKER_B = EXAMPLE_DATA / "quick-oscillator-seed0-walker"
EXAMPLES = {EXAMPLE: EXAMPLE_WALKER, "example-b": EXAMPLE_WALKER_B}


def resolve_target(target: str | Path) -> Path:
    """target as a path; the words `example` and `example-b` name the shipped walkers unless
    such a folder exists."""
    path = Path(target)
    if str(target) in EXAMPLES and not path.exists():
        return EXAMPLES[str(target)]
    return path


def check_model(xml: str, morph: Morphology, sim: SimConfig, joints: Sequence[str]) -> None:
    """robot.xml against controller.json: it compiles, its actuators are the document's joints in
    their order, and its bodies, joints and geoms are those its body's MJCF has (a robot.xml
    edited or taken from another export would simulate another robot silently)."""
    try:
        model = mujoco.MjModel.from_xml_string(xml)
    except ValueError as exc:
        raise ExportError(f"robot.xml does not compile: {str(exc).splitlines()[0]}") from exc
    actuators = [model.actuator(i).name for i in range(model.nu)]
    if actuators != list(joints):
        raise ExportError(
            f"robot.xml's actuators {actuators} are not controller.json's joints {list(joints)}, in order"
        )
    want = mujoco.MjModel.from_xml_string(to_mjcf(morph, sim))
    for what, kind in (
        ("bodies", mujoco.mjtObj.mjOBJ_BODY),
        ("joints", mujoco.mjtObj.mjOBJ_JOINT),
        ("geoms", mujoco.mjtObj.mjOBJ_GEOM),
    ):
        names = _names(model, kind)
        expected = _names(want, kind)
        if names != expected:
            raise ExportError(
                f"robot.xml's {what} {names} are not those of controller.json's body {expected}"
            )


def _names(model: mujoco.MjModel, kind: mujoco.mjtObj) -> list[str]:
    count = {mujoco.mjtObj.mjOBJ_BODY: model.nbody, mujoco.mjtObj.mjOBJ_JOINT: model.njnt}.get(
        kind, model.ngeom
    )
    return [mujoco.mj_id2name(model, kind, i) or f"#{i}" for i in range(count)]


@dataclass
class EvolvedRobot:
    xml: str  # robot.xml: the MJCF the run simulated
    doc: dict[str, Any]  # controller.json's content
    config: Config
    sim: SimConfig
    morph: Morphology
    controller: Controller[Any]
    params: Any
    controller_state: np.ndarray  # (1, k) at t = 0
    initial: InitialState
    name: str  # where it came from, for titles
    _act: Any = field(default=None, repr=False, compare=False)  # the controller's step, made once

    @classmethod
    def from_document(cls, doc: dict[str, Any], xml: str, name: str) -> EvolvedRobot:
        cfg, sim = check_document(doc)
        morph = body.from_table(doc["body"])
        check_model(xml, morph, sim, doc.get("joints", list(morph.actuated_joints)))
        controller = make_controller(cfg.controller, morph)
        return cls(
            xml=xml,
            doc=doc,
            config=cfg,
            sim=sim,
            morph=morph,
            controller=controller,
            params=controller.from_json(doc["controller"]),
            controller_state=np.array([doc["controller_state"]], float),
            initial=InitialState.from_dicts([doc["initial_state"]]),
            name=name,
        )

    def model(self) -> mujoco.MjModel:
        return mujoco.MjModel.from_xml_string(self.xml)

    def act(self, obs: np.ndarray, state: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """One control step of the evolved controller, with the run's arithmetic (engine.python_act)."""
        if self._act is None:
            self._act = engine.python_act(self.controller, self.params, self.sim)
        return self._act(obs, state)

    def rollout(self, trace: bool = False, sim: SimConfig | None = None) -> RolloutResult:
        """The whole episode, as the run simulated it (sim: other episode rules, e.g. longer)."""
        sim = sim or self.sim
        return engine.rollout_models(
            [self.model()],
            self.initial,
            self.controller,
            self.params,
            self.controller_state,
            sim,
            1,
            trace,
            sim.terminate,
        )

    def stepper(self, sim: SimConfig | None = None) -> EpisodeStepper:
        sim = sim or self.sim
        return EpisodeStepper([self.model()], self.initial, sim, 1, False, sim.terminate)

    def initial_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """(qpos, qvel) at t = 0, with the lowest foot on the floor (the keyframe 'initial')."""
        out = self.stepper().out
        return out.qpos[0].copy(), out.qvel[0].copy()


def robot_xml(
    morph: Morphology, sim: SimConfig, qpos: np.ndarray | None = None, qvel: np.ndarray | None = None
) -> str:
    """robot.xml: the simulated MJCF, with a keyframe 'initial' of the evolved state if given.

    A keyframe changes nothing in the dynamics (MuJoCo uses it only when asked
    to reset to it), so the file still simulates exactly as the run did.
    """
    if qpos is None:
        return to_mjcf(morph, sim)
    spec = mujoco.MjSpec.from_string(to_mjcf(morph, sim))
    spec.add_key(name="initial", qpos=qpos.tolist(), qvel=(qvel if qvel is not None else 0 * qpos).tolist())
    return str(spec.to_xml())


def find_individual(store: RunStore, individual: str | None) -> dict[str, Any]:
    """The individuals row of 'PHASE:GENERATION:IDX', or of the preferred solution when None."""
    if individual is None:
        summary = store.read_summary()
        if summary is None:
            raise StoreError(
                f"{store.dir} has no summary.json yet (the run is not finished); "
                "name a robot with --robot PHASE:GENERATION:IDX"
            )
        chosen = summary.get("preferred") or summary.get("phase1_best")
        if chosen is None:
            raise StoreError(f"{store.dir}/summary.json names no preferred solution")
        key = (chosen["phase"], chosen["generation"], chosen["idx"])
    else:
        try:
            phase, gen, idx = (int(p) for p in individual.split(":"))
        except ValueError as exc:
            raise StoreError(f"robot id {individual!r} must be PHASE:GENERATION:IDX, e.g. 2:299:17") from exc
        key = (phase, gen, idx)
    row = store.individual(*key)
    if row is None:
        raise StoreError(f"no individual {key[0]}:{key[1]}:{key[2]} in {store.dir}/run.sqlite")
    return row


def controller_document(
    config: Config, bits: np.ndarray, row: dict[str, Any] | None = None
) -> dict[str, Any]:
    """controller.json's content for one chromosome."""
    bp = Blueprint(config)
    ph = bp.decode(bits[None, :])
    morph = ph.morphologies[0]
    doc: dict[str, Any] = {
        "schema": SCHEMA,
        "controller": bp.controller.to_json(ph.params, 0),
        "initial_state": ph.initial.to_dict(0),
        "controller_state": ph.controller_state[0].tolist(),
        "body": body.body_table(morph),
        "joints": list(morph.actuated_joints),
        "torque_limit": morph.torque_limit,
        "control_dt": config.sim.control_dt,
        "timestep": config.sim.timestep,
        "simulation": flat_simulation(config.sim),
        "observation": {
            "order": observation_names(morph.actuated_joints, morph.spatial),
            "units": (
                "angles in rad, rates in rad/s, speed in m/s, foot positions in m (forward of the hip); "
                "foot forces: the floor's normal force on each foot / (total mass x g)"
            ),
        },
        "genome": genome.to_hex(bits),
        "config": config_mod.to_dict(config),
    }
    if row is not None:
        doc["source"] = {k: row[k] for k in ("run", "phase", "generation", "idx")}
        doc["expected"] = {k: v for k, v in row.items() if k not in ("run", "genome")}
    return doc


def from_export(folder: str | Path) -> EvolvedRobot:
    folder = resolve_target(folder)
    try:
        doc = json.loads((folder / CONTROLLER_FILE).read_text("utf-8"))
        xml = (folder / ROBOT_FILE).read_text("utf-8")
        mujoco.MjModel.from_xml_string(xml)
    except (OSError, ValueError) as exc:
        raise StoreError(f"cannot load an exported robot from {folder}: {exc}") from exc
    try:
        return EvolvedRobot.from_document(doc, xml, folder.name)
    except ExportError as exc:
        raise ExportError(f"{folder / CONTROLLER_FILE}: {exc}") from exc


def from_run(run_dir: str | Path, individual: str | None = None) -> EvolvedRobot:
    """A run's preferred robot, or the individual 'PHASE:GENERATION:IDX'."""
    store = RunStore(run_dir, readonly=True)
    try:
        config = store.load_config()
        row = find_individual(store, individual)
    finally:
        store.close()
    bits = genome.from_hex(row["genome"], Blueprint(config).layout.total_bits)
    doc = controller_document(config, bits, row)
    xml = to_mjcf(body.from_table(doc["body"]), config.sim)
    name = f"{Path(run_dir).name} {individual_id(row)}"
    return EvolvedRobot.from_document(doc, xml, name)


def body_robot(config: Config) -> EvolvedRobot:
    """A robot of config's body that no run evolved, for learning from scratch (the Gymnasium
    environment): every gene at the middle of its range, so the body's shank (and model C's hip
    width and foot) are their ranges' middles, and the start is the middle of the initial state's
    ranges (model C: standing still). Its controller is the config's at those middle genes: a
    placeholder, not a walker."""
    layout = Blueprint(config).layout
    bits = layout.from_unit(np.full((1, layout.genes), 0.5))[0]
    doc = controller_document(config, bits)
    return EvolvedRobot.from_document(
        doc, to_mjcf(body.from_table(doc["body"]), config.sim), f"model {config.body.model}"
    )


def load_robot(target: str | Path, individual: str | None = None) -> EvolvedRobot:
    """A robot from a run directory (its preferred robot, or `individual`), an export folder, or
    `example` (the shipped walker)."""
    path = resolve_target(target)
    if (path / CONTROLLER_FILE).exists():
        if individual is not None:
            raise StoreError(f"{path} is an exported robot: --robot chooses a robot of a run directory")
        return from_export(path)
    if (path / RunStore.CONFIG).exists():
        return from_run(path, individual)
    raise StoreError(
        f"{path} is neither a run directory nor an exported robot (no config.toml, no controller.json)"
    )


__all__ = ["EvolvedRobot", "body_robot", "from_export", "from_run", "load_robot", "robot_xml"]
