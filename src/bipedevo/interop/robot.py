"""One evolved robot, from a run directory or an export folder, ready to simulate, view or render.

Everything that takes a robot further (replay, the viewer, video, the Gymnasium
environment) loads it here, so that they all simulate exactly the robot the run
scored: the MJCF text the run compiled, the controller's parameters from
controller.json's content, the initial state and the episode rules.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from bipedevo import config as config_mod
from bipedevo import genome
from bipedevo.config import Config, SimConfig
from bipedevo.controllers import Controller, make_controller
from bipedevo.interop.schema import ExportError, check_document
from bipedevo.morphology import Morphology, to_mjcf
from bipedevo.results import InitialState, RolloutResult
from bipedevo.sim import EpisodeStepper, rollout_models
from bipedevo.store import RunStore, StoreError

CONTROLLER_FILE, ROBOT_FILE = "controller.json", "robot.xml"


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

    @classmethod
    def from_document(cls, doc: dict[str, Any], xml: str, name: str) -> EvolvedRobot:
        cfg = check_document(doc)
        sim = config_mod.from_dict(SimConfig, doc["simulation"], "simulation")
        morph = Morphology(**doc["body"])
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
        return self.controller.act(self.params, obs, state, self.sim.control_dt)

    def rollout(self, trace: bool = False, sim: SimConfig | None = None) -> RolloutResult:
        """The whole episode, as the run simulated it (sim: other episode rules, e.g. longer)."""
        sim = sim or self.sim
        return rollout_models(
            [self.model()], self.initial, self.act, self.controller_state, sim, 1, trace, sim.terminate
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


def from_export(folder: str | Path) -> EvolvedRobot:
    folder = Path(folder)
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
    from bipedevo.interop.export import controller_document, find_individual
    from bipedevo.phenotype import Blueprint

    store = RunStore(run_dir, readonly=True)
    try:
        config = store.load_config()
        row = find_individual(store, individual)
    finally:
        store.close()
    bits = genome.from_hex(row["genome"], Blueprint(config).layout.total_bits)
    doc = controller_document(config, bits, row)
    xml = to_mjcf(Morphology(**doc["body"]), config.sim)
    name = f"{Path(run_dir).name} {row['phase']}:{row['generation']}:{row['idx']}"
    return EvolvedRobot.from_document(doc, xml, name)


def load_robot(target: str | Path, individual: str | None = None) -> EvolvedRobot:
    """A robot from a run directory (its preferred robot, or `individual`) or an export folder."""
    path = Path(target)
    if (path / CONTROLLER_FILE).exists():
        if individual is not None:
            raise StoreError(f"{path} is an exported robot: --robot chooses a robot of a run directory")
        return from_export(path)
    if (path / RunStore.CONFIG).exists():
        return from_run(path, individual)
    raise StoreError(
        f"{path} is neither a run directory nor an exported robot (no config.toml, no controller.json)"
    )


__all__ = ["EvolvedRobot", "from_export", "from_run", "load_robot", "robot_xml"]
