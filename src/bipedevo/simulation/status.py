"""How an episode ended. A failure is a status with a reason, never a magic number."""

from __future__ import annotations

from enum import IntEnum


class Status(IntEnum):
    RUNNING = 0
    TIME_LIMIT = 1  # ran the whole episode: the only clean ending
    AIRBORNE = 2  # both feet off the floor (paper Sec. II-C)
    FELL = 3  # a part other than a foot touched the floor (paper Sec. II-C)
    UNSTABLE = 4  # numerical failure: MuJoCo warning, non-finite state, error, runaway speed

    @property
    def label(self) -> str:
        return self.name.lower()

    @property
    def ending(self) -> str:
        """How the episode ended, in words to put before its time: 'fell at' (0.70 s)."""
        return _ENDINGS.get(self, f"{self.label} at")

    @property
    def failed(self) -> bool:
        """A numerical failure: its objectives are not measurements of a gait."""
        return self is Status.UNSTABLE


FELL_REASON = "a part other than a foot touched the floor"
# model C's fall before it reaches the floor (docs/bodies.md)
TILT_REASON = "the upper body leaned more than 45 degrees from upright"

_ENDINGS = {Status.TIME_LIMIT: "ran the whole", Status.FELL: "fell at", Status.AIRBORNE: "left the floor at"}
