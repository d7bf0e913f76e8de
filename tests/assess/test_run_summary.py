import json
from pathlib import Path

import pytest

from bipedevo.assess.run_summary import finished_run, walks_whole
from bipedevo.evolution.validation import WALKED_STEPS
from bipedevo.runner import run
from bipedevo.store import StoreError
from tests.helpers import tiny


def test_a_walker_walks_its_whole_episode_with_at_least_four_steps() -> None:
    assert WALKED_STEPS == 4  # the sweep's seeds_walking and the robustness scripts count by it
    assert walks_whole(4, "time_limit")
    assert walks_whole(23, "time_limit")
    assert not walks_whole(3, "time_limit")  # too few steps: standing or shuffling
    assert not walks_whole(20, "fell")  # stepped and fell
    assert not walks_whole(None, None)  # a record with no such episode (a seed with no phase-1 best)


def test_a_finished_run_is_read_and_one_without_a_front_is_named(tmp_path: Path) -> None:
    cfg = tiny()
    run(cfg, tmp_path / "r")
    config, summary = finished_run(tmp_path / "r")
    assert config == cfg and summary == json.loads((tmp_path / "r" / "summary.json").read_text())
    (tmp_path / "r" / "summary.json").unlink()  # as a run still in phase 1 has none
    with pytest.raises(StoreError, match=r"r: no finished phase 2 \(summary\.json has no front\)"):
        finished_run(tmp_path / "r")
