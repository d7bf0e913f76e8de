"""What resume checks before it writes anything: the run is the one the files say, and whole.

A week of compute is at stake: resume refuses, with one line that says what is
wrong, rather than continue a run whose config was edited, whose database was
deleted, emptied or damaged, or whose history no longer matches its checkpoint.
"""

from __future__ import annotations

import sqlite3
from typing import Any

from bipedevo import config as config_mod
from bipedevo.config import Config, ConfigError
from bipedevo.store.directory import RunStore, chain_digest, engine_versions, generation_digest, run_id
from bipedevo.store.errors import StoreError


def _flatten(data: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in data.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(_flatten(value, f"{name}."))
        else:
            out[name] = value
    return out


def config_differences(stored: Config, current: Config) -> list[str]:
    """'key: stored -> current' for every setting that decides results and differs."""
    a, b = _flatten(config_mod.to_dict(stored)), _flatten(config_mod.to_dict(current))
    keys = sorted(k for k in set(a) | set(b) if not k.startswith("evaluator.") and a.get(k) != b.get(k))
    return [f"{k}: {a.get(k)!r} -> {b.get(k)!r}" for k in keys]


def check_database(store: RunStore) -> None:
    """The database exists, is not empty, and passes SQLite's integrity check."""
    path = store.dir / store.DB
    if not path.exists() or path.stat().st_size == 0:
        what = "missing" if not path.exists() else "empty"
        raise StoreError(
            f"{path} is {what} but {store.CHECKPOINT} is there: the run's history is gone. "
            f"Refusing to start a new history under an old checkpoint; restore {store.DB} from a backup "
            f"or start over with `bipedevo run ... --out {store.dir} --force`"
        )
    try:
        verdict = [r[0] for r in store.db().execute("PRAGMA integrity_check")]
    except sqlite3.Error as exc:
        raise store.database_error(exc) from exc
    if verdict != ["ok"]:
        raise StoreError(
            f"{path} fails SQLite's integrity check ({'; '.join(verdict[:3])}); nothing was changed"
        )


def check_identity(store: RunStore, config: Config, checkpoint_meta: dict[str, Any]) -> None:
    """config.toml is the config the run started with (by its run id, in the database and the
    checkpoint)."""
    expected = run_id(config)
    stored = store.stored_run_id()
    if stored is None:
        raise StoreError(f"{store.dir / store.DB} has no run id in its meta table: it is not this run's")
    if stored != expected:
        try:
            rows = store.query("SELECT value FROM meta WHERE key = 'config'")
            original = config_mod.loads(str(rows[0]["value"])) if rows else None
        except ConfigError:
            original = None
        changed = config_differences(original, config) if original is not None else []
        detail = "; ".join(changed) if changed else "the stored config is unreadable"
        raise StoreError(
            f"{store.dir / store.CONFIG} was edited after the run started (run {stored}, now {expected}): "
            f"{detail}. Resuming would mix two experiments; restore the file, or start a new run"
        )
    in_checkpoint = checkpoint_meta.get("run")
    if in_checkpoint is not None and in_checkpoint != expected:
        raise StoreError(
            f"{store.dir / store.CHECKPOINT} belongs to run {in_checkpoint}, not to this run ({expected})"
        )


def check_engine(store: RunStore) -> None:
    """The run continues on the MuJoCo it started on. Releases differ in the last bits (4.0.1 and
    4.1.0 replay the shipped walker 0.13 mm apart), and selection turns an ulp into another
    population within generations: a run continued on another release would be two experiments in
    one history. A run made before the versions were recorded passes."""
    stored = store.stored_engine()
    if stored is None:
        return
    have = engine_versions()["mujoco"]
    if stored.get("mujoco") != have:
        raise StoreError(
            f"{store.dir} was started on MuJoCo {stored.get('mujoco')} and this installation has MuJoCo "
            f"{have}, whose physics differ in the last bits: resuming would continue it as another "
            f"experiment. Resume it with the run's engine (pip install mujoco=={stored.get('mujoco')}), "
            f"or start a new run; nothing was changed"
        )


def expected_generations(config: Config, phase: int, generation: int) -> list[tuple[int, int]]:
    """(phase, generation) of every generation a checkpoint at (phase, generation) has written:
    phase 1's generations 0 .. phase1.generations - 1, then phase 2's from 0."""
    if phase == 1:
        return [(1, g) for g in range(generation + 1)]
    return [(1, g) for g in range(config.phase1.generations)] + [(2, g) for g in range(generation + 1)]


def check_history(store: RunStore, config: Config, phase: int, generation: int, meta: dict[str, Any]) -> str:
    """The database holds exactly the generations the checkpoint says, with the rows it wrote
    (by the digest chain the checkpoint carries); a generation newer than the checkpoint is
    allowed (a kill between the row commit and the checkpoint rename). Returns the chain."""
    want = expected_generations(config, phase, generation)
    rows = store.query("SELECT phase, generation FROM generations")
    have = {(int(r["phase"]), int(r["generation"])) for r in rows}
    missing = [g for g in want if g not in have]
    if missing:
        p, g = missing[0]
        raise StoreError(
            f"{store.dir / store.DB} lacks generation {g} of phase {p} ({len(missing)} missing) that the "
            f"checkpoint says were written: the database is not this run's, or was rolled back"
        )
    stored = meta.get("history_sha256")
    if stored is None:  # a checkpoint of an older bipedevo: no chain to check
        return ""
    db = store.db()
    chain = ""
    for p, g in want:
        chain = chain_digest(chain, generation_digest(db, p, g))
    if chain != stored:
        raise StoreError(
            f"{store.dir / store.DB} was changed after its generations were written (the rows no longer "
            f"match the checkpoint's digest); nothing was changed"
        )
    return chain


def verify(store: RunStore) -> dict[str, Any]:
    """The whole run checked, reading only: the database, the checkpoint against the config and
    the engine's versions, and every generation's rows against the checkpoint's digest chain
    (`bipedevo verify DIR`). Returns what was checked; a StoreError names the first fault."""
    config = store.load_config()
    _, meta = store.load_checkpoint()
    check_database(store)
    check_identity(store, config, meta)
    phase, generation = int(meta["phase"]), int(meta["generation"])
    chain = check_history(store, config, phase, generation, meta)
    return {
        "run": meta.get("run"),
        "generations": len(expected_generations(config, phase, generation)),
        "chain": chain or None,  # None: a checkpoint of a bipedevo before the chain
        "finished": bool(meta.get("done")),
    }


def verify_resumable(
    store: RunStore, config: Config, phase: int, generation: int, meta: dict[str, Any]
) -> None:
    """Every check above, reading only; on success the store continues the checked digest chain."""
    check_database(store)
    check_identity(store, config, meta)
    store.set_history(check_history(store, config, phase, generation, meta))
