"""One writer per run directory: an OS file lock that the kernel releases when its holder dies.

`bipedevo run`, `run --force` and `resume` take DIR/.lock before they touch
anything else in DIR; a second writer is refused with the holder's process id.
flock(2) belongs to the open file, so a SIGKILLed run leaves no stale lock:
the next writer simply gets it. Readers (report, export, summary, replay) take
no lock; they open the database read-only.
"""

from __future__ import annotations

import fcntl
import os
from pathlib import Path
from types import TracebackType

from bipedevo.store.errors import StoreError

LOCK_NAME = ".lock"


class RunLock:
    """An exclusive, non-blocking lock on a run directory (a context manager)."""

    def __init__(self, directory: str | Path):
        self.dir = Path(directory)
        self.path = self.dir / LOCK_NAME
        self._fd: int | None = None

    def acquire(self) -> RunLock:
        try:
            self.dir.mkdir(parents=True, exist_ok=True)
            fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as exc:
            raise StoreError(f"cannot lock {self.dir}: {exc.strerror or exc}") from exc
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 64, 0).decode("ascii", "replace").strip() or "unknown"
            os.close(fd)
            raise StoreError(
                f"{self.dir} is in use by process {holder} (a run or a resume); wait for it to end "
                f"or stop it, then try again"
            ) from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        self._fd = fd
        return self

    def release(self) -> None:
        if self._fd is not None:
            os.close(self._fd)  # closing the file releases the flock
            self._fd = None

    def __enter__(self) -> RunLock:
        return self.acquire()

    def __exit__(
        self,
        kind: type[BaseException] | None,
        value: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.release()
