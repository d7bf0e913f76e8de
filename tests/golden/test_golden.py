"""The golden runs (golden.py): a change that moves a documented run's rows fails here at once.

The fast tier (the quick presets, seconds) is in the default test run, the rest under `-m slow`.
After a deliberate change of results, `python -m tests.golden.golden --write` stores the new digests,
and the change belongs in CHANGELOG.md and docs/results.md."""

from __future__ import annotations

from typing import Any

import pytest

from tests.golden.golden import compute, entries

ENTRIES = entries()


def _param(name: str, entry: dict[str, Any]) -> Any:
    marks = [] if entry["tier"] == "fast" else [pytest.mark.slow]
    return pytest.param(name, id=name, marks=marks)


@pytest.mark.parametrize("name", [_param(n, e) for n, e in ENTRIES.items()])
def test_golden_run_unmoved(name: str) -> None:
    entry = ENTRIES[name]
    got = compute(entry)
    want = {key: entry.get(key) for key in got}
    assert got == want, f"golden run {name} moved: `python -m tests.golden.golden {name}` shows it"


def test_every_headline_preset_has_a_golden_run() -> None:
    from bipedevo.config import PRESETS

    covered = {entry.get("preset") for entry in ENTRIES.values()}
    assert set(PRESETS) <= covered
    assert all(entry["digest"] for entry in ENTRIES.values())
