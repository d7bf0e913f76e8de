"""Several runs' generations in one batch: the evaluator of a sweep (bipedevo sweep).

Each run of a sweep evolves in its own thread with its own store and random
streams; their evaluators are seats at one table. A seat's evaluate() waits
until every run still going has asked for its generation, then one call of the
shared evaluator simulates all of them together and each seat gets its own rows
back. A robot's rollout does not depend on the other robots of its batch
(simulation/numpy_loop.py), so every run is bit-identical to the same run made alone, while a
batch of several runs' robots keeps the threads busy and spreads the fixed
Python cost of each control step (studies/LOG.md, "Throughput").
"""

from __future__ import annotations

import threading

import numpy as np

from bipedevo.config import Config
from bipedevo.evaluation import plan
from bipedevo.evaluation.evaluators import Evaluation, Evaluator, assemble
from bipedevo.simulation.results import RolloutResult


class Lockstep:
    """The table: one shared evaluator, one seat per run."""

    def __init__(self, shared: Evaluator, configs: list[Config]):
        self.shared, self.configs = shared, configs
        self._cv = threading.Condition()
        self._live = set(range(len(configs)))
        self._asked: dict[int, tuple[np.ndarray, plan.Episodes]] = {}
        self._answers: dict[int, Evaluation] = {}
        self._failure: BaseException | None = None
        self.batches = 0  # calls of the shared evaluator
        self.robots = 0  # robots they simulated

    def seat(self, i: int) -> Seat:
        return Seat(self, i)

    def leave(self, i: int) -> None:
        """Run i has ended (finished or failed): the others no longer wait for it."""
        with self._cv:
            self._live.discard(i)
            self._maybe_evaluate()
            self._cv.notify_all()

    def ask(self, i: int, bits: np.ndarray, episodes: plan.Episodes) -> Evaluation:
        """Run i's generation bits, simulated under its config on `episodes`."""
        with self._cv:
            self._asked[i] = (bits, episodes)
            self._maybe_evaluate()
            while i not in self._answers and self._failure is None:
                self._cv.wait()
            if self._failure is not None and i not in self._answers:
                raise RuntimeError("another run of the sweep failed; this one stops") from self._failure
            return self._answers.pop(i)

    def _maybe_evaluate(self) -> None:
        """With the lock held: when every live run has asked, evaluate them all at once."""
        if not self._asked or not self._live <= set(self._asked):
            return
        order = sorted(self._asked)
        asked = [self._asked.pop(i) for i in order]
        parts, eps = [bits for bits, _ in asked], [ep for _, ep in asked]
        try:
            if any(ep.episodes > 0 for ep in eps):
                # each seed perturbs its episodes its own way: one batch per seat
                for i, bits, ep in zip(order, parts, eps, strict=True):
                    self._answers[i] = self.shared.evaluate(bits, self.configs[i], ep)
                    self.batches += 1
            else:
                # every seat's nominal episode: the seeds' configs differ in nothing it depends on
                ev = self.shared.evaluate(np.concatenate(parts), self.configs[order[0]], plan.NOMINAL)
                self.batches += 1
                start = 0
                for i, bits in zip(order, parts, strict=True):
                    own: RolloutResult = ev.result.take(start, start + len(bits))
                    values = {k: v[start : start + len(bits)] for k, v in ev.objectives.items()}
                    self._answers[i] = assemble(self.configs[i], bits, own, values)
                    start += len(bits)
        except BaseException as exc:  # every waiting run must hear of it
            self._failure = exc
            self._cv.notify_all()
            raise
        self.robots += sum(len(p) for p in parts)
        self._cv.notify_all()


class Seat:
    """One run's evaluator at the table."""

    def __init__(self, table: Lockstep, i: int):
        self.table, self.i = table, i

    def evaluate(
        self, bits: np.ndarray, config: Config | None = None, episodes: plan.Episodes | None = None
    ) -> Evaluation:
        own = self.table.configs[self.i]
        episodes = plan.final(own) if episodes is None else episodes
        if (config is not None and config != own) or plan.undrawn(episodes) not in plan.simulated_under(own):
            raise ValueError("a sweep's seat evaluates its own run's robots on its own episodes only")
        return self.table.ask(self.i, bits, episodes)

    def close(self) -> None:
        self.table.leave(self.i)
