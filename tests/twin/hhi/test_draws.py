"""Random draws of the pHHI twin (src/hapsal/twin/hhi/draws.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.signal import lfilter

from hapsal.config import load_workflow_config
from hapsal.config_models import ResolutionProbabilities, build, typed
from hapsal.twin import hhi
from hapsal.twin import variants as ts
from hapsal.twin.hhi.draws import ar1_filter


@pytest.mark.parametrize("a", [0.3, math.exp(-2 * math.pi * 8 / 1000), math.exp(-1 / 2000.0)])
def test_ar1_filter_equals_scipy_lfilter_bit_for_bit(a):
    """The twin's tremor and internal force used scipy.signal.lfilter; the compiled AR(1)
    must round the same (the raw bytes depend on it)."""
    rng = np.random.default_rng(1)
    x = rng.standard_normal((5000, 6))
    w = rng.standard_normal(5000)
    assert ar1_filter(1.0 - a, a, x).tobytes() == lfilter([1.0 - a], [1.0, -a], x,
                                                           axis=0).tobytes()
    assert ar1_filter(1.0, a, w).tobytes() == lfilter([1.0], [1.0, -a], w).tobytes()


def test_ar1_filter_hand_worked_impulse_response():
    y = ar1_filter(2.0, 0.5, np.array([1.0, 0.0, 0.0, 3.0]))
    assert y.tolist() == [2.0, 1.0, 0.5, 6.25]


def test_ar1_filter_rejects_a_3d_array_naming_the_fix():
    with pytest.raises(ValueError, match="3 dimensions. Fix:"):
        ar1_filter(1.0, 0.5, np.zeros((2, 2, 2)))


# ------------------------------------------------------------------------------------------
# Tests of the pHHI digital twin (Chapter 2, Sections 2.1.1-2.1.5, Table 2.1).


def test_internal_force_series_is_slow_ou():
    rng = np.random.default_rng(0)
    fs, tau, sd = 100.0, 2.0, 1.5
    x = hhi.internal_force_series(rng, 200_000, 4.0, sd, tau, fs)
    assert x.mean() == pytest.approx(4.0, abs=0.1)
    assert x.std() == pytest.approx(sd, rel=0.05)
    lag = int(tau * fs)  # OU autocorrelation at lag tau is exp(-1)
    r = np.corrcoef(x[:-lag], x[lag:])[0, 1]
    assert r == pytest.approx(np.exp(-1.0), abs=0.03)


def _probabilities(**p: float) -> ResolutionProbabilities:
    return build(ResolutionProbabilities, p, "twin_hhi.conflict.resolution_probabilities")


def test_conflict_mode_draws_follow_probabilities():
    probs = {"subject_yields": 0.6, "compromise": 0.1, "hold_weakens": 0.3}
    rng = np.random.default_rng(5)
    draws = [hhi.draw_conflict_mode(rng, _probabilities(**probs)) for _ in range(20_000)]
    for mode, p in probs.items():
        assert draws.count(mode) / len(draws) == pytest.approx(p, abs=0.015)
    one = _probabilities(subject_yields=0.0, compromise=1.0, hold_weakens=0.0)
    assert {hhi.draw_conflict_mode(rng, one) for _ in range(50)} == {"compromise"}
    with pytest.raises(ValueError, match="sum to 1"):
        hhi.draw_conflict_mode(rng, _probabilities(subject_yields=0.5, compromise=0.2,
                                                   hold_weakens=0.2))


def test_dyad_draws_pure_and_seed_dependent(cfg):
    a, b, c = hhi.draw_dyad(cfg, 1), hhi.draw_dyad(cfg, 1), hhi.draw_dyad(cfg, 2)
    assert a == b
    assert a["subject"]["stiffness_n_per_m"] != c["subject"]["stiffness_n_per_m"]
    assert a["subject"]["yield_time_s"] != c["subject"]["yield_time_s"]
    spec = cfg.dyad.subject.reaction_time_s
    for d in (a, c):
        assert spec.min <= d["subject"]["reaction_time_s"] <= spec.max
        assert len(d["experimenter"]["grip_torque_nm"]) == 3
    assert hhi.trial_seed(7, 0) != hhi.trial_seed(7, 1) and hhi.trial_seed(7, 3) == \
        hhi.trial_seed(7, 3)


def test_between_dyad_factors_have_configured_cv(cfg):
    shared = [hhi.draw_dyad(cfg, s)["shared"] for s in range(1500)]
    for key, cv_key in (("amplitude_factor", "amplitude_cv"), ("speed_factor", "speed_cv")):
        v = np.array([d[key] for d in shared])
        cv = getattr(cfg.dyad, cv_key)
        assert v.mean() == pytest.approx(1.0, abs=0.01)
        assert v.std() == pytest.approx(cv, rel=0.08)  # clipping at 2.5 sd removes ~2%
        assert v.min() >= 1 - 2.5 * cv and v.max() <= 1 + 2.5 * cv
    f = np.array([d["internal_force_N"] for d in shared])
    spec = cfg.internal_force.dyad_mean_N
    assert spec.min <= f.min() and f.max() <= spec.max
    # the new traits use their own stream: the partner draws are those of before issue 13
    # (the first draw of default_rng(seed) is still the experimenter's stiffness)
    spec = cfg.dyad.experimenter.stiffness_n_per_m
    z = np.random.default_rng(7).standard_normal()
    expected = float(np.clip(spec.mean + spec.sd * z, spec.min, spec.max))
    assert hhi.draw_dyad(cfg, 7)["experimenter"]["stiffness_n_per_m"] == expected
    assert {d["conflict_mode"] for d in shared} == {None}  # default: drawn per trial


# ------------------------------------------------------------------------------------------
# Twin sensitivity analysis (issue 13): drawing the variants, building their twin config,
# and the summary across variants on hand-made tables.

def test_variant_moves_every_dyads_drawn_value_alike() -> None:
    """Same dyad seed, distribution shifted by +0.3 s: each drawn yield time moves by 0.3 s
    (common random numbers: variants differ by the parameter, not by new noise)."""
    from hapsal.twin.hhi import draw_dyad

    twin = load_workflow_config()["twin_hhi"]
    mean = twin["dyad"]["subject"]["yield_time_s"]["mean"]
    moved = ts.variant_config(twin, {"dyad.subject.yield_time_s": mean + 0.3})
    # the variant is derived on the section's mapping and typed where the twin draws
    twin, moved = typed("twin_hhi", twin), typed("twin_hhi", moved, "variant")
    for seed in (1001, 1002, 1003):
        a = draw_dyad(twin, seed)["subject"]["yield_time_s"]
        b = draw_dyad(moved, seed)["subject"]["yield_time_s"]
        assert b - a == pytest.approx(0.3)
