"""From chromosomes to robots: the whole layout of a config, and decoding into what a rollout needs.

The chromosome holds, in order (paper Sec. II-C): the body (the shank's length;
the thigh is the rest of the fixed leg), the initial state (root pitch, joint
angles, forward speed, pitch rate, joint rates), then the controller's
parameters (and, for the oscillator, its neurons' initial states). Model C's
body adds the hip width and the foot's length, and it has no initial-state
genes: it starts standing still on both plates (docs/bodies.md).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from bipedevo.config import Config, ConfigError
from bipedevo.controllers import Controller, make_controller
from bipedevo.genome import GenomeField, GenomeLayout, from_hex
from bipedevo.simulation.morphology import Morphology
from bipedevo.simulation.results import InitialState


@dataclass
class Phenotypes:
    """A batch of decoded robots: everything a rollout and a record need."""

    morphologies: list[Morphology]
    initial: InitialState
    params: Any
    controller_state: np.ndarray
    genes: dict[str, np.ndarray]


def _initial_angle_range(joint: str) -> tuple[float, float]:
    # half of each joint's range: a start near the middle of a joint's travel
    if "knee" in joint:
        return 0.0, math.pi / 4
    return -math.pi / 4, math.pi / 4


class Blueprint:
    """The genome layout of a config and the decoder from bits to phenotypes."""

    def __init__(self, config: Config):
        self.config = config
        body, g = config.body, config.genome
        self.prototype = Morphology.from_config(body, body.dimensions.leg_length * 0.5)
        try:
            self.controller: Controller[Any] = make_controller(config.controller, self.prototype)
        except ValueError as exc:
            raise ConfigError(
                f"controller.kind = {config.controller.kind!r} with body.model = {body.model!r}: {exc}"
            ) from exc
        joints = self.prototype.actuated_joints
        leg = body.dimensions.leg_length
        d = body.dimensions
        self.spatial = self.prototype.spatial
        body_fields = [
            GenomeField(
                "shank_length",
                g.shank_bits,
                d.shank[0] * leg,
                d.shank[1] * leg,
                (),
                "lower-limb length, m (thigh = leg - shank)",
            ),
        ]
        if self.spatial:  # model C's lateral genes; it starts standing still on both plates
            body_fields += [
                GenomeField("hip_width", g.shank_bits, *d.hip_width, (), "distance between the hips, m"),
                GenomeField("foot_length", g.shank_bits, *d.foot_length, (), "foot plate's length, m"),
            ]
            self.layout = GenomeLayout([*body_fields, *self.controller.genome_fields()], g.encoding)
            self.joints = joints
            return
        fields = [
            *body_fields,
            GenomeField(
                "init_root_pitch",
                g.state_bits,
                -g.ranges.pitch,
                g.ranges.pitch,
                (),
                "pitch of the root link at t = 0, rad",
            ),
            *(
                GenomeField(
                    f"init_angle_{j}",
                    g.state_bits,
                    *_initial_angle_range(j),
                    (),
                    f"{j} angle at t = 0, rad",
                )
                for j in joints
            ),
            GenomeField(
                "init_forward_speed",
                g.state_bits,
                *g.ranges.forward_speed,
                (),
                "forward speed of the root at t = 0, m/s",
            ),
            GenomeField(
                "init_pitch_rate",
                g.state_bits,
                -g.ranges.pitch_rate,
                g.ranges.pitch_rate,
                (),
                "pitch rate of the root at t = 0, rad/s",
            ),
            *(
                GenomeField(
                    f"init_rate_{j}",
                    g.state_bits,
                    -g.ranges.joint_rate,
                    g.ranges.joint_rate,
                    (),
                    f"{j} rate at t = 0, rad/s",
                )
                for j in joints
            ),
            *self.controller.genome_fields(),
        ]
        self.layout = GenomeLayout(fields, g.encoding)
        self.joints = joints

    def chromosomes(self, rows: Iterable[Mapping[str, Any]]) -> np.ndarray:
        """The bits of a run's individuals rows or summary.json members (their "genome" hex), a
        chromosome per row, in order."""
        return np.stack([from_hex(str(r["genome"]), self.layout.total_bits) for r in rows])

    def decode(self, bits: np.ndarray) -> Phenotypes:
        genes = self.layout.decode(bits)
        body = self.config.body
        if self.spatial:
            morphs = [
                Morphology.from_config(body, s, w, f)
                for s, w, f in zip(
                    genes["shank_length"], genes["hip_width"], genes["foot_length"], strict=True
                )
            ]
            initial = InitialState.standing(len(morphs), len(self.joints))
            limits = np.array([m.torque_limit for m in morphs])
            params = self.controller.params(genes, limits)
            return Phenotypes(morphs, initial, params, self.controller.init_state(params, genes), genes)
        morphs = [Morphology.from_config(body, s) for s in genes["shank_length"]]
        initial = InitialState(
            root_pitch=genes["init_root_pitch"],
            joint_angles=np.stack([genes[f"init_angle_{j}"] for j in self.joints], axis=1),
            forward_speed=genes["init_forward_speed"],
            pitch_rate=genes["init_pitch_rate"],
            joint_rates=np.stack([genes[f"init_rate_{j}"] for j in self.joints], axis=1),
        )
        limits = np.array([m.torque_limit for m in morphs])
        params = self.controller.params(genes, limits)
        return Phenotypes(morphs, initial, params, self.controller.init_state(params, genes), genes)
