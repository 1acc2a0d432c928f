"""Tests of ``hapsal.twin.hri.loop`` (src/hapsal/twin/hri/loop.py), by behaviour."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml
from twin_data import hri_config

from hapsal.hri.online import OnlineClassifier
from hapsal.torque.summation import torque_table
from hapsal.twin import hri

# ------------------------------------------------------------------------------------------
# ``hapsal.protocol`` holds Tables 2.1 and 3.1, the behaviour codes and the feature-set
# names once; everything else reads them from there (issue 14).

def test_twin_hri_columns_are_the_canonical_raw_columns():
    from hapsal.io.schema import CANONICAL_UNITS, required_columns
    from hapsal.twin.hri.loop import _UNITS, CTRL_COLUMNS, DATA_COLUMNS

    assert DATA_COLUMNS == (*required_columns("hri"), *CTRL_COLUMNS)
    assert DATA_COLUMNS[:3] == ("time", "H_Fx", "H_Fy") and DATA_COLUMNS[13] == "pos_x"
    assert {c: _UNITS[c] for c in required_columns("hri")} == {
        c: CANONICAL_UNITS[c] for c in required_columns("hri")}
    assert _UNITS["R_Tz"] == "N*m" and _UNITS["rot_z"] == "rad"



# ------------------------------------------------------------------------------------------
# pHRI digital twin (Chapter 3): sanity of the dynamics, conditions, plans, determinism.

RAW = yaml.safe_load((Path(__file__).resolve().parents[3] / "config/sections/twin_hri.yaml")
                     .read_text())["twin_hri"]
CFG = hri_config(RAW)


B = np.array(CFG.geometry.targets.B)


E = np.array(CFG.geometry.targets.E)


SUBJ = hri.draw_subject(CFG, 7)


def _object_frame(trial, partner):
    """Object-frame force and total torque about the origin, from the torque stage."""
    t = torque_table(trial.data, trial.meta["sensors"], partners=(partner,))
    return (t[[f"F_{partner}_{a}" for a in "xyz"]].to_numpy(),
            t[[f"tau_{partner}_{a}" for a in "xyz"]].to_numpy())


class _Const:
    def __init__(self, label):
        self.label = label

    def predict_one(self, x):
        return self.label


def _quiet_subject(seed=7):
    subj = dict(hri.draw_subject(CFG, seed))
    subj.update(force_noise_N=0.0, wrist_torque_noise_Nm=0.0)
    return subj


def test_c1_es1_human_reaches_b_and_parks():
    tr = hri.simulate_validation_trial(CFG, SUBJ, "ES1", "C1", "V01", "S07", seed=11)
    d = tr.data
    assert tuple(d.columns) == hri.DATA_COLUMNS
    assert tr.meta["parked"] and tr.meta["study"] == "hri" and tr.meta["condition"] == "C1"
    tail = d[d.time >= d.time.iloc[-1] - CFG.park_wait_s + 0.02]
    dist = np.hypot(tail.pos_x - B[0], tail.pos_y - B[1])
    assert dist.max() < CFG.geometry.target_tolerance_m
    assert (d.ctrl_mode == 0).all() and (d.ctrl_fatt_x == 0).all() and (d.ctrl_raw_pred == 0).all()
    assert list(tr.truth.behaviour) == ["WH"]
    # follower: V_REF is the admittance of the human force alone, so it points like F_H
    F_H, _ = _object_frame(tr, "H")
    moving = np.hypot(d.ctrl_vref_x, d.ctrl_vref_y) > 0.05
    cos = (F_H[moving, 0] * d.ctrl_vref_x[moving] + F_H[moving, 1] * d.ctrl_vref_y[moving])
    assert np.mean(cos > 0) > 0.95


def test_c2_es2_opposing_forces_along_y_after_switch():
    tr = hri.simulate_validation_trial(CFG, SUBJ, "ES2", "C2", "V02", "S07", seed=12)
    d = tr.data
    t_sw = tr.meta["events"]["target_switch_s"]
    assert t_sw is not None and tr.meta["parked"]
    assert np.hypot(d.pos_x.iloc[-1] - E[0], d.pos_y.iloc[-1] - E[1]) < 0.02
    F_H, _ = _object_frame(tr, "H")
    F_R, _ = _object_frame(tr, "R")
    after = (d.time > t_sw + 1.0).to_numpy()
    assert F_H[after, 1].mean() < -3.0     # the human pulls towards E (negative y)
    assert F_R[after, 1].mean() > 3.0      # the robot, still driven towards B, resists
    assert (d.ctrl_fatt_y[after] > 0).mean() > 0.9
    assert "CD" in set(tr.truth.behaviour)
    assert (d.ctrl_mode == 1).all() and (d.ctrl_target_valid == 1).all()


def test_newton_euler_consistency_of_sensor_wrenches():
    tr = hri.simulate_training_trial(CFG, SUBJ, "TS9", "T01", "S07", seed=13)
    F_H, tau_H = _object_frame(tr, "H")
    F_R, tau_R = _object_frame(tr, "R")
    F_SUM, tau_SUM = F_H + F_R, tau_H + tau_R
    m = CFG.object.mass_kg
    # gravity is carried by the partners; xy net force is the (small) inertia m a
    assert F_SUM[:, 2].mean() == pytest.approx(m * 9.81, rel=0.01)
    assert np.abs(F_SUM[:, :2]).mean() < 0.2 * np.abs(F_H[:, :2]).mean()
    # tau_SUM = delta x m (a - g) = delta x F_SUM (up to sensor noise)
    delta = np.array(CFG.object.com_offset_m)
    resid = tau_SUM - np.cross(delta, F_SUM)
    assert np.sqrt(np.mean(resid**2)) < 0.03
    # delta_x x weight: a constant torque about y, far above the noise
    m_g_dx = CFG.object.mass_kg * 9.81 * delta[0]
    assert tau_SUM[:, 1].mean() == pytest.approx(-m_g_dx, rel=0.05)


def test_determinism_same_seed_same_bytes():
    a = hri.simulate_training_trial(CFG, SUBJ, "TS11", "T05", "S07", seed=21)
    b = hri.simulate_training_trial(CFG, SUBJ, "TS11", "T05", "S07", seed=21)
    c = hri.simulate_training_trial(CFG, SUBJ, "TS11", "T05", "S07", seed=22)
    assert a.data.to_numpy().tobytes() == b.data.to_numpy().tobytes()
    assert a.truth.equals(b.truth) and a.meta == b.meta
    assert a.data.shape != c.data.shape or not np.array_equal(a.data.to_numpy(),
                                                              c.data.to_numpy())
    assert hri.draw_subject(CFG, 7) == SUBJ


def test_training_truth_follows_table_3_1_intentions():
    # Training runs the online flow (3.2.1.1 / Fig. 3.2): the robot follows (truth WH) until
    # the human force direction settles, then pursues its Table 3.1 target for good.
    seq = {}
    for sc in ("TS1", "TS3", "TS6", "TS9", "TS11"):
        tr = hri.simulate_training_trial(CFG, SUBJ, sc, "T", "S07", seed=31)
        assert tr.meta["parked"]
        b = list(tr.truth.behaviour)
        seq[sc] = [x for i, x in enumerate(b) if i == 0 or b[i - 1] != x]
        ev = tr.meta["events"]
        (t_p,) = ev["robot_proactive_s"]              # exactly one hand-over, never back
        assert ev["robot_follower_s"] == [] and 0.3 < t_p < 2.0
        d = tr.data
        k = int(round(t_p * CFG.sample_rate_hz))
        assert (d.ctrl_mode.iloc[:k] == 0).all() and (d.ctrl_mode.iloc[k:] == 1).all()
        robot = np.array(getattr(CFG.geometry.targets, CFG.training.scenarios[sc].robot))
        np.testing.assert_array_equal(d[["ctrl_target_x", "ctrl_target_y"]].iloc[k:].to_numpy(),
                                      np.broadcast_to(robot, (len(d) - k, 2)))
        assert tr.truth.t_start.iloc[0] == 0.0 and tr.truth.behaviour.iloc[0] == "WH"
        assert tr.truth.t_end.iloc[0] >= t_p - 1e-9   # the follower phase is WH
    assert seq["TS1"] == ["WH"]
    assert seq["TS3"] == ["WH", "CD"]
    assert seq["TS6"] == ["WH", "CP"]
    assert seq["TS9"] == ["WH", "CD"]
    assert seq["TS11"] == ["WH", "CD", "WH", "CP"]


def test_sidecar_events():
    tr = hri.simulate_training_trial(CFG, SUBJ, "TS9", "T01", "S07", seed=41)
    ev = tr.meta["events"]
    assert set(ev) == {"start_s", "robot_proactive_s", "robot_follower_s", "target_switch_s",
                       "target_reached_s", "parked_s"}
    assert ev["start_s"] == 0.0 and tr.meta["parked"]
    assert ev["robot_proactive_s"][0] < ev["target_switch_s"] < ev["target_reached_s"]
    assert ev["parked_s"] == pytest.approx(ev["target_reached_s"] + CFG.park_wait_s)
    d = tr.data
    dt = 1.0 / CFG.sample_rate_hz
    assert ev["parked_s"] == pytest.approx(d.time.iloc[-1] + dt)
    F = np.array(CFG.geometry.targets.F)
    dist = np.hypot(d.pos_x - F[0], d.pos_y - F[1]).to_numpy()
    tol = CFG.geometry.target_tolerance_m
    k = int(round(ev["target_reached_s"] / dt))
    assert (dist[k:] < tol).all() and dist[k - 1] >= tol   # the stay that completed the wait
    c1 = hri.simulate_validation_trial(CFG, SUBJ, "ES1", "C1", "V01", "S07", seed=42)
    ev1 = c1.meta["events"]
    assert ev1["robot_proactive_s"] == [] and ev1["target_switch_s"] is None
    c2 = hri.simulate_validation_trial(CFG, SUBJ, "ES3", "C2", "V02", "S07", seed=43)
    assert c2.meta["events"]["robot_proactive_s"] == [0.0]
    capped = hri.simulate_validation_trial(hri_config({**RAW, "max_duration_s": 1.0}), SUBJ,
                                           "ES1", "C1", "V03", "S07", seed=42)
    ev = capped.meta["events"]
    assert not capped.meta["parked"] and ev["parked_s"] is None and ev["target_reached_s"] is None
    assert len(capped.data) == CFG.sample_rate_hz


def test_c3_with_scripted_classifiers():
    wh = hri.simulate_validation_trial(CFG, SUBJ, "ES1", "C3", "V03", "S07", seed=14,
                                       online_classifier=OnlineClassifier(_Const("WH")))
    d = wh.data
    k = int(np.flatnonzero(d.ctrl_mode.to_numpy() == 1)[0])
    assert k > 0 and (d.ctrl_mode.iloc[k:] == 1).all()          # proactive for good
    # the classifier starts on the sample after the target estimate
    assert (d.ctrl_raw_pred.iloc[:k + 1] == 0).all() and (d.ctrl_raw_pred.iloc[k + 1:] == 1).all()
    assert (d.ctrl_proc_pred.iloc[k + 20] == 1) and (d.ctrl_proc_pred.iloc[k + 19] == 0)
    tgt = d[["ctrl_target_x", "ctrl_target_y"]].iloc[k].to_numpy()
    assert np.hypot(*tgt) == pytest.approx(CFG.geometry.boundary_radius_m)
    assert np.hypot(*(tgt - B)) < 0.06
    cd = hri.simulate_validation_trial(CFG, SUBJ, "ES1", "C3", "V04", "S07", seed=14,
                                       online_classifier=OnlineClassifier(_Const("CD")))
    mode = cd.data.ctrl_mode.to_numpy()
    ups = np.flatnonzero(np.diff(mode) == 1)
    downs = np.flatnonzero(np.diff(mode) == -1)
    assert len(ups) >= 2 and len(downs) >= 1          # CD -> follower -> re-estimated
    j = int(downs[0]) + 1
    assert cd.data.ctrl_proc_pred.iloc[j] == 2 and cd.data.ctrl_proc_pred.iloc[j + 1] == 0
    ramp = int(round(CFG.controller.fatt_ramp_s * CFG.sample_rate_hz))
    fatt = np.hypot(cd.data.ctrl_fatt_x, cd.data.ctrl_fatt_y).to_numpy()
    assert fatt[j + ramp + 1] == 0.0 and fatt[j] > 0.0
    cp = hri.simulate_validation_trial(CFG, SUBJ, "ES1", "C3", "V05", "S07", seed=14,
                                       online_classifier=OnlineClassifier(_Const("CP")))
    assert (np.diff(cp.data.ctrl_mode.to_numpy()) == 1).sum() == 1  # no re-estimation
    with pytest.raises(ValueError, match="online_classifier"):
        hri.simulate_validation_trial(CFG, SUBJ, "ES1", "C3", "V", "S", seed=1)


def test_human_effort_drops_when_the_robot_helps():
    """Same subject, plan and noise: a passive follower (C1) vs a robot pulling toward the
    human's own target from the start (C2, ES1). A human that ignored the help would push as
    hard with help as without it; this one lets the robot carry the object and relaxes."""
    from hapsal.hri.task_metrics import trial_task_metrics

    for seed in (7, 8, 9):
        subj = hri.draw_subject(CFG, seed)
        out = {}
        for cond in ("C1", "C2"):
            tr = hri.simulate_validation_trial(CFG, subj, "ES1", cond, "V", "S", seed=99)
            assert tr.meta["parked"]
            out[cond] = trial_task_metrics(tr.data, tr.meta)
        assert out["C2"]["F_H_AVE"] < 0.6 * out["C1"]["F_H_AVE"]      # effort drops
        # power drops less than force: C2 moves the object faster (P = F . V). 0.8, not 0.6,
        # since the plan starts a simple reaction after the start (start_reaction_s): with
        # this noise seed the C1 human's feed-forward then builds up less, so the follower
        # trial's own power is lower (C2/C1: 0.64, 0.69, 0.34 for seeds 7-9; was 0.36, 0.27,
        # 0.26; docs/twin_phri.md). A human that ignored the help would exceed 1.
        assert out["C2"]["P_AVE"] < 0.8 * out["C1"]["P_AVE"]
        assert out["C2"]["TCT"] <= out["C1"]["TCT"] * 1.05              # and the task not slower
    # within a trial, same plan phase: after C3's hand-over (always-WH classifier) the human
    # pushes far less than in the same trial with a passive follower
    subj = _quiet_subject(8)
    helped = hri.simulate_validation_trial(CFG, subj, "ES1", "C3", "V", "S", seed=99,
                                           online_classifier=OnlineClassifier(_Const("WH")))
    passive = hri.simulate_validation_trial(CFG, subj, "ES1", "C1", "V", "S", seed=99)
    k = int(round(helped.meta["events"]["robot_proactive_s"][0] * CFG.sample_rate_hz))
    w = slice(k + 12, k + 125)                            # 0.1 s to 1.0 s after it
    f_help, f_pass = (np.hypot(*_object_frame(tr, "H")[0][w, :2].T).mean()
                      for tr in (helped, passive))
    assert f_help < 0.6 * f_pass


def test_object_frame_wrench_is_independent_of_the_sensor_mounting():
    """A non-symmetric sensor rotation (R != R^T) changes the logged sensor-frame columns but,
    through the torque stage, not the object-frame wrench: the twin logs R^T v and the
    torque stage applies R. A transposed rotation on either side breaks this."""
    import copy

    cfg = copy.deepcopy(RAW)
    rz90 = [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
    rzx = [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
    cfg["sensors"]["H"]["rotation_sensor_to_object"] = rz90
    cfg["sensors"]["R"]["rotation_sensor_to_object"] = rzx
    a = hri.simulate_training_trial(CFG, SUBJ, "TS9", "T01", "S07", seed=13)
    b = hri.simulate_training_trial(hri_config(cfg), SUBJ, "TS9", "T01", "S07", seed=13)
    assert b.meta["sensors"]["H"]["rotation_sensor_to_object"] == rz90
    assert not np.allclose(a.data["H_Fx"], b.data["H_Fx"])
    for K in "HR":
        Fa, ta = _object_frame(a, K)
        Fb, tb = _object_frame(b, K)
        np.testing.assert_allclose(Fb, Fa, atol=1e-9)
        np.testing.assert_allclose(tb, ta, atol=1e-9)
