"""Nothing is selected until the user selects (issue 24 item 3): at start, after the selected walker
goes, across a model switch; a click or ``--select N`` selects."""

from __future__ import annotations

import pytest

from game_demo import state as actions
from game_demo.options import OptionError, parse_options


def test_nothing_is_selected_at_start_and_the_sliders_then_edit_everyone():
    state = actions.new_state("adult", "flat", walkers=3)
    assert state.selected is None
    assert actions.edited_walkers(state) == state.walkers


def test_removing_the_selected_walker_selects_no_other():
    state = actions.new_state("adult", "flat", walkers=3)
    actions.select_walker(state, state.walkers[1])
    actions.despawn(state, state.walkers[1])
    assert state.selected is None and len(state.walkers) == 2


def test_a_model_switch_keeps_the_selection_in_its_place_or_none():
    state = actions.new_state("adult", "flat", walkers=3)
    assert actions.switch_model(state, "child") and state.selected is None
    actions.select_walker(state, state.walkers[2])
    assert actions.switch_model(state, "tall")
    assert state.selected == state.walkers[2]


def test_select_names_a_walker_from_one():
    assert parse_options(["--frames", "1", "--walkers", "3", "--select", "2"]).select == 2
    assert parse_options(["--frames", "1"]).select is None
    for bad in ("0", "4"):
        with pytest.raises(OptionError, match="--select"):
            parse_options(["--frames", "1", "--walkers", "3", "--select", bad])
