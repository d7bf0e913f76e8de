"""The run store: one run directory, its SQLite history, checkpoint and lock (docs/run-store.md).

- directory.py: the run directory, its files and the database (RunStore);
- lock.py: one writer per run directory (RunLock);
- integrity.py: what resume checks before it writes anything.
"""

from bipedevo.store.directory import (
    GENERATION_COLUMNS,
    INDIVIDUAL_COLUMNS,
    SCHEMA,
    SWEEP_FILE,
    WALL_CLOCK_COLUMNS,
    RunStore,
    atomic_write,
    content_digest,
    deterministic_dump,
    engine_versions,
    individual_id,
    run_id,
)
from bipedevo.store.errors import StoreError
from bipedevo.store.lock import RunLock

__all__ = [
    "GENERATION_COLUMNS",
    "INDIVIDUAL_COLUMNS",
    "SCHEMA",
    "SWEEP_FILE",
    "WALL_CLOCK_COLUMNS",
    "RunLock",
    "RunStore",
    "StoreError",
    "atomic_write",
    "content_digest",
    "deterministic_dump",
    "engine_versions",
    "individual_id",
    "run_id",
]
