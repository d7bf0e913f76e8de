"""Which bipedevo made a run: its version and, when it runs from a git checkout, the commit.

Recorded in every run's meta table and summary.json, beside the engine versions the store
records, so a documented number names the code that computed it."""

from __future__ import annotations

import functools
import importlib.metadata
import subprocess
from pathlib import Path


def version() -> str:
    try:
        return importlib.metadata.version("bipedevo")
    except importlib.metadata.PackageNotFoundError:  # run from a source tree, not installed
        return "unknown"


def _git(*args: str) -> str | None:
    root = Path(__file__).resolve().parent
    try:
        out = subprocess.run(
            ["git", "-C", str(root), *args], capture_output=True, text=True, timeout=10, check=True
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip()


@functools.cache
def identity() -> dict[str, str | bool | None]:
    """{"version", "commit", "dirty"}: commit and dirty are None outside a git checkout; dirty is
    whether the package's own files differ from the commit (its results may not be the commit's)."""
    commit = _git("rev-parse", "HEAD")
    dirty = None
    if commit:
        status = _git("status", "--porcelain", "--untracked-files=no", "--", ".")
        dirty = bool(status) if status is not None else None
    return {"version": version(), "commit": commit or None, "dirty": dirty}


def describe() -> str:
    """One line for `bipedevo --version`."""
    ident = identity()
    if not ident["commit"]:
        return f"bipedevo {ident['version']}"
    mark = ", with local changes" if ident["dirty"] else ""
    return f"bipedevo {ident['version']} (git {str(ident['commit'])[:12]}{mark})"
