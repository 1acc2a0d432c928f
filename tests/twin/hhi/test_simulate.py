"""Tests of ``hapsal.twin.hhi.simulate`` (src/hapsal/twin/hhi/simulate.py), by behaviour."""

from __future__ import annotations

import copy
import json

import numpy as np
import pandas as pd
import pytest
from twin_data import edited, with_mode, with_scenario

from hapsal.config import ConfigError, validate_section
from hapsal.config_models import typed
from hapsal.torque.summation import torque_table
from hapsal.twin import hhi

# ------------------------------------------------------------------------------------------
# Tests of the pHHI digital twin (Chapter 2, Sections 2.1.1-2.1.5, Table 2.1).


G = 9.81


def _object_frame(trial: hhi.SimulatedTrial, k: str) -> tuple[np.ndarray, np.ndarray]:
    """Object-frame force and total torque of partner k, from the torque stage (eq. 2.1)."""
    t = torque_table(trial.data, trial.meta["sensors"], partners=(k,))
    return (t[[f"F_{k}_{a}" for a in "xyz"]].to_numpy(),
            t[[f"tau_{k}_{a}" for a in "xyz"]].to_numpy())


def _shared(dyad: dict, **kw) -> dict:
    d = copy.deepcopy(dyad)
    d["shared"].update(kw)
    return d


@pytest.fixture(scope="module")
def sc5(cfg, dyad) -> hhi.SimulatedTrial:
    return hhi.simulate_trial(with_mode(cfg, "subject_yields"), dyad, "Sc5", "t05", "s01", 5)


# ----------------------------------------------------------------------------- issue 13
def _hold_window(tr: hhi.SimulatedTrial) -> np.ndarray:
    t = tr.data["time"].to_numpy()
    lift_end = t[np.argmax(tr.data["pos_x"].to_numpy() > 0.12)]
    return (t > lift_end + 1.5) & (t < lift_end + 3.5)


def test_sidecar_expected_behaviours_come_from_table_2_1_not_the_config(cfg, dyad):
    """The twin reads Table 2.1 from hapsal.protocol only: a config whose scenarios carry
    no (or a wrong) ``expected`` column gives the same sidecar; a scenario of one's own
    anticipates nothing."""
    def edit(c: dict) -> None:
        for spec in c["scenarios"].values():
            spec.pop("expected", None)
        c["scenarios"]["Sc4"] = {"experimenter": ["U", "D"]}  # short script, Table 2.1 name
        c["scenarios"]["Sc4"]["expected"] = ["HT"]  # a wrong column is ignored

    c = edited(with_scenario(cfg, ["U", "D"], ["U", "D"], settle_after_end_s=0.2), edit)
    assert c.scenarios["Sc4"].experimenter == ["U", "D"]
    assert hhi.simulate_trial(c, dyad, "Sc4", "t", "s", 1).meta["twin"][
        "expected_behaviours"] == ["CR", "HT", "CT"]
    assert hhi.simulate_trial(c, dyad, "Test", "t", "s", 1).meta["twin"][
        "expected_behaviours"] == []


def test_static_hold_mid_air_carries_the_weight(cfg, dyad):
    """Both hold still mid-air: object static, sensors carry weight minus handle masses."""
    c = with_scenario(cfg, ["U", "-", "D"], ["U", "-", "D"])
    tr = hhi.simulate_trial(c, dyad, "Test", "t", "s", 3)
    t = tr.data["time"].to_numpy()
    lift_end = t[np.argmax(tr.data["pos_x"].to_numpy() > 0.14)]
    win = (t > lift_end + 1.5) & (t < lift_end + 3.5)
    pos = tr.data.loc[win, ["pos_x", "pos_y", "pos_z"]].to_numpy()
    assert np.all(pos.std(axis=0) < 0.003)  # camera noise is 1 mm
    speed = np.polyfit(t[win] - t[win][0], pos, 1)[0]  # drift velocity per axis
    assert np.all(np.abs(speed) < 0.005)
    assert pos[:, 0].mean() == pytest.approx(cfg.task.lift_height_m, abs=0.02)
    F_E, tau_E = _object_frame(tr, "E")
    F_S, tau_S = _object_frame(tr, "S")
    o = cfg.object
    m_tool = o.handle_mass_kg + o.sensor_outboard_fraction * o.sensor_mass_kg
    m_total = o.body_mass_kg + 2 * (o.handle_mass_kg + o.sensor_mass_kg)
    Fx_sum = (F_E[win, 0] + F_S[win, 0]).mean()
    assert Fx_sum == pytest.approx((m_total - 2 * m_tool) * G, abs=0.4)
    # lifting torques about y cancel (Section 2.2: tau_SUM_y ~ 0), each is large
    assert abs(tau_E[win, 1].mean()) > 1.5 and abs(tau_S[win, 1].mean()) > 1.5
    assert abs((tau_E[win, 1] + tau_S[win, 1]).mean()) < 0.2
    assert tr.truth.empty  # nobody moves anything: no interaction behaviour


def test_conflicting_translation_opposing_forces(cfg, dyad):
    """S wants to go to the red target (object +y), E holds: opposing F_y, little motion."""
    c = with_scenario(cfg, ["U", "-", "D"], ["U", "T_y+@red", "D"])
    tr = hhi.simulate_trial(c, dyad, "Test", "t", "s", 4)
    assert list(tr.truth["behaviour"]) == ["CT"]
    seg = tr.truth.iloc[0]
    t = tr.data["time"].to_numpy()
    m = (t >= seg.t_start + 0.5) & (t <= seg.t_end)
    F_E, _ = _object_frame(tr, "E")
    F_S, _ = _object_frame(tr, "S")
    assert F_S[m, 1].mean() > 4.0 and F_E[m, 1].mean() < -4.0
    lifted = tr.data["pos_x"].to_numpy() > 0.1
    assert np.abs(tr.data["pos_y"].to_numpy()[lifted]).max() < 0.05
    assert tr.meta["twin"]["subject_yields"] == 1


def test_harmonious_sc5_reaches_targets(cfg, sc5):
    assert list(sc5.truth["behaviour"]) == ["HR", "HT", "HT", "HR"]
    red = np.array(sc5.meta["twin"]["targets_world_yz_m"]["red"])
    black = np.array(sc5.meta["twin"]["targets_world_yz_m"]["black"])
    t = sc5.data["time"].to_numpy()
    yz = sc5.data[["pos_y", "pos_z"]].to_numpy()
    ht1, ht2 = sc5.truth.iloc[1], sc5.truth.iloc[2]
    at_red = (t > ht1.t_end) & (t < ht2.t_start)
    assert np.linalg.norm(yz[at_red].mean(axis=0) - red) < 0.05
    assert np.linalg.norm(yz[-1] - black) < 0.05
    rot = sc5.data["rot_x"].to_numpy()
    # the self-chosen rotation amplitude scales with the dyad (Table 2.1 nominal: 90 deg)
    amp = sc5.meta["twin"]["amplitude_factor"]
    assert np.degrees(rot[at_red].mean()) == pytest.approx(90.0 * amp, abs=10.0)
    assert abs(np.degrees(rot[-1])) < 10.0
    assert sc5.data["pos_x"].iloc[-1] == pytest.approx(0.0, abs=0.01)  # put down
    assert sc5.meta["twin"]["subject_yields"] == 0


def test_table_layout_and_truth_within_trial(cfg, sc5):
    d = sc5.data
    assert list(d.columns) == ["time", *[f"{k}_{a}" for k in "ES" for a in (
        "Fx", "Fy", "Fz", "Tx", "Ty", "Tz")], "pos_x", "pos_y", "pos_z", "rot_x", "rot_y",
        "rot_z"]
    assert all(d[c].dtype == np.float64 for c in d.columns)
    assert d["time"].iloc[0] == 0.0 and np.allclose(np.diff(d["time"]), 1e-3)
    assert sc5.meta["sample_rate_hz"] == 1000 and sc5.meta["beeps_s"] == [0.0, 5.0]
    assert set(sc5.meta["sensors"]) == {"E", "S"}
    meta = json.loads(json.dumps(sc5.meta))  # the sidecar must be plain JSON
    assert meta["study"] == "hhi" and meta["source"] == "simulated" and meta["seed"] == 5
    assert meta["units"]["E_Tx"] == "N*m" and meta["camera_rate_hz"] == 25
    # camera: pose columns are zero-order held at 25 Hz
    changes = np.count_nonzero(np.diff(d["pos_y"].to_numpy()))
    assert changes <= d["time"].iloc[-1] * 25 + 1
    # quantisation of the F/T channels (1/100 N)
    assert np.allclose(np.round(d["E_Fx"] / 0.01) * 0.01, d["E_Fx"], atol=1e-9)
    tr = sc5.truth
    assert set(tr["behaviour"]) <= {"HT", "CT", "HR", "CR"}
    assert (tr["t_start"] >= 0).all() and (tr["t_end"] <= d["time"].iloc[-1] + 1e-3).all()
    assert (tr["t_end"] - tr["t_start"] >= cfg.truth.min_segment_s).all()
    assert (tr["t_start"] >= sc5.meta["beeps_s"][1]).all()  # nothing before the start beep


def test_sc4_conflicts_then_harmony(cfg, dyad):
    tr = hhi.simulate_trial(with_mode(cfg, "subject_yields"), dyad, "Sc4", "t04", "s01", 9)
    assert list(tr.truth["behaviour"]) == ["CR", "HT", "CT"]
    t = tr.data["time"].to_numpy()
    cr = tr.truth.iloc[0]
    m = (t >= cr.t_start + 0.5) & (t <= cr.t_end)
    _, tau_E = _object_frame(tr, "E")
    _, tau_S = _object_frame(tr, "S")
    # opposing yaw torques, little net torque, only a small rotation
    assert np.sign(tau_E[m, 0].mean()) == -np.sign(tau_S[m, 0].mean())
    assert abs((tau_E[m, 0] + tau_S[m, 0]).mean()) < 0.3 * abs(tau_S[m, 0].mean())
    assert np.degrees(np.abs(tr.data["rot_x"].to_numpy()[m]).max()) < 15.0


def test_determinism_same_seed_same_bytes(cfg, dyad):
    a = hhi.simulate_trial(cfg, dyad, "Sc1", "t01", "s01", 21)
    b = hhi.simulate_trial(cfg, dyad, "Sc1", "t01", "s01", 21)
    assert a.data.to_numpy().tobytes() == b.data.to_numpy().tobytes()
    pd.testing.assert_frame_equal(a.truth, b.truth)
    assert a.meta == b.meta


def test_bad_inputs_raise_value_error(cfg, dyad, tmp_path):
    import yaml

    with pytest.raises(ValueError, match="Sc7"):
        hhi.simulate_trial(cfg, dyad, "Sc7", "t", "s", 1)
    bad = copy.deepcopy(cfg.as_dict())
    del bad["table"]["stiffness_n_per_m"]
    # a hand call's boundary, the file reader, gives the schema's one-line error
    path = tmp_path / "twin_hhi.yaml"
    path.write_text(yaml.safe_dump({"twin_hhi": bad}))
    with pytest.raises(ConfigError, match=rf"^{path}: twin_hhi\.table\b.*"
                                          r"stiffness_n_per_m.*Fix: [^\n]*$"):
        hhi.load_config(path)


def test_simulate_subject_does_not_validate_its_section_again(cfg, monkeypatch):
    """The section is checked once at the boundary (CLI, load_config); the twin takes it as
    validated, so a schema run inside simulate_subject is an error here."""
    import hapsal.config

    def no_schema(*args, **kwargs):
        raise AssertionError("simulate_subject ran the schema again")

    monkeypatch.setattr(hapsal.config, "_check", no_schema)
    short = edited(cfg, max_duration_s=1.0)
    (sim,) = hhi.simulate_subject(short, "s", 3, [("T01", "Sc1")])
    # samples t = 0, 1 ms, ..., 1 s: the 1 s cap at 1 kHz, both ends included
    assert sim.meta["trial"] == "T01" and len(sim.data) == 1001
    assert sim.data["time"].iloc[-1] == 1.0


@pytest.mark.parametrize(("match", "edit"), [
    # cross-field rules the schema cannot state stay in the twin, each one line with a fix
    (r"'dyad\.subject\.yield_time_s': min 3 > max 1\. Fix:",
     lambda c: c["dyad"]["subject"]["yield_time_s"].update(min=3.0, max=1.0)),
    (r"'beeps_s' = \[5\.0, 5\.0\].*Fix:", lambda c: c.update(beeps_s=[5.0, 5.0])),
    (r"'sensors\.E\.rotation_sensor_to_object' is not a proper rotation\. Fix:",
     lambda c: c["sensors"]["E"].update(rotation_sensor_to_object=[[1, 0, 0], [0, 1, 0],
                                                                   [0, 0, -1]])),
    (r"'object\.grip_m': E and S grip at the same point\. Fix:",
     lambda c: c["object"]["grip_m"].update(S=list(c["object"]["grip_m"]["E"]))),
    (r"scenarios\.Sc1\.experimenter: unknown world target 'green'\. Fix: use red or black",
     lambda c: c["scenarios"]["Sc1"].update(experimenter=["U", "T_y+@green", "D"])),
    (r"task\.subject_script: 'task\.d_far_m' is None, not a distance >= 0\. Fix:",
     lambda c: c["task"].update(subject_script=["U", "T_y+:d_far_m", "D"])),
    (r"'task\.subject_script' is \[.*not a distance >= 0\. Fix:",
     lambda c: c["task"].update(subject_script=["U", "T_y+:subject_script", "D"])),
    (r"'conflict\.resolution_probabilities' sum to 0\.9\. Fix:",
     lambda c: c["conflict"].update(resolution_probabilities={
         "subject_yields": 0.5, "compromise": 0.2, "hold_weakens": 0.2})),
])
def test_cross_field_rules_stay_in_the_twin(cfg, dyad, match, edit):
    bad = copy.deepcopy(cfg.as_dict())
    edit(bad)
    validate_section("twin_hhi", bad)  # the schema accepts it ...
    bad["max_duration_s"] = 1.0  # (fail fast if it did not raise)
    with pytest.raises(ValueError, match=match) as err:  # ... the twin does not
        hhi.simulate_subject(typed("twin_hhi", bad, "test"), "s", 3, [("t", "Sc1")])
    assert "\n" not in str(err.value)


def test_internal_force_opposes_without_net_motion(cfg, dyad):
    """A squeeze of f = 8 N (constant) during a static hold: each partner's force along the
    grasp axis z changes by -+f, their sum by nothing, and the object does not move."""
    c = edited(with_scenario(cfg, ["U", "-", "D"], ["U", "-", "D"]),
               lambda d: d["internal_force"].update(within_trial_sd_N=0.0))
    f = 8.0
    free = hhi.simulate_trial(c, _shared(dyad, internal_force_N=0.0), "Test", "t", "s", 3)
    sq = hhi.simulate_trial(c, _shared(dyad, internal_force_N=f), "Test", "t", "s", 3)
    win = _hold_window(sq)
    F_E, tau_E = _object_frame(sq, "E")
    F_S, tau_S = _object_frame(sq, "S")
    F_E0, tau_E0 = _object_frame(free, "E")
    F_S0, tau_S0 = _object_frame(free, "S")
    # E's handle is at +z, S's at -z: a squeeze pushes E's side toward -z, S's toward +z
    assert (F_E[win, 2] - F_E0[win, 2]).mean() == pytest.approx(-f, abs=0.05)
    assert (F_S[win, 2] - F_S0[win, 2]).mean() == pytest.approx(f, abs=0.05)
    assert F_E[win, 2].mean() < -f + 1.0 and F_S[win, 2].mean() > f - 1.0
    assert abs((F_E[win, 2] + F_S[win, 2]).mean()) < 1.0  # no net force along the axis
    # grip 3 cm above the sensor: each total torque about y moves by 0.03 m * f, the sum by 0
    assert (tau_E[win, 1] - tau_E0[win, 1]).mean() == pytest.approx(0.03 * f, abs=0.01)
    assert (tau_S[win, 1] - tau_S0[win, 1]).mean() == pytest.approx(-0.03 * f, abs=0.01)
    # the object moves exactly as without the squeeze (same seed, same camera noise)
    pose = ["pos_x", "pos_y", "pos_z", "rot_x", "rot_y", "rot_z"]
    assert np.abs(sq.data[pose].to_numpy() - free.data[pose].to_numpy()).max() < 1e-4
    t = sq.data["time"].to_numpy()[win]
    speed = np.polyfit(t - t[0], sq.data.loc[win, ["pos_y", "pos_z"]].to_numpy(), 1)[0]
    assert np.all(np.abs(speed) < 0.005)


def test_compromise_rotation_ends_at_intermediate_yaw(cfg, dyad):
    """S wants R_x+ (90 deg), E holds at 0 deg: both give way part-way; the object ends strictly
    between the two partners' targets and nobody yields."""
    c = with_scenario(cfg, ["U", "-", "D"], ["U", "R_x+", "D"], mode="compromise")
    tr = hhi.simulate_trial(c, _shared(dyad, amplitude_factor=1.0), "Test", "t", "s", 4)
    yaw = np.degrees(tr.data["rot_x"].to_numpy())
    target = cfg.task.rotation_deg
    assert 0.2 * target < yaw[-1] < 0.8 * target
    assert tr.meta["twin"]["subject_yields"] == 0
    assert tr.meta["twin"]["experimenter_gives_in"] == 0
    assert tr.meta["twin"]["conflict_mode"] == "compromise"


def test_compromise_translation_ends_between_targets(cfg, dyad):
    c = with_scenario(cfg, ["U", "-", "D"], ["U", "T_y+@red", "D"], mode="compromise")
    tr = hhi.simulate_trial(c, dyad, "Test", "t", "s", 4)
    y = tr.data["pos_y"].to_numpy()
    d_red = cfg.task.d_red_m  # E holds at y = 0, S's red target is at y = d_red
    assert 0.2 * d_red < y[-1] < 0.8 * d_red
    assert abs(tr.data["pos_z"].iloc[-1]) < 0.05
    assert tr.meta["twin"]["subject_yields"] == 0


def test_weakening_hold_ends_with_experimenter_displaced(cfg, dyad):
    """E holds at y = 0 but its hold decays: S carries the object to red, E gives in."""
    c = with_scenario(cfg, ["U", "-", "D"], ["U", "T_y+@red", "D"], mode="hold_weakens")
    tr = hhi.simulate_trial(c, dyad, "Test", "t", "s", 4)
    red = np.array(tr.meta["twin"]["targets_world_yz_m"]["red"])
    yz = tr.data[["pos_y", "pos_z"]].to_numpy()
    assert np.linalg.norm(yz[-1] - red) < 0.06
    # the experimenter's grip went with the object: displaced by ~d_red from its hold pose
    assert np.linalg.norm(yz[-1]) > 0.8 * cfg.task.d_red_m
    assert tr.meta["twin"]["experimenter_gives_in"] == 1
    assert tr.meta["twin"]["subject_yields"] == 0
    # same dyad and seed, subject_yields: the hold stands and the object stays near y = 0
    st = hhi.simulate_trial(with_mode(c, "subject_yields"), dyad, "Test", "t", "s", 4)
    assert np.abs(st.data["pos_y"].to_numpy()).max() < 0.05


@pytest.mark.parametrize("yield_time_s", [0.6, 1.0])
def test_a_weakening_hold_does_not_give_in_once_the_subject_has_yielded(cfg, dyad,
                                                                        yield_time_s):
    """The subject twists (R_x+) against E's hold, whose decay (1 s) outlasts the subject's
    yield time: the subject yields first, the object turns back toward E's hold, and E,
    feeling no push, holds firmly. Before the fix E gave in to that return movement, both
    partners followed, nobody held the pose, and the trial ran into the 60-s cap (variant
    003 of the shipped twin_sensitivity design, dyad S12, Sc2: a 45-s stalemate)."""
    c = with_scenario(cfg, ["U", "-", "D"], ["U", "R_x+", "D"], mode="hold_weakens")
    c = edited(c, lambda d: d["conflict"].update(hold_decay_time_s=1.0))
    dy = copy.deepcopy(dyad)
    dy["subject"]["yield_time_s"] = yield_time_s
    tr = hhi.simulate_trial(c, dy, "Test", "t", "s", 4)
    tw = tr.meta["twin"]
    assert tw["ended"] == "script" and tw["duration_s"] < 20.0
    assert (tw["subject_yields"], tw["experimenter_gives_in"]) == (1, 0)
    # E held firmly: the object ends near E's hold yaw, not at the subject's quarter turn
    assert abs(tr.data["rot_x"].iloc[-1]) < 0.35


def test_same_seed_same_parquet_bytes(cfg, dyad, tmp_path):
    from hapsal.io.atomic import write_parquet

    paths = []
    for k in range(2):
        tr = hhi.simulate_trial(cfg, dyad, "Sc4", "t04", "s01", 17)
        paths.append(write_parquet(tr.data, tmp_path / f"run{k}.parquet"))
    assert paths[0].read_bytes() == paths[1].read_bytes()
    other = hhi.simulate_trial(cfg, dyad, "Sc4", "t04", "s01", 18)
    assert not other.data.equals(tr.data)


def test_yaw_past_180_deg_is_tracked_continuously(cfg, dyad):
    """Two quarter turns in a row (as after a given-in hold, then the experimenter's own R_x+):
    the agents perceive the yaw continuously, so the second turn ends at 180 deg and the
    trial ends by its script, not at the time cap."""
    c = with_scenario(cfg, ["U", "R_x+", "R_x+", "D"], ["U", "R_x+", "R_x+", "D"])
    tr = hhi.simulate_trial(c, _shared(dyad, amplitude_factor=1.0), "Test", "t", "s", 6)
    assert tr.meta["twin"]["ended"] == "script"
    yaw = np.unwrap(tr.data["rot_x"].to_numpy())
    assert np.degrees(yaw[-1]) == pytest.approx(2 * cfg.task.rotation_deg, abs=12.0)
    assert list(tr.truth["behaviour"]) == ["HR", "HR"]


def test_hold_ends_when_the_partner_lets_go(cfg, dyad):
    """S puts its side down and lets go while E still holds: E feels the whole weight, ends its
    hold and puts the object down too (before: a tilted object kept E's felt force above the
    'partner quiet' level and the trial ran to the time cap)."""
    c = with_scenario(cfg, ["U", "-", "D"], ["U", "D"])
    tr = hhi.simulate_trial(c, dyad, "Test", "t", "s", 8)
    assert tr.meta["twin"]["ended"] == "script"
    assert tr.meta["twin"]["duration_s"] < 0.5 * cfg.max_duration_s
    assert tr.data["pos_x"].iloc[-1] == pytest.approx(0.0, abs=0.01)  # both sides down


def test_simulated_truth_conflicts_stay_where_the_object_does_not_move_considerably(cfg):
    """A compromise trial (Sc4: the subject turns and translates against the experimenter's
    holds): with the default paper-faithful truth no CT (CR) segment lets the noise-free
    object leave 0.08 m (0.31 rad) around its pose at the segment's start (read at the
    intention samples the truth uses), while the intention-only truth of the same run has
    a conflict that does; the pose rows reach the truth aligned with the intentions."""
    from hapsal.twin.hhi.loop import prepare, run_compiled
    from hapsal.twin.hhi.simulate import finish_trial

    c = with_mode(cfg, "compromise")
    assert c.truth.conflict_requires_static is True
    setup = prepare(c, hhi.draw_dyad(c, 1002), "Sc4", 11)
    res = run_compiled(setup)
    dec, fs = setup.dec, setup.fs
    pose = res.log[::dec]
    yaw = np.unwrap(np.arctan2(-pose[:, 5], pose[:, 8]))

    def excursions(truth: pd.DataFrame) -> list[float]:
        out = []
        for r in truth.itertuples():
            if r.behaviour not in ("CT", "CR"):
                continue
            a, b = int(round(r.t_start * fs / dec)), int(round(r.t_end * fs / dec))
            if r.behaviour == "CT":
                e = np.hypot(*(pose[a:b, 10:12] - pose[a, 10:12]).T).max() / 0.08
            else:
                e = np.abs(yaw[a:b] - yaw[a]).max() / 0.31
            out.append(float(e))
        return out

    new = finish_trial(setup, res, "Sc4", "T01", "S99", 11).truth
    old_cfg = edited(c, lambda d: d["truth"].update(conflict_requires_static=False))
    old = hhi._truth(old_cfg, res.intents, res.n_out / fs)
    assert excursions(new) and max(excursions(new)) <= 1.0
    assert max(excursions(old)) > 1.0


def test_a_key_the_rule_did_not_pass_is_an_error_naming_it(cfg):
    """The twin reads its section by attribute (issue 24): a key missing from the rule's
    ``--params-json`` is a ConfigError naming it and the fix, not a silent default."""
    from hapsal.config_models import params_section

    passed = copy.deepcopy(cfg.as_dict())
    del passed["agents"]["tremor_cutoff_hz"]
    twin = params_section("twin_hhi", passed)  # what `hapsal simulate-hhi` receives
    with pytest.raises(ConfigError, match=(
            r"^--params-json: twin_hhi\.agents\.tremor_cutoff_hz: not passed by the rule\. "
            r"Fix: add 'agents\.tremor_cutoff_hz' to the rule's stage_params\('twin_hhi'")):
        hhi.simulate_subject(twin, "s", 3, [("T01", "Sc1")])
