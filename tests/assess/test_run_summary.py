from bipedevo.assess.run_summary import walks_whole
from bipedevo.evolution.validation import WALKED_STEPS


def test_a_walker_walks_its_whole_episode_with_at_least_four_steps() -> None:
    assert WALKED_STEPS == 4  # the sweep's seeds_walking and the robustness scripts count by it
    assert walks_whole(4, "time_limit")
    assert walks_whole(23, "time_limit")
    assert not walks_whole(3, "time_limit")  # too few steps: standing or shuffling
    assert not walks_whole(20, "fell")  # stepped and fell
    assert not walks_whole(None, None)  # a record with no such episode (a seed with no phase-1 best)
