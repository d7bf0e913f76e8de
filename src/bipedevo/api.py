"""The Python API: what a notebook needs, over the same functions the CLI calls (docs/api.md).

cfg = bipedevo.load_config(preset="quick", overrides={"phase1.generations": 20})
run = bipedevo.run(cfg, "runs/q")           # or bipedevo.open_run("runs/q"), read-only
run.preferred.distance, run.front, run.generations()   # objects and DataFrames, not dicts
trace = run.preferred.replay()                          # the episode as arrays
scores = bipedevo.evaluate(cfg, bits)                   # the simulator for your own optimiser
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from bipedevo import config as config_mod
from bipedevo.config import Config, ConfigError
from bipedevo.store import RunStore, individual_id


def load_config(
    preset: str | None = None,
    path: str | Path | None = None,
    overrides: Mapping[str, Any] | None = None,
) -> Config:
    """A validated config: a preset, a TOML file laid over it, then overrides by dotted key
    ({"phase1.generations": 20, "body.model": "B"}), each checked as `--set` checks it."""
    nested: dict[str, Any] = {}
    for key, value in (overrides or {}).items():
        if not isinstance(key, str) or not key:
            raise ConfigError(f"override keys are dotted names such as 'phase1.generations', got {key!r}")
        part: dict[str, Any] = {key.split(".")[-1]: value}
        for name in reversed(key.split(".")[:-1]):
            part = {name: part}
        nested = config_mod.merge(nested, part)
    return config_mod.load(path, preset=preset, overrides=nested)


@dataclass(frozen=True)
class Robot:
    """One evaluated individual of a run: its body, objectives, steps and how its episode ended."""

    id: str  # "PHASE:GENERATION:IDX", the key of the individuals table
    phase: int
    generation: int
    idx: int
    shank_length: float
    thigh_length: float
    distance: float
    efficiency: float
    movability: float
    n_steps: int
    step_lengths: tuple[float, ...]
    sim_time: float
    status: str
    reason: str
    genome: str = field(repr=False)
    run_dir: Path = field(repr=False)

    @classmethod
    def from_row(cls, row: Mapping[str, Any], run_dir: Path) -> Robot:
        return cls(
            id=individual_id(row),
            phase=int(row["phase"]),
            generation=int(row["generation"]),
            idx=int(row["idx"]),
            shank_length=float(row["shank_length"]),
            thigh_length=float(row["thigh_length"]),
            distance=float(row["distance"]),
            efficiency=float(row["efficiency"]),
            movability=float(row["movability"]),
            n_steps=int(row["n_steps"]),
            step_lengths=tuple(json.loads(row["step_lengths"])),
            sim_time=float(row["sim_time"]),
            status=str(row["status"]),
            reason=str(row["reason"]),
            genome=str(row["genome"]),
            run_dir=run_dir,
        )

    def evolved(self) -> Any:
        """The robot ready to step, view or render (bipedevo.interop.robot.EvolvedRobot)."""
        from bipedevo.interop.robot import from_run

        return from_run(self.run_dir, self.id)

    def replay(self) -> Replay:
        """Re-simulate the episode; the trace as arrays (per control step)."""
        robot = self.evolved()
        result = robot.rollout(trace=True)
        trace = result.trace
        assert trace is not None
        trace = trace.first(round(float(result.end_time[0]) / robot.sim.control_dt))
        return Replay(
            time=trace.time,
            qpos=trace.qpos[0],
            torque=trace.torque[0],
            foot_contact=trace.foot_contact[0],
            foot_force=trace.foot_force[0],
            com_x=trace.com_x[0],
            joints=result.joints,
            distance=float(result.distance[0]),
            n_steps=len(result.step_lengths[0]),
            status=self.status,
        )

    def gait(self) -> dict[str, Any]:
        """The gait in numbers: steps, length, period, speed, duty factors, joint ranges, CoT
        (bipedevo.assess.gait_metrics, `bipedevo gait`)."""
        from bipedevo.assess.gait_metrics import of_robot

        return of_robot(self.evolved())

    def robustness(self, seed: int = 0) -> dict[str, Any]:
        """The episode under the perturbation suite (bipedevo.assess.robustness, `bipedevo robustness`)."""
        from bipedevo.assess.robustness import assess

        return assess(self.evolved(), seed=seed)

    def export(self, folder: str | Path) -> Path:
        from bipedevo.interop.export import export

        return export(self.run_dir, folder, individual=self.id)

    def report(self, folder: str | Path, video: bool = False) -> Path:
        """The run's report with this robot's gait, joint angles and animation."""
        from bipedevo.report import write_report

        return write_report(self.run_dir, individual=self.id, out=folder, video=video)


@dataclass(frozen=True)
class Replay:
    """An episode, per control step: qpos (steps, nq), torque (steps, joints), foot contacts and
    forces (steps, 2), the centre of mass's x (steps,)."""

    time: np.ndarray
    qpos: np.ndarray
    torque: np.ndarray
    foot_contact: np.ndarray
    foot_force: np.ndarray
    com_x: np.ndarray
    joints: tuple[str, ...]
    distance: float
    n_steps: int
    status: str


def _pandas() -> Any:
    try:
        import pandas
    except ImportError as exc:  # pragma: no cover - pandas is a dependency
        raise ImportError("Run.individuals() and Run.generations() need pandas: pip install pandas") from exc
    return pandas


class Run:
    """A run directory, read-only: config, summary, the preferred robot, the front, the history."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        self._store = RunStore(self.path, readonly=True)
        self.config: Config = self._store.load_config()
        self._store.db()  # fail now, with the one-line StoreError, if the history is unreadable
        self.summary: dict[str, Any] = self._store.read_summary() or {}

    def __repr__(self) -> str:
        state = "finished" if self.summary else "not finished"
        return f"Run({str(self.path)!r}, {self.config.body.model}/{self.config.controller.kind}, {state})"

    @property
    def finished(self) -> bool:
        return bool(self.summary)

    def _member(self, member: Mapping[str, Any] | None) -> Robot | None:
        if not member:
            return None
        return self.robot(individual_id(member))

    @property
    def preferred(self) -> Robot | None:
        """Phase 2's preferred solution (the front's best f_movability); None before the end."""
        return self._member(self.summary.get("preferred"))

    @property
    def phase1_best(self) -> Robot | None:
        return self._member(self.summary.get("phase1_best"))

    @property
    def front(self) -> list[Robot]:
        """The final Pareto front (distinct chromosomes); empty before the end."""
        return [r for r in (self._member(m) for m in self.summary.get("front", [])) if r is not None]

    def robot(self, robot_id: str) -> Robot:
        """The individual 'PHASE:GENERATION:IDX'."""
        from bipedevo.interop.robot import find_individual

        return Robot.from_row(find_individual(self._store, robot_id), self.path)

    def individuals(self, where: str = "", params: tuple[Any, ...] = ()) -> Any:
        """Every evaluated individual as a DataFrame (optionally an SQL `where` clause)."""
        sql = "SELECT * FROM individuals" + (f" WHERE {where}" if where else "")
        rows = self._store.query(sql, params)
        return _pandas().DataFrame([dict(r) for r in rows])

    def generations(self) -> Any:
        """One row per generation: best and mean objectives, front size, hypervolume, timing."""
        rows = self._store.query("SELECT * FROM generations ORDER BY phase, generation")
        return _pandas().DataFrame([dict(r) for r in rows])

    def report(self, folder: str | Path | None = None, video: bool = False) -> Path:
        from bipedevo.report import write_report

        return write_report(self.path, out=folder, video=video)

    def export(self, folder: str | Path, robot: str | None = None) -> Path:
        from bipedevo.interop.export import export

        return export(self.path, folder, individual=robot)

    def close(self) -> None:
        self._store.close()


def open_run(path: str | Path) -> Run:
    return Run(path)


def run(
    config: Config, out: str | Path, workers: int | None = None, progress: bool = False, force: bool = False
) -> Run:
    """Evolve config into the run directory out (both phases); the finished Run."""
    from bipedevo import runner
    from bipedevo.progress import Progress

    runner.run(config, out, force=force, progress=Progress("auto" if progress else "quiet"), workers=workers)
    return Run(out)


def resume(out: str | Path, workers: int | None = None, progress: bool = False) -> Run:
    from bipedevo import runner
    from bipedevo.progress import Progress

    runner.resume(out, progress=Progress("auto" if progress else "quiet"), workers=workers)
    return Run(out)


@dataclass(frozen=True)
class Evaluation:
    """Per chromosome (rows of the bits given): the paper's objectives and what the episode did."""

    distance: np.ndarray  # f_distance, eq. 4
    efficiency: np.ndarray  # f_efficiency, eq. 5
    movability: np.ndarray  # f_movability, eq. 6
    n_steps: np.ndarray
    sim_time: np.ndarray
    status: list[str]
    shank_length: np.ndarray

    # the objectives' names and senses, in the columns of `objectives`: all three are maximised
    NAMES: ClassVar[tuple[str, str, str]] = ("distance", "efficiency", "movability")
    SENSES: ClassVar[tuple[str, str, str]] = ("max", "max", "max")

    @property
    def objectives(self) -> np.ndarray:
        """(n, 3): f_distance, f_efficiency, f_movability (NAMES), each to be maximised (SENSES);
        a minimiser (pymoo) takes -objectives."""
        return np.stack([self.distance, self.efficiency, self.movability], axis=1)


def evaluate(
    config: Config,
    bits: np.ndarray | None = None,
    workers: int | None = None,
    *,
    genes: np.ndarray | None = None,
) -> Evaluation:
    """Simulate chromosomes exactly as a run would, for an optimiser of your own (ask, then tell
    these scores): `bits`, an (n, bits) 0/1 array, or `genes`, an (n, gene_count) array of reals
    in [0, 1] (each gene's place in its range; `bipedevo info` gives the layout)."""
    from bipedevo.evaluation.evaluators import LocalEvaluator
    from bipedevo.evaluation.phenotype import Blueprint
    from bipedevo.simulation.status import Status

    if (bits is None) == (genes is None):
        raise ValueError("evaluate takes bits or genes, one of the two")
    if genes is not None:
        bits = Blueprint(config).layout.from_unit(genes)
    ev = LocalEvaluator(config, workers).evaluate(np.atleast_2d(np.asarray(bits)))
    result = ev.result
    return Evaluation(
        distance=ev.objectives["distance"],
        efficiency=ev.objectives["efficiency"],
        movability=ev.objectives["movability"],
        n_steps=np.array([len(s) for s in result.step_lengths]),
        sim_time=result.end_time.copy(),
        status=[Status(int(s)).label for s in result.status],
        shank_length=ev.shank_length,
    )


def gene_count(config: Config) -> int:
    """Genes in one chromosome of this config: the columns `evaluate(genes=...)` takes."""
    from bipedevo.evaluation.phenotype import Blueprint

    return int(Blueprint(config).layout.genes)


def genome_length(config: Config) -> int:
    """Bits in one chromosome of this config."""
    from bipedevo.evaluation.phenotype import Blueprint

    return int(Blueprint(config).layout.total_bits)


__all__ = [
    "Evaluation",
    "Replay",
    "Robot",
    "Run",
    "evaluate",
    "gene_count",
    "genome_length",
    "load_config",
    "open_run",
    "resume",
    "run",
]
