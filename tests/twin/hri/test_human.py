"""The simulated pHRI human sheds effort when the partner carries the motion (issue 21 pt 3).

Same subject, same plan, same noise seed: a follower robot (C1) against a proactive one
(C3_oracle, which turns proactive once the force direction settles).  In the second after
the hand-over the helped human must push less, and its feed-forward must decay; with the
earlier model (``adaptation_lag: accepted_plan``) the decay is capped at a third of the rate
of growth, so it must be slower there.
"""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pytest
import yaml
from twin_data import hri_config

from hapsal.config import load_workflow_config
from hapsal.twin import hri
from hapsal.twin.hri import loop
from hapsal.twin.hri.human import SimulatedHuman
from hapsal.twin.hri.plans import target_xy
from hapsal.twin.hri.subject import draw_subject

RAW = load_workflow_config()["twin_hri"]
CFG = hri_config(RAW)
FS = CFG.sample_rate_hz


def _subject(cfg, seed, feedforward=None):
    subj = dict(draw_subject(cfg, seed))
    subj.update(force_noise_N=0.0, wrist_torque_noise_Nm=0.0)
    if feedforward is not None:  # a human that starts the trial expecting to push (N s/m)
        subj["feedforward_Ns_m"] = feedforward
    return subj


def _run(cfg, subj, policy):
    data, _, info = loop._simulate(cfg, subj, ["B", "B"], None, policy, None, seed=99)
    # handle sensor H is aligned with the object frame (twin_hri.sensors.H): |F_H| in xy
    info["F_H_xy"] = data[["H_Fx", "H_Fy"]].to_numpy()
    return info


@pytest.mark.parametrize("seed", [3001, 3002])
def test_human_pushes_less_in_the_second_after_the_hand_over(seed):
    subj = _subject(CFG, seed, feedforward=30.0)
    helped = _run(CFG, subj, "oracle")
    passive = _run(CFG, subj, "follower")
    k = int(round(helped["events"]["robot_proactive_s"][0] * FS))
    w = slice(k, k + int(FS))                           # the second after the hand-over
    hh, hp = helped["human"], passive["human"]
    # the plan is the same until the hand-over (same subject, plan, noise; the robot only
    # starts to differ then), so the comparison is at the same plan phase
    np.testing.assert_array_equal(hh.c_log[:k], hp.c_log[:k])
    f_help = float(np.mean(np.hypot(*helped["F_H_xy"][w].T)))
    f_pass = float(np.mean(np.hypot(*passive["F_H_xy"][w].T)))
    assert f_help < 0.8 * f_pass
    # the feed-forward decays while the robot carries the object
    assert hh.c_log[w.stop] < hh.c_log[k] - 1.0


def test_feed_forward_decays_faster_than_the_earlier_capped_model():
    subj = _subject(CFG, 3001, feedforward=30.0)
    old_raw = copy.deepcopy(RAW)
    old_raw["human"]["adaptation_lag"] = "accepted_plan"
    old_cfg = hri_config(old_raw)
    new, old = _run(CFG, subj, "oracle"), _run(old_cfg, subj, "oracle")
    drops = []
    for info in (new, old):
        k = int(round(info["events"]["robot_proactive_s"][0] * FS))
        c = info["human"].c_log
        drops.append(c[k] - c[k + int(FS)])
    assert drops[0] > drops[1] + 1.0


def test_integral_acts_only_near_the_target():
    dt = 1.0 / FS
    subj = _subject(CFG, 3001)
    start = np.asarray(CFG.geometry.start, float)
    B = target_xy(CFG, "B")
    n = int(1.5 * FS)
    Q = np.tile(start, (n + 1, 1))                      # object held at the start (30 cm away)
    V = np.zeros((n + 1, 2))
    out = {}
    for ref in ("target", "plan"):
        raw = copy.deepcopy(RAW)
        raw["human"]["integral_zone_reference"] = ref
        h = SimulatedHuman(hri_config(raw), subj, start, [B, B], None, 10.0,
                           np.random.default_rng(0), n, dt, feedforward=0.0)
        for k in range(n):
            h.force(k, k * dt, Q, V, np.zeros(2))
        out[ref] = float(np.hypot(h.Ix, h.Iy))
    assert out["target"] == 0.0                          # 30 cm from B: never integrates
    assert out["plan"] > 0.0                             # earlier model: integrates early on
    # next to the target it does integrate
    near = np.tile(B - [0.03, 0.0], (n + 1, 1))
    h = SimulatedHuman(CFG, subj, near[0], [B, B], None, 10.0, np.random.default_rng(0), n, dt,
                       feedforward=0.0)
    for k in range(n):
        h.force(k, k * dt, near, V, np.zeros(2))
    assert np.hypot(h.Ix, h.Iy) > 0.0


def test_plan_starts_a_simple_reaction_after_the_start_and_a_visual_one_after_a_switch():
    """Force onset (docs/twin_phri.md): the plan starts ``start_reaction_s`` after the start
    message and is re-planned ``visual_reaction_s`` after the screen shows the new target;
    before the plan starts, the hand holding a still object at the start pushes nothing."""
    dt = 1.0 / FS
    subj = _subject(CFG, 3001)
    subj.update(start_reaction_s=0.2, visual_reaction_s=0.4)   # hand-picked, on the grid
    start = np.asarray(CFG.geometry.start, float)
    B, F = target_xy(CFG, "B"), target_xy(CFG, "F")
    n = int(2.0 * FS)
    Q = np.tile(start, (n + 1, 1))
    V = np.zeros((n + 1, 2))
    h = SimulatedHuman(CFG, subj, start, [B, F], 0.5, 1.0, np.random.default_rng(0), n, dt,
                       feedforward=0.0)
    planned, intent, fx = [], [], []
    for k in range(n):
        h.update_screen(k * dt, Q[k])        # the object never moves: the 1-s timeout switches
        F_k, _ = h.force(k, k * dt, Q, V, np.zeros(2))
        planned.append(h.planned)
        intent.append(h.intent)
        fx.append(F_k[0])
    first_plan = planned.index(True)
    assert first_plan == int(np.ceil(0.2 * FS - 1e-9))          # first sample with t >= 0.2 s
    assert h.t_screen == pytest.approx(1.0, abs=dt)
    first_switch = intent.index(1)
    assert first_switch * dt >= h.t_screen + 0.4 - 1e-9
    assert (first_switch - 1) * dt < h.t_screen + 0.4
    # no voluntary or intrinsic force before the plan (noise off, object at rest, no prior)
    assert np.all(np.asarray(fx[:first_plan]) == 0.0)
    assert fx[first_plan + int(0.3 * FS)] > 0.0                 # pushing toward B (+x) after


def test_start_reaction_is_drawn_last_so_the_other_draws_keep_their_values():
    from hapsal.twin.hri.human import HUMAN_PARAMS, draw_parameters

    assert HUMAN_PARAMS[-1] == "start_reaction_s"
    raw = copy.deepcopy(RAW)
    p1 = draw_parameters(hri_config(raw), 3001)
    raw["human"]["start_reaction_s"] = {"mean": 0.5, "sd": 0.0, "min": 0.1, "max": 1.0}
    p2 = draw_parameters(hri_config(raw), 3001)
    assert p2["start_reaction_s"] == 0.5
    assert {k: v for k, v in p1.items() if k != "start_reaction_s"} == \
        {k: v for k, v in p2.items() if k != "start_reaction_s"}
    # the configured distribution's clip holds
    lo, hi = CFG.human.start_reaction_s.min, CFG.human.start_reaction_s.max
    assert all(lo <= draw_parameters(CFG, s)["start_reaction_s"] <= hi for s in range(50))


# ------------------------------------------------------------------------------------------
# pHRI digital twin (Chapter 3): sanity of the dynamics, conditions, plans, determinism.

CFG_2 = hri_config(yaml.safe_load(
    (Path(__file__).resolve().parents[3] / "config/sections/twin_hri.yaml").read_text())[
        "twin_hri"])


B = np.array(CFG_2.geometry.targets.B)


def _quiet_subject(seed=7):
    subj = dict(hri.draw_subject(CFG_2, seed))
    subj.update(force_noise_N=0.0, wrist_torque_noise_Nm=0.0)
    return subj


def test_human_intrinsic_impedance_is_undelayed_voluntary_part_delayed():
    from hapsal.twin.hri.human import SimulatedHuman

    subj = _quiet_subject()
    dt = 1.0 / CFG_2.sample_rate_hz
    start = np.array(CFG_2.geometry.start)
    n = 200

    def human():
        return SimulatedHuman(CFG_2, subj, start, [B, B], None, 10.0, np.random.default_rng(0),
                              n, dt, feedforward=10.0)

    Q = np.tile(start, (n + 1, 1))
    V = np.zeros((n + 1, 2))
    a, b = human(), human()
    k0 = int(0.8 / dt)                                    # plan started (reaction < 0.5 s)
    for k in range(k0):
        Fa, _ = a.force(k, k * dt, Q, V, np.zeros(2))
        Fb, _ = b.force(k, k * dt, Q, V, np.zeros(2))
    np.testing.assert_array_equal(Fa, Fb)
    Qb = Q.copy()
    Qb[k0] += [0.005, -0.003]                             # the hand is displaced *now*
    Fa, _ = a.force(k0, k0 * dt, Q, V, np.zeros(2))
    Fb, _ = b.force(k0, k0 * dt, Qb, V, np.zeros(2))
    # same sample: only the intrinsic spring sees it (the delayed loop has not yet)
    np.testing.assert_allclose(Fb[:2] - Fa[:2], -subj["stiffness_N_m"] * np.array([0.005, -0.003]),
                               rtol=1e-9)
    # the arm's inertia: accelerating the object forward pulls the handle back by m_arm a
    c = human()
    for k in range(k0):
        c.force(k, k * dt, Q, V, np.zeros(2))
    Fc, _ = c.force(k0, k0 * dt, Q, V, np.array([0.4, 0.0]))
    assert Fc[0] - Fa[0] == pytest.approx(-subj["arm_mass_kg"] * 0.4, rel=1e-9)
