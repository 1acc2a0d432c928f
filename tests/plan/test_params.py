"""Tests of ``hapsal.plan.params`` (src/hapsal/plan/params.py), by behaviour."""

from __future__ import annotations

import json

import pytest

from hapsal.config import ConfigError
from hapsal.plan.params import (
    TWIN_HRI_NOT_SIMULATED,
    StageParams,
    canonical,
    handover_drops,
    leaf_keys,
    q_start_flag,
    rate_flag,
    raw_io_flag,
    recorded_io_flag,
    segmentation_keys,
    train_keys,
    trials_flag,
)

CONFIG = {
    "subjects": "s.tsv",
    "features": {"eps": 1e-9},
    "statistics": {"alpha": 0.05, "effect_size": "hedges"},
    "classification": {"seed": 1, "models": {"rf": {"n": 10}, "svm": {"C": 1.0}},
                       "hhi": {"classes": ["HT", "CT"], "test_trials": ["T02"]}},
}


def test_leaf_keys_are_dotted_paths_with_lists_as_leaves():
    assert leaf_keys({"a": {"b": 1, "c": [1, 2]}, "d": {}}) == ["a.b", "a.c", "d"]
    assert leaf_keys(3) == []


def test_stage_params_passes_exactly_the_listed_keys_nested_as_in_the_section():
    sp = StageParams(CONFIG)
    got = json.loads(sp("classification", "seed", "models.rf", "hhi.classes"))
    assert got == {"seed": 1, "models": {"rf": {"n": 10}}, "hhi": {"classes": ["HT", "CT"]}}
    assert sp.passed == {"classification.seed", "classification.models.rf.n",
                         "classification.hhi.classes"}


def test_stage_params_is_canonical_json_and_drop_removes_dotted_keys():
    sp = StageParams(CONFIG)
    assert sp("statistics", drop=("effect_size",)) == '{"alpha":0.05}'
    assert sp("features") == '{"eps":1e-09}'
    assert sp.passed == {"statistics.alpha", "features.eps"}


def test_a_value_is_recorded_and_returned_as_is():
    sp = StageParams(CONFIG)
    assert sp.value("statistics.alpha") == 0.05
    assert sp.value("classification.hhi.classes") == ["HT", "CT"]
    assert sp.passed == {"statistics.alpha", "classification.hhi.classes"}
    with pytest.raises(ConfigError, match=r"^config: statistics: a whole section is not one "
                                          r"value. Fix: pass it with stage_params"):
        sp.value("statistics")


def test_unpassed_lists_every_leaf_no_rule_passed_beyond_the_workflow_keys():
    sp = StageParams(CONFIG)
    sp("classification", "seed", "models", "hhi")
    sp("features")
    assert sp.unpassed() == ["statistics.alpha", "statistics.effect_size"]
    sp.value("statistics.alpha")
    assert sp.unpassed() == ["statistics.effect_size"]
    sp.set_idle("statistics", "effect_size")
    assert sp.unpassed() == []
    sp.check()  # nothing left: no error


def test_a_key_passed_nowhere_is_an_error_naming_it_and_the_fix():
    sp = StageParams(CONFIG)
    sp("classification")
    sp("features")
    sp("statistics", "alpha")
    with pytest.raises(ConfigError, match=r"^config: statistics.effect_size: read by no rule "
                                          r"\(no stage_params\(...\) passes it\). Fix: pass"):
        sp.check()


def test_a_listed_key_missing_from_the_config_names_the_section_file():
    with pytest.raises(ConfigError, match=r"^config: statistics.beta: missing .*Fix: add it "
                                          r"to config/sections/statistics.yaml"):
        StageParams(CONFIG)("statistics", "beta")


def test_per_subject_sections_record_the_global_section():
    sp = StageParams({"io": {"gap": 5}}, per_subject={"io": {"S1": {"gap": 5, "x": 1}}})
    assert sp.subjects("io") == {"S1": '{"gap":5,"x":1}'}
    assert sp.passed == {"io.gap"}


def test_extra_sections_are_passed_and_checked_like_config_ones():
    sp = StageParams({}, extra={"twin_sensitivity": {"m": 2}})
    assert sp("twin_sensitivity") == '{"m":2}'


def test_train_keys_leave_out_the_test_trials_of_held_out_runs():
    assert train_keys("hhi", "rf") == ("seed", "models.rf", "hhi.classes", "hhi.test_trials")
    assert train_keys("hri", "svm", default_split=False) == ("seed", "models.svm",
                                                              "hri.classes")


def test_segmentation_keys_follow_the_phri_method():
    events = {"segmentation": {"hri": {"method": "events", "events": {}, "smoothing_s": 0.2}}}
    force = {"segmentation": {"hri": {"method": "force", "events": {}, "smoothing_s": 0.2}}}
    assert segmentation_keys(events, "hhi") == (("hhi",), (), ())
    assert segmentation_keys(events, "hri") == (("hri.method", "hri.events"), (),
                                                ("hri.smoothing_s",))
    assert segmentation_keys(force, "hri") == (("hri",), ("hri.events",), ("hri.events",))
    assert q_start_flag(events, "trial_start", "hri") == "--q-start trial_start"
    assert q_start_flag(force, "trial_start", "hri") == ""
    assert q_start_flag(events, None, "hhi") == ""


def test_raw_io_flag_passes_the_subjects_io_to_the_event_segmentation_only():
    events = {"segmentation": {"hri": {"method": "events"}}}
    force = {"segmentation": {"hri": {"method": "force"}}}
    io = '{"subject":{"import_spec":"lab dir/P01/import.yaml"}}'
    assert raw_io_flag(events, io, "hri", "P01") == (
        "--subject P01 --io-json '{\"subject\":{\"import_spec\":\"lab dir/P01/import.yaml\"}}'")
    assert raw_io_flag(force, io, "hri", "P01") == ""
    assert raw_io_flag(events, io, "hhi", "R01") == ""


def test_recorded_io_flag_passes_the_subjects_io_only_with_an_import_spec():
    io = '{"subject":{"import_spec":"lab dir/P01/import.yaml"}}'
    assert recorded_io_flag(io, "P01", "lab dir/P01/import.yaml") == (
        "--subject P01 --io-json '{\"subject\":{\"import_spec\":\"lab dir/P01/import.yaml\"}}'")
    assert recorded_io_flag(io, "RV01", None) == ""  # the twin's sidecars are complete


def test_handover_drops_keep_only_the_validation_scenarios():
    cfg = {"twin_hri": {"validation": {"order": [], "scenarios": {}, "repetitions": 2}}}
    assert handover_drops(cfg) == ("validation.order", "validation.repetitions",
                                   "cohort_redraws", "deviations")


def test_command_line_flags():
    assert rate_flag(25) == "--rate-hz 25" and rate_flag(None) == ""
    assert trials_flag(["T02", "T05"]) == "T02,T05" and trials_flag(4) == "4"


@pytest.mark.parametrize(("key", "prefixes", "covered"), [
    ("a.b.c", {"a.b"}, True),
    ("a.b.c", {"a"}, True),
    ("a.b", {"a.b"}, True),
    ("a.bc", {"a.b"}, False),     # a prefix covers only at a dot boundary
    ("a.b", {"a.b.c"}, False),    # a deeper key does not cover its parent
    ("x.12.5.y", ("x.12.5",), True),  # tuples work too; keys with dots in a name
    ("a.b", set(), False),
])
def test_a_passed_key_covers_itself_and_the_keys_below_it(key, prefixes, covered):
    from hapsal.plan.params import _covered

    assert _covered(key, prefixes) is covered


def test_canonical_json_keeps_the_config_key_order():
    assert canonical({"TS2": 1, "TS10": 2, "TS1": 3}) == '{"TS2":1,"TS10":2,"TS1":3}'


def test_the_simulated_pHRI_plans_are_the_plans_the_snakefile_lists():
    """The twin's CLI rebuilds the training/validation plan from the rule's --params-json;
    with keys sorted as strings the 16 training scenarios (TS1..TS16) were permuted in
    another order than the Snakefile's plan (a stage simulated TS9 where the plan said
    TS16)."""
    from hapsal.config import load_workflow_config
    from hapsal.config_models import params_section, typed
    from hapsal.twin.hri import training_plan, validation_plan
    from hapsal.twin.hri.plans import training_order

    config = load_workflow_config()
    assert config["twin_hri"]["training"].get("order") is None  # the seeded permutation
    sp = StageParams(config)
    passed = {exp: params_section("twin_hri", json.loads(
        sp("twin_hri", drop=drop))) for exp, drop in (
            ("training", ("validation", *TWIN_HRI_NOT_SIMULATED)),
            ("validation", TWIN_HRI_NOT_SIMULATED))}
    whole = typed("twin_hri", config["twin_hri"])
    assert training_plan(passed["training"]) == training_plan(whole)
    assert validation_plan(passed["validation"]) == validation_plan(whole)
    tr = config["twin_hri"]["training"]  # the Snakefile's plan (hapsal.plan.study.build_plan)
    assert training_plan(whole) == training_order(tr["scenarios"], tr["repetitions"],
                                                  tr["order_seed"], tr.get("order"))
