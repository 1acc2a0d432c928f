"""Tests of ``hapsal.segmentation.readings`` (src/hapsal/segmentation/readings.py): both
readings of the conflict direction on one hand-made trial, a lateral push against a hold."""

from __future__ import annotations

import pandas as pd
import pytest
from segmentation_data import SEG, constant_squeeze, squeeze_trial, with_couple

from hapsal.segmentation.readings import READINGS, readings_agreement


@pytest.fixture(scope="module")
def hand_made():
    # a lateral 12-N push-against-hold on a constant squeeze, the truth's CT 8.0-9.5 s
    table = with_couple(squeeze_trial(constant_squeeze), lateral_N=12.0)
    truth = pd.DataFrame({"t_start": [8.0], "t_end": [9.5], "behaviour": ["CT"]})
    return SEG, table, truth


def test_each_reading_segments_the_same_trial_and_pools_its_own_agreement(hand_made):
    cfg, table, truth = hand_made
    out = readings_agreement([(table, "Sc4", truth, "S01/T01")], cfg, ["HT", "CT", "HR", "CR"])
    assert list(dict.fromkeys(out["reading"])) == list(READINGS) == ["grasp", "horizontal"]
    by = out.set_index(["reading", "class"])
    # grasp: the holder's wrist torque is read as a twist -> a CR where the truth has CT
    assert by.loc[("grasp", "CT"), "recall"] == 0.0
    assert by.loc[("grasp", "CR"), "n_auto"] > 1000 and by.loc[("grasp", "CR"), "n_both"] == 0
    # horizontal: the lateral push is the CT (onset within 0.2 s of the truth's, test_auto)
    assert by.loc[("horizontal", "CT"), "recall"] > 0.85
    assert by.loc[("horizontal", "CR"), "n_auto"] == 0
    # the config's own reading is marked (segmentation.yaml: grasp)
    assert out.groupby("reading")["configured"].first().to_dict() == {"grasp": True,
                                                                       "horizontal": False}
    assert out.groupby("reading")["kappa"].nunique().eq(1).all()  # one pooled kappa each


def test_a_trial_without_the_couple_columns_is_an_error_naming_its_file(hand_made):
    cfg, table, truth = hand_made
    bad = table.drop(columns=["tau_c_E_x", "tau_c_S_x"])
    with pytest.raises(ValueError, match=r"^results/hhi/torque/S01/T01.parquet: .*tau_c_E_x"):
        readings_agreement([(bad, "Sc4", truth, "results/hhi/torque/S01/T01.parquet")], cfg,
                           ["HT", "CT", "HR", "CR"])
