"""The run directory: resolved config, SQLite history, atomic checkpoint, summary.

    DIR/config.toml     the resolved config (every default written out)
    DIR/run.sqlite      tables individuals, population, generations, meta (docs/run-store.md)
    DIR/checkpoint.npz  the evolution state after the last complete generation
    DIR/summary.json    the preferred solution and the final front, at the end
    DIR/timing.json     wall-clock figures (kept out of the deterministic files)

Order of writes per generation: the generation's rows in one transaction, then
the checkpoint (written to a temporary file, fsynced, renamed). A kill between
the two leaves rows newer than the checkpoint; resume deletes exactly those.
"""

from __future__ import annotations

import hashlib
import importlib.metadata
import io
import json
import os
import sqlite3
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from bipedevo import config as config_mod
from bipedevo import provenance
from bipedevo.config import Config, versions
from bipedevo.store.errors import StoreError

# a sweep directory's own file (bipedevo/sweep.py): no run is made beside it
SWEEP_FILE = "sweep.json"
SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS individuals (
    run TEXT NOT NULL, phase INTEGER NOT NULL, generation INTEGER NOT NULL, idx INTEGER NOT NULL,
    genome TEXT NOT NULL, shank_length REAL NOT NULL, thigh_length REAL NOT NULL,
    distance REAL NOT NULL, efficiency REAL NOT NULL, movability REAL NOT NULL,
    torque_integral REAL NOT NULL, abs_work REAL NOT NULL, cost_of_transport REAL,
    n_steps INTEGER NOT NULL, step_lengths TEXT NOT NULL, n_touchdowns INTEGER NOT NULL,
    sim_time REAL NOT NULL, status TEXT NOT NULL, reason TEXT NOT NULL,
    PRIMARY KEY (run, phase, generation, idx)
);
CREATE TABLE IF NOT EXISTS population (
    run TEXT NOT NULL, phase INTEGER NOT NULL, generation INTEGER NOT NULL, slot INTEGER NOT NULL,
    src_generation INTEGER NOT NULL, src_idx INTEGER NOT NULL, rank INTEGER,
    PRIMARY KEY (run, phase, generation, slot)
);
CREATE TABLE IF NOT EXISTS generations (
    run TEXT NOT NULL, phase INTEGER NOT NULL, generation INTEGER NOT NULL,
    best_distance REAL, mean_distance REAL, best_efficiency REAL, mean_efficiency REAL,
    best_movability REAL, mean_movability REAL, front_size INTEGER, hypervolume REAL,
    evaluations INTEGER NOT NULL, failed INTEGER NOT NULL,
    wall_seconds REAL, evals_per_second REAL,
    PRIMARY KEY (run, phase, generation)
);
"""
# columns that hold wall-clock figures: everything else is a pure function of config and seed
WALL_CLOCK_COLUMNS = {"generations": ("wall_seconds", "evals_per_second")}
INDIVIDUAL_COLUMNS = (
    "run",
    "phase",
    "generation",
    "idx",
    "genome",
    "shank_length",
    "thigh_length",
    "distance",
    "efficiency",
    "movability",
    "torque_integral",
    "abs_work",
    "cost_of_transport",
    "n_steps",
    "step_lengths",
    "n_touchdowns",
    "sim_time",
    "status",
    "reason",
)
GENERATION_COLUMNS = (
    "run",
    "phase",
    "generation",
    "best_distance",
    "mean_distance",
    "best_efficiency",
    "mean_efficiency",
    "best_movability",
    "mean_movability",
    "front_size",
    "hypervolume",
    "evaluations",
    "failed",
    "wall_seconds",
    "evals_per_second",
)


def individual_id(row: Mapping[str, Any]) -> str:
    """The name 'PHASE:GENERATION:IDX' of an individuals row (or a summary.json member), the one
    every command's --robot / --individual takes (interop/robot.py's find_individual reads it)."""
    return f"{row['phase']}:{row['generation']}:{row['idx']}"


def run_id(config: Config) -> str:
    """A name for the run derived from what decides its results (config/versions.py), so reruns
    match row for row and a run made by an older version keeps its name."""
    return versions.run_id(config_mod.to_dict(config))


def engine_versions() -> dict[str, str]:
    """The versions of what computes a run's numbers: MuJoCo (the physics), NumPy (the random
    streams, the NumPy loop) and Numba (the compiled loop). Recorded when a run starts."""
    return {name: importlib.metadata.version(name) for name in ("mujoco", "numpy", "numba")}


def atomic_write(path: Path, data: bytes) -> None:
    """Write a whole file or nothing: a full disk or a read-only directory leaves the old file."""
    tmp = path.with_name(f".{path.name}.tmp")
    try:
        with open(tmp, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise StoreError(f"cannot write {path}: {exc.strerror or exc}") from exc
    try:  # make the rename itself durable
        fd = os.open(path.parent, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
    except OSError:
        pass


class RunStore:
    CONFIG, DB, CHECKPOINT, SUMMARY, TIMING = (
        "config.toml",
        "run.sqlite",
        "checkpoint.npz",
        "summary.json",
        "timing.json",
    )

    def __init__(self, directory: str | Path, readonly: bool = False):
        """readonly: for readers (report, export, summary), which never write into a run."""
        self.dir = Path(directory)
        self.readonly = readonly
        self._db: sqlite3.Connection | None = None
        self._history = ""  # the digest chain of the generations written (integrity.py)

    # -- creation and opening -------------------------------------------------
    def exists(self) -> bool:
        return any((self.dir / name).exists() for name in (self.CONFIG, self.DB, self.CHECKPOINT))

    def create(self, config: Config, force: bool = False, lineage: dict[str, Any] | None = None) -> None:
        """Start a new run here; refuse a directory holding one unless force, and a sweep's."""
        if (self.dir / SWEEP_FILE).exists():
            raise StoreError(
                f"{self.dir} holds a sweep ({SWEEP_FILE}): a run needs a directory of its own; "
                f"`bipedevo resume {self.dir}` continues the sweep"
            )
        if self.exists():
            if not force:
                raise StoreError(
                    f"{self.dir} already holds a run; use `bipedevo resume {self.dir}` to continue it, "
                    f"or --force to start over (this deletes its files)"
                )
            for name in (
                self.CONFIG,
                self.DB,
                self.CHECKPOINT,
                self.SUMMARY,
                self.TIMING,
                self.DB + "-journal",
                self.DB + "-wal",
            ):
                (self.dir / name).unlink(missing_ok=True)
        try:
            self.dir.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise StoreError(f"cannot create {self.dir}: {exc.strerror or exc}") from exc
        atomic_write(self.dir / self.CONFIG, config_mod.dumps(config).encode())
        db = self.db()
        try:
            with db:
                db.executemany(
                    "INSERT OR REPLACE INTO meta VALUES (?, ?)",
                    [
                        ("run", run_id(config)),
                        ("config", config_mod.dumps(config)),
                        ("schema", "1"),
                        ("engine", json.dumps(engine_versions(), sort_keys=True)),
                        ("code", json.dumps(provenance.identity(), sort_keys=True)),
                        # a run made from another run's phase 1 names it (studies/tools/phase2_again.py)
                        *([("lineage", json.dumps(lineage, sort_keys=True))] if lineage else []),
                    ],
                )
        except sqlite3.Error as exc:
            raise self.database_error(exc) from exc

    def load_config(self) -> Config:
        path = self.dir / self.CONFIG
        if not self.dir.is_dir():
            raise StoreError(f"there is no run directory at {self.dir}")
        if not path.exists():
            raise StoreError(f"{self.dir} holds no run: {self.CONFIG} is missing")
        try:
            text = path.read_text("utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise StoreError(f"cannot read {path}: {exc}") from exc
        return config_mod.loads(text)

    def db(self) -> sqlite3.Connection:
        if self._db is None:
            path = self.dir / self.DB
            try:
                if self.readonly:
                    if not path.exists() or path.stat().st_size == 0:
                        raise StoreError(f"{path} is missing or empty: {self.dir} holds no run history")
                    self._db = sqlite3.connect(path.resolve().as_uri() + "?mode=ro", uri=True)
                    self._db.execute("SELECT COUNT(*) FROM sqlite_master").fetchone()
                else:
                    self.dir.mkdir(parents=True, exist_ok=True)
                    self._db = sqlite3.connect(path)
                    self._db.executescript(SCHEMA)
            except sqlite3.Error as exc:
                self.close()
                raise self.database_error(exc) from exc
            except OSError as exc:
                raise StoreError(f"cannot open {path}: {exc.strerror or exc}") from exc
        return self._db

    def database_error(self, exc: sqlite3.Error) -> StoreError:
        """The one-line error for an SQLite failure, by what the user can do about it."""
        path = self.dir / self.DB
        text = str(exc)
        if isinstance(exc, sqlite3.OperationalError) and ("readonly" in text or "read-only" in text):
            return StoreError(f"cannot write {path}: the run directory is read-only ({text})")
        if isinstance(exc, sqlite3.OperationalError) and "full" in text:
            if (self.dir / self.CHECKPOINT).exists():
                then = f"`bipedevo resume {self.dir}`"
            else:  # nothing to resume from yet
                then = "run it again with --force (it had not finished its first generation)"
            return StoreError(f"cannot write {path}: the disk is full ({text}); free space, then {then}")
        if isinstance(exc, sqlite3.OperationalError) and "locked" in text:
            return StoreError(f"{path} is locked by another process ({text})")
        return StoreError(f"{path} is damaged or not a run database ({text})")

    def close(self) -> None:
        if self._db is not None:
            self._db.close()
            self._db = None

    # -- per generation ---------------------------------------------------------
    def write_generation(
        self,
        individuals: Sequence[dict[str, Any]],
        population: Sequence[dict[str, Any]],
        generation: dict[str, Any],
    ) -> None:
        """One generation's rows, all or nothing."""
        db = self.db()
        cols = ", ".join(INDIVIDUAL_COLUMNS)
        marks = ", ".join("?" * len(INDIVIDUAL_COLUMNS))
        pop_cols = ("run", "phase", "generation", "slot", "src_generation", "src_idx", "rank")
        try:
            self._insert(db, individuals, population, generation, cols, marks, pop_cols)
        except sqlite3.Error as exc:
            raise self.database_error(exc) from exc
        key = (int(generation["phase"]), int(generation["generation"]))
        self._history = chain_digest(self._history, generation_digest(db, *key))

    @property
    def history(self) -> str:
        """The digest chain of every generation written or verified so far (integrity.py)."""
        return self._history

    def set_history(self, digest: str) -> None:
        self._history = digest

    @staticmethod
    def _insert(
        db: sqlite3.Connection,
        individuals: Sequence[dict[str, Any]],
        population: Sequence[dict[str, Any]],
        generation: dict[str, Any],
        cols: str,
        marks: str,
        pop_cols: tuple[str, ...],
    ) -> None:
        with db:
            db.executemany(
                f"INSERT INTO individuals ({cols}) VALUES ({marks})",
                [tuple(r[c] for c in INDIVIDUAL_COLUMNS) for r in individuals],
            )
            db.executemany(
                f"INSERT INTO population ({', '.join(pop_cols)}) VALUES ({', '.join('?' * 7)})",
                [tuple(r[c] for c in pop_cols) for r in population],
            )
            db.execute(
                f"INSERT INTO generations ({', '.join(GENERATION_COLUMNS)}) "
                f"VALUES ({', '.join('?' * len(GENERATION_COLUMNS))})",
                tuple(generation[c] for c in GENERATION_COLUMNS),
            )

    def truncate_after(self, phase: int, generation: int) -> int:
        """Delete rows newer than (phase, generation); returns how many individuals went."""
        db = self.db()
        newer = "phase > ? OR (phase = ? AND generation > ?)"
        try:
            with db:
                removed = db.execute(
                    f"DELETE FROM individuals WHERE {newer}", (phase, phase, generation)
                ).rowcount
                db.execute(f"DELETE FROM population WHERE {newer}", (phase, phase, generation))
                db.execute(f"DELETE FROM generations WHERE {newer}", (phase, phase, generation))
        except sqlite3.Error as exc:
            raise self.database_error(exc) from exc
        return int(removed)

    # -- checkpoint ------------------------------------------------------------
    def save_checkpoint(self, arrays: dict[str, np.ndarray], meta: dict[str, Any]) -> None:
        """The evolution state, with the run id and the history's digest chain, so that resume
        can tell a checkpoint of another run or a database changed behind its back."""
        meta = {**meta, "run": self.stored_run_id(), "history_sha256": self._history}
        buf = io.BytesIO()
        body = json.dumps(meta, sort_keys=True)
        digest = hashlib.sha256(body.encode())
        for key in sorted(arrays):
            digest.update(key.encode())
            digest.update(np.ascontiguousarray(arrays[key]).tobytes())
        payload: dict[str, Any] = {"meta": np.array(body), "sha256": np.array(digest.hexdigest()), **arrays}
        np.savez(buf, **payload)
        atomic_write(self.dir / self.CHECKPOINT, buf.getvalue())

    def load_checkpoint(self) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        path = self.dir / self.CHECKPOINT
        if not path.exists():
            raise StoreError(
                f"{path} is missing: the run stopped before its first generation was complete; "
                f"start it again with `bipedevo run ... --out {self.dir} --force`"
            )
        try:
            with np.load(path, allow_pickle=False) as npz:
                data = {k: npz[k] for k in npz.files}
            body = str(data.pop("meta"))
            stored = str(data.pop("sha256"))
            meta = json.loads(body)
        except Exception as exc:  # truncated zip, bad JSON, missing key: all one problem
            raise StoreError(
                f"{path} is corrupt and cannot be read ({type(exc).__name__}: {exc}); "
                f"nothing in {self.dir} was changed"
            ) from exc
        digest = hashlib.sha256(body.encode())
        for key in sorted(data):
            digest.update(key.encode())
            digest.update(np.ascontiguousarray(data[key]).tobytes())
        if digest.hexdigest() != stored:
            raise StoreError(
                f"{path} is corrupt: its checksum does not match its content; "
                f"nothing in {self.dir} was changed"
            )
        return data, meta

    # -- results -----------------------------------------------------------------
    def write_summary(self, summary: dict[str, Any]) -> None:
        atomic_write(self.dir / self.SUMMARY, (json.dumps(summary, indent=2, sort_keys=True) + "\n").encode())

    def write_timing(self, timing: dict[str, Any]) -> None:
        atomic_write(self.dir / self.TIMING, (json.dumps(timing, indent=2, sort_keys=True) + "\n").encode())

    def read_summary(self) -> dict[str, Any] | None:
        path = self.dir / self.SUMMARY
        if not path.exists():
            return None
        try:
            summary = json.loads(path.read_text("utf-8"))
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise StoreError(
                f"{path} is damaged ({exc}); `bipedevo resume {self.dir}` writes it again from the history"
            ) from exc
        if not isinstance(summary, dict):
            raise StoreError(f"{path} is damaged: it does not hold a JSON object")
        self._check_recorded(summary)
        return summary

    # the columns a reader checks summary.json's robots by: their genes and what they scored
    RECORDED = ("genome", "distance", "efficiency", "movability", "n_steps", "sim_time", "status")

    def _check_recorded(self, summary: dict[str, Any]) -> None:
        """The rows summary.json records (the preferred robot, phase 1's best) against the
        database's: every reader checks the robots it shows are the run's, cheaply (one row
        each); `bipedevo verify DIR` checks every row."""
        for name in ("preferred", "phase1_best"):
            record = summary.get(name)
            if not isinstance(record, dict) or not {"phase", "generation", "idx"} <= set(record):
                continue
            key = (record["phase"], record["generation"], record["idx"])
            row = self.individual(*key)
            differ = [k for k in self.RECORDED if row and k in record and k in row and row[k] != record[k]]
            if row is None or differ:
                what = f"its {differ[0]}" if differ else "its row is missing"
                raise StoreError(
                    f"{self.dir}: summary.json's {name} robot {key[0]}:{key[1]}:{key[2]} is not the "
                    f"database's ({what}): the run was changed after it finished; `bipedevo verify "
                    f"{self.dir}` checks every row"
                )

    def read_timing(self) -> dict[str, Any]:
        """timing.json's figures, or none when it is missing or unreadable (it holds no result)."""
        try:
            timing = json.loads((self.dir / self.TIMING).read_text("utf-8"))
        except (OSError, UnicodeDecodeError, json.JSONDecodeError):
            return {}
        return timing if isinstance(timing, dict) else {}

    def stored_run_id(self) -> str | None:
        rows = self.query("SELECT value FROM meta WHERE key = 'run'")
        return str(rows[0]["value"]) if rows else None

    def _stored_record(self, key: str) -> dict[str, Any] | None:
        """The JSON object meta holds under key; None where the run predates the record."""
        rows = self.query("SELECT value FROM meta WHERE key = ?", (key,))
        if not rows:
            return None
        try:
            record = json.loads(str(rows[0]["value"]))
        except json.JSONDecodeError as exc:
            raise StoreError(f"{self.dir / self.DB}: the run's {key} record is damaged ({exc})") from exc
        return record if isinstance(record, dict) else None

    def stored_code(self) -> dict[str, Any] | None:
        """The bipedevo that started the run (provenance.identity); None for a run made before
        runs recorded it (bipedevo 0.1.0)."""
        return self._stored_record("code")

    def stored_lineage(self) -> dict[str, Any] | None:
        """Where a run's phase 1 came from, for a run made from another run's (its parent run id
        and directory, from its rows or its checkpoint, on its own stream or a fresh one); None
        for a run made whole."""
        return self._stored_record("lineage")

    def stored_engine(self) -> dict[str, str] | None:
        """The engine versions the run started on; None for a run made before they were recorded."""
        versions = self._stored_record("engine")
        return None if versions is None else {str(k): str(v) for k, v in versions.items()}

    def individual(self, phase: int, generation: int, idx: int) -> dict[str, Any] | None:
        """One row of the individuals table as a dict (None where there is none)."""
        rows = self.query(
            "SELECT * FROM individuals WHERE phase = ? AND generation = ? AND idx = ?",
            (phase, generation, idx),
        )
        return {k: rows[0][k] for k in rows[0].keys()} if rows else None  # noqa: SIM118 (a Row iterates values)

    def query(self, sql: str, params: Iterable[Any] = ()) -> list[sqlite3.Row]:
        db = self.db()
        db.row_factory = sqlite3.Row
        try:
            return list(db.execute(sql, tuple(params)))
        except sqlite3.Error as exc:
            raise self.database_error(exc) from exc
        finally:
            db.row_factory = None


def deterministic_columns(db: sqlite3.Connection, table: str) -> str:
    """A table's columns less its wall-clock ones, as a SELECT list: what reruns must match."""
    cols = [r[1] for r in db.execute(f"PRAGMA table_info({table})")]
    return ", ".join(c for c in cols if c not in WALL_CLOCK_COLUMNS.get(table, ()))


def deterministic_dump(directory: str | Path) -> dict[str, list[tuple[Any, ...]]]:
    """Every table of a run's database, rows sorted, wall-clock columns left out.

    Two runs of one config and seed give equal dumps, whatever the number of
    workers, the evaluator, or interruptions and resumes along the way. Left
    out too: meta's copy of the config text, which names the evaluator.
    """
    db = sqlite3.connect(Path(directory) / RunStore.DB)
    try:
        out: dict[str, list[tuple[Any, ...]]] = {}
        for (table,) in db.execute("SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name"):
            rows = list(db.execute(f"SELECT {deterministic_columns(db, table)} FROM {table}"))
            if table == "meta":  # the config text also names the evaluator, which changes no result
                rows = [r for r in rows if r[0] != "config"]
            out[table] = sorted(rows, key=repr)
        return out
    finally:
        db.close()


def generation_digest(
    db: sqlite3.Connection, phase: int, generation: int, h: Any = None, skip: tuple[str, ...] = ()
) -> str:
    """sha256 of one generation's rows as the database holds them (wall-clock columns and the
    columns skip names left out), continuing the hash h where one is given."""
    h = h or hashlib.sha256()
    for table, order in (("individuals", "idx"), ("population", "slot"), ("generations", "generation")):
        columns = ", ".join(c for c in deterministic_columns(db, table).split(", ") if c not in skip)
        where = f"WHERE phase = ? AND generation = ? ORDER BY {order}"
        for row in db.execute(f"SELECT {columns} FROM {table} {where}", (phase, generation)):
            h.update(repr(row).encode())
    return str(h.hexdigest())


def content_digest(directory: str | Path) -> str:
    """sha256 over every generation's rows in order, less the wall-clock columns and the run id:
    what a config's results are, whatever its run-id rule (the golden runs, tests/golden)."""
    db = sqlite3.connect(f"{(Path(directory) / RunStore.DB).resolve().as_uri()}?mode=ro", uri=True)
    try:
        h = hashlib.sha256()
        keys = db.execute("SELECT phase, generation FROM generations ORDER BY phase, generation")
        for phase, generation in keys.fetchall():
            generation_digest(db, phase, generation, h, skip=("run",))
        return str(h.hexdigest())
    finally:
        db.close()


def chain_digest(previous: str, generation: str) -> str:
    return hashlib.sha256(f"{previous}:{generation}".encode()).hexdigest()
