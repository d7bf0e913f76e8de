"""What goes into a rollout (initial states) and what comes out (named per-robot quantities)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from bipedevo.simulation.status import Status


def row_sum(a: np.ndarray) -> np.ndarray:
    """Sum over the last (short) axis in a fixed order: each row's value is exact and
    independent of how many rows there are."""
    out = a[..., 0].copy()
    for j in range(1, a.shape[-1]):
        out += a[..., j]
    return out


@dataclass(frozen=True)
class InitialState:
    """Each robot's state at t = 0 (from the genome): angles in rad, rates in rad/s."""

    root_pitch: np.ndarray  # (n,)
    joint_angles: np.ndarray  # (n, joints)
    forward_speed: np.ndarray  # (n,) m/s
    pitch_rate: np.ndarray  # (n,)
    joint_rates: np.ndarray  # (n, joints)

    @classmethod
    def standing(cls, n: int, joints: int) -> InitialState:
        """Upright and at rest: knees straight, legs together."""
        return cls(np.zeros(n), np.zeros((n, joints)), np.zeros(n), np.zeros(n), np.zeros((n, joints)))

    def take(self, rows: np.ndarray | Sequence[int]) -> InitialState:
        rows = np.asarray(rows)
        return InitialState(
            self.root_pitch[rows],
            self.joint_angles[rows],
            self.forward_speed[rows],
            self.pitch_rate[rows],
            self.joint_rates[rows],
        )

    def to_dict(self, i: int) -> dict[str, Any]:
        return {
            "root_pitch": float(self.root_pitch[i]),
            "joint_angles": [float(v) for v in self.joint_angles[i]],
            "forward_speed": float(self.forward_speed[i]),
            "pitch_rate": float(self.pitch_rate[i]),
            "joint_rates": [float(v) for v in self.joint_rates[i]],
        }

    @classmethod
    def from_dicts(cls, rows: Sequence[dict[str, Any]]) -> InitialState:
        return cls(
            np.array([r["root_pitch"] for r in rows], float),
            np.array([r["joint_angles"] for r in rows], float),
            np.array([r["forward_speed"] for r in rows], float),
            np.array([r["pitch_rate"] for r in rows], float),
            np.array([r["joint_rates"] for r in rows], float),
        )


@dataclass
class Trace:
    """Per control step, for replay and figures: arrays are (robot, step, ...)."""

    time: np.ndarray  # (steps,) time at the end of each control step
    qpos: np.ndarray  # (n, steps, nq)
    torque: np.ndarray  # (n, steps, joints)
    foot_contact: np.ndarray  # (n, steps, 2) bool
    foot_force: np.ndarray  # (n, steps, 2) in body weights
    com_x: np.ndarray  # (n, steps)

    def first(self, steps: int) -> Trace:
        """The first `steps` control steps (an episode that ended early leaves zeros after)."""
        return Trace(
            time=self.time[:steps],
            qpos=self.qpos[:, :steps],
            torque=self.torque[:, :steps],
            foot_contact=self.foot_contact[:, :steps],
            foot_force=self.foot_force[:, :steps],
            com_x=self.com_x[:, :steps],
        )


@dataclass
class RolloutResult:
    """Named per-robot quantities; objectives are computed from these by name."""

    status: np.ndarray  # (n,) Status codes
    reason: list[str]
    end_time: np.ndarray  # simulated seconds until the episode ended
    com_start: np.ndarray  # (n,) forward position of the centre of mass at t = 0
    com_end: np.ndarray  # (n,) ... when the episode ended
    torque_integral: np.ndarray  # (n,) integral of sum_i |tau_i| dt, N·m·s (eq. 5)
    joint_torque_integral: np.ndarray  # (n, joints): its per-joint terms
    abs_work: np.ndarray  # (n,) integral of sum_i |tau_i * omega_i| dt, J
    mass: np.ndarray  # (n,) kg
    touchdowns: list[np.ndarray]  # per robot (k, 3): time, foot (0 left, 1 right), x
    step_lengths: list[np.ndarray]  # per robot: lengths of the alternating steps, m (eq. 6)
    final_qpos: np.ndarray | None = None  # (n, nq) state at the end, for checks and replay
    trace: Trace | None = None
    joints: tuple[str, ...] = field(default=())
    # (n,) a 3-D body's sideways drift of the centre of mass, m; None for the planar bodies
    lateral: np.ndarray | None = None

    @property
    def distance(self) -> np.ndarray:
        """l_g of eq. 4: how far the centre of mass moved along the floor, m. A 3-D body's is its
        forward displacement (+x) less its sideways drift, and never below 0 (docs/paper.md)."""
        if self.lateral is None:
            return np.abs(self.com_end - self.com_start)
        return np.maximum((self.com_end - self.com_start) - np.abs(self.lateral), 0.0)

    def row(self, i: int) -> dict[str, Any]:
        """Robot i's quantities as plain values (JSON-ready)."""
        return {
            "status": Status(int(self.status[i])).label,
            "reason": self.reason[i],
            "end_time": float(self.end_time[i]),
            "distance": float(self.distance[i]),
            "com_start": float(self.com_start[i]),
            "com_end": float(self.com_end[i]),
            "torque_integral": float(self.torque_integral[i]),
            "joint_torque_integral": [float(v) for v in self.joint_torque_integral[i]],
            "abs_work": float(self.abs_work[i]),
            "mass": float(self.mass[i]),
            "touchdowns": self.touchdowns[i].tolist(),
            "step_lengths": self.step_lengths[i].tolist(),
            **({} if self.lateral is None else {"lateral": float(self.lateral[i])}),
        }

    def take(self, start: int, stop: int) -> RolloutResult:
        """Robots start..stop-1 of this result (traces are not cut)."""
        cut = slice(start, stop)
        return RolloutResult(
            status=self.status[cut],
            reason=self.reason[cut],
            end_time=self.end_time[cut],
            com_start=self.com_start[cut],
            com_end=self.com_end[cut],
            torque_integral=self.torque_integral[cut],
            joint_torque_integral=self.joint_torque_integral[cut],
            abs_work=self.abs_work[cut],
            mass=self.mass[cut],
            touchdowns=self.touchdowns[cut],
            step_lengths=self.step_lengths[cut],
            final_qpos=None if self.final_qpos is None else self.final_qpos[cut],
            trace=None,
            joints=self.joints,
            lateral=None if self.lateral is None else self.lateral[cut],
        )

    @staticmethod
    def concatenate(parts: Sequence[RolloutResult]) -> RolloutResult:
        """Results of several batches as one, in order (traces are not joined)."""
        return RolloutResult(
            status=np.concatenate([p.status for p in parts]),
            reason=[r for p in parts for r in p.reason],
            end_time=np.concatenate([p.end_time for p in parts]),
            com_start=np.concatenate([p.com_start for p in parts]),
            com_end=np.concatenate([p.com_end for p in parts]),
            torque_integral=np.concatenate([p.torque_integral for p in parts]),
            joint_torque_integral=np.concatenate([p.joint_torque_integral for p in parts]),
            abs_work=np.concatenate([p.abs_work for p in parts]),
            mass=np.concatenate([p.mass for p in parts]),
            touchdowns=[t for p in parts for t in p.touchdowns],
            step_lengths=[s for p in parts for s in p.step_lengths],
            final_qpos=None
            if any(p.final_qpos is None for p in parts)
            else np.concatenate([p.final_qpos for p in parts if p.final_qpos is not None]),
            trace=None,
            joints=parts[0].joints,
            lateral=None
            if any(p.lateral is None for p in parts)
            else np.concatenate([p.lateral for p in parts if p.lateral is not None]),
        )
