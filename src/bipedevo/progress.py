"""Progress of a run: a live rich display on a terminal, one plain line per generation elsewhere."""

from __future__ import annotations

import sys
import threading
from typing import Any, Self, TextIO

from rich.console import Console
from rich.live import Live
from rich.table import Table

from bipedevo.evolution.two_phase import GenerationReport


def _fmt(value: Any, digits: int = 3) -> str:
    return "-" if value is None else f"{value:.{digits}f}"


def _eta(report: GenerationReport, seconds_per_generation: float) -> str:
    return _clock(report.remaining_generations * seconds_per_generation)


class _Display:
    """A live rich table on a terminal, plain lines elsewhere. mode: 'auto' (live on a terminal),
    'live', 'plain' or 'quiet'."""

    def __init__(self, mode: str, stream: TextIO | None, every: int):
        self.stream = stream or sys.stderr
        if mode == "auto":
            mode = "live" if self.stream.isatty() else "plain"
        self.mode, self.every = mode, max(1, every)
        self.live: Live | None = None

    def first(self) -> Table:
        """What the live display shows before the first generation."""
        return Table()

    def __enter__(self) -> Self:
        if self.mode == "live":
            self.live = Live(self.first(), console=Console(file=self.stream), refresh_per_second=4)
            self.live.__enter__()
        return self

    def __exit__(self, *exc: object) -> None:
        if self.live is not None:
            self.live.__exit__(None, None, None)
            self.live = None


class Progress(_Display):
    """A run's progress, called once per generation."""

    def __init__(self, mode: str = "auto", stream: TextIO | None = None, every: int = 1):
        super().__init__(mode, stream, every)
        self.recent: list[float] = []

    def line(self, r: GenerationReport, per_gen: float) -> str:
        s = r.stats
        head = f"phase {r.phase} gen {r.generation + 1}/{r.generations}"
        if r.phase == 1:
            body = f"distance best {_fmt(s['best_distance'])} mean {_fmt(s['mean_distance'])}"
        else:
            body = (
                f"efficiency best {_fmt(s['best_efficiency'])} mean {_fmt(s['mean_efficiency'])} | "
                f"movability best {_fmt(s['best_movability'])} | front {s['front_size']} "
                f"| hv {_fmt(s['hypervolume'], 4)}"
            )
        rate = r.extra.get("new", 0) / r.wall_seconds if r.wall_seconds > 0 else 0.0
        return (
            f"{head} | {body} | failed {s['failed']} | {rate:.0f} eval/s | "
            f"elapsed {r.elapsed:.0f}s | eta {_eta(r, per_gen)}"
        )

    def __call__(self, r: GenerationReport) -> None:
        if self.mode == "quiet":
            return
        self.recent = ([*self.recent, r.wall_seconds])[-20:]
        per_gen = sum(self.recent) / len(self.recent)
        if self.mode == "plain":
            last = r.generation + 1 == r.generations
            if r.generation % self.every == 0 or last:
                print(self.line(r, per_gen), file=self.stream, flush=True)
            return
        table = Table(title="bipedevo", show_header=False)
        s = r.stats
        rows = [
            ("phase", f"{r.phase} ({'distance' if r.phase == 1 else 'efficiency x movability'})"),
            ("generation", f"{r.generation + 1} / {r.generations}"),
            ("best / mean distance", f"{_fmt(s['best_distance'])} / {_fmt(s['mean_distance'])} m"),
        ]
        if r.phase == 2:
            rows += [
                (
                    "best / mean f_efficiency",
                    f"{_fmt(s['best_efficiency'])} / {_fmt(s['mean_efficiency'])}",
                ),
                (
                    "best / mean f_movability",
                    f"{_fmt(s['best_movability'])} / {_fmt(s['mean_movability'])}",
                ),
                ("front size, hypervolume", f"{s['front_size']}, {_fmt(s['hypervolume'], 4)}"),
            ]
        rate = r.extra.get("new", 0) / r.wall_seconds if r.wall_seconds > 0 else 0.0
        rows += [
            ("failed simulations", str(s["failed"])),
            ("evaluations", f"{r.evaluations} ({rate:.0f}/s)"),
            ("elapsed / eta", f"{r.elapsed:.0f} s / {_eta(r, per_gen)}"),
        ]
        for k, v in rows:
            table.add_row(k, v)
        assert self.live is not None
        self.live.update(table)


class SweepBoard(_Display):
    """A sweep's progress: one row per seed (phase, generation, best, rate, eta) and the sweep's
    own, as a live table on a terminal or a plain line per seed every `every` generations."""

    def __init__(self, seeds: list[int], mode: str = "auto", every: int = 10, stream: TextIO | None = None):
        self.seeds = seeds
        self.rows: dict[int, dict[str, Any]] = {}
        self.recent: dict[int, list[float]] = {s: [] for s in seeds}
        self.lock = threading.Lock()
        super().__init__(mode, stream, every)

    def first(self) -> Table:
        return self.table()

    def seat(self, seed: int) -> Progress:
        return _SeedProgress(self, seed)

    def update(self, seed: int, r: GenerationReport) -> None:
        if self.mode == "quiet":
            return
        with self.lock:
            recent = self.recent[seed] = [*self.recent[seed], r.wall_seconds][-20:]
            eta = r.remaining_generations * sum(recent) / len(recent)
            best = r.stats.get("best_distance") if r.phase == 1 else r.stats.get("best_movability")
            rate = r.extra.get("new", 0) / r.wall_seconds if r.wall_seconds > 0 else 0.0
            self.rows[seed] = {
                "phase": r.phase, "generation": r.generation + 1, "generations": r.generations,
                "best": best, "what": "distance" if r.phase == 1 else "f_movability",
                "rate": rate, "eta": eta, "done": r.phase == 2 and r.remaining_generations == 0,
            }  # fmt: skip
            if self.live is not None:
                self.live.update(self.table())
            elif r.generation % self.every == 0 or r.generation + 1 == r.generations:
                print(
                    f"seed {seed}: phase {r.phase} generation {r.generation + 1}/{r.generations}, "
                    f"best {self.rows[seed]['what']} {_fmt(best)}, {rate:.0f} eval/s, eta {_clock(eta)}",
                    file=self.stream,
                    flush=True,
                )

    def table(self) -> Table:
        table = Table(title=f"bipedevo sweep: {len(self.seeds)} seeds")
        for column in ("seed", "phase", "generation", "best", "eval/s", "eta"):
            table.add_column(column)
        for seed in self.seeds:
            row = self.rows.get(seed)
            if row is None:
                table.add_row(str(seed), "-", "-", "-", "-", "-")
                continue
            table.add_row(
                str(seed),
                str(row["phase"]),
                f"{row['generation']} / {row['generations']}",
                f"{row['what']} {_fmt(row['best'])}",
                f"{row['rate']:.0f}",
                "done" if row["done"] else _clock(row["eta"]),
            )
        done = sum(1 for r in self.rows.values() if r["done"])
        eta = max((r["eta"] for r in self.rows.values()), default=0.0)
        table.caption = f"{done} of {len(self.seeds)} seeds finished; the sweep's eta {_clock(eta)}"
        return table


class _SeedProgress(Progress):
    """One seed's progress, reported to its sweep's board."""

    def __init__(self, board: SweepBoard, seed: int):
        super().__init__("quiet")
        self.board, self.seed = board, seed

    def __call__(self, r: GenerationReport) -> None:
        self.board.update(self.seed, r)


def _clock(seconds: float) -> str:
    s = int(seconds)
    return f"{s // 3600:d}:{s // 60 % 60:02d}:{s % 60:02d}"
