"""Run directories made before the config had a version (by main at 6fe0844, tests/data/v1-*) keep
their run id, summarise, export, replay, assess and resume exactly as that code did: the figures
in tests/data/expected/ are what it printed."""

from __future__ import annotations

import json
import shutil
from pathlib import Path
from typing import Any

import pytest

from bipedevo.cli import main
from bipedevo.store import RunStore, deterministic_dump, run_id

DATA = Path(__file__).parent.parent / "data"
FINISHED = ("v1-finished", "v1-robust-oscillator")


def _copy(name: str, tmp_path: Path) -> Path:
    return Path(shutil.copytree(DATA / name, tmp_path / name))


def _json(capsys: pytest.CaptureFixture[str], argv: list[str]) -> Any:
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def _expected(name: str, what: str) -> Any:
    return json.loads((DATA / "expected" / f"{name}.{what}.json").read_text("utf-8"))


@pytest.mark.parametrize("name", [*FINISHED, "v1-stopped"])
def test_an_old_run_keeps_its_id(name: str) -> None:
    store = RunStore(DATA / name, readonly=True)
    try:
        assert run_id(store.load_config()) == store.stored_run_id()
    finally:
        store.close()


@pytest.mark.parametrize("name", FINISHED)
def test_an_old_run_summarises_replays_and_assesses_as_it_did(
    name: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    run = _copy(name, tmp_path)
    summary = _json(capsys, ["summary", str(run), "--json"])
    want = _expected(name, "summary")
    assert {key: summary.get(key) for key in want} == want  # new fields may join, none may move
    assert main(["export", str(run), "--out", str(tmp_path / "export")]) == 0
    capsys.readouterr()
    assert _json(capsys, ["replay", str(tmp_path / "export"), "--json"]) == _expected(name, "replay")
    assert _json(capsys, ["robustness", str(run), "--json"]) == _expected(name, "robustness")


def test_an_old_stopped_run_resumes_to_the_rows_the_old_code_wrote(tmp_path: Path) -> None:
    run = _copy("v1-stopped", tmp_path)
    assert main(["resume", str(run), "--quiet"]) == 0
    got, want = deterministic_dump(run), deterministic_dump(DATA / "v1-finished")
    for table in ("individuals", "population", "generations"):
        assert got[table] == want[table], table
    preferred = json.loads((run / "summary.json").read_text())["preferred"]
    assert preferred == json.loads((DATA / "v1-finished" / "summary.json").read_text())["preferred"]
