"""Tests of ``hapsal.twin.seeding`` (src/hapsal/twin/seeding.py), by behaviour."""

from __future__ import annotations

import numpy as np
from twin_data import with_scenario

from hapsal.twin import hhi

# ------------------------------------------------------------------------------------------
# Stage functions called directly (issue 14, point 1): what each hapsal subcommand runs.
#
# Each test feeds a hand-made input to one stage function and checks values worked out by
# hand (row counts, kept samples, labels, counts), not the function's own formula.

def test_both_twins_seed_trials_through_one_seedsequence_scheme():
    from hapsal.twin import hhi, hri
    from hapsal.twin.seeding import trial_seed

    # the pHHI twin uses the same function, and it is SeedSequence([seed, trial]) word 0
    assert hhi.trial_seed is trial_seed
    assert trial_seed(7, 3) == int(np.random.SeedSequence([7, 3]).generate_state(1, np.uint32)[0])
    # seed * 1000 + i collided here (1 * 1000 + 1000 == 2 * 1000 + 0); SeedSequence does not
    assert trial_seed(1, 1000) != trial_seed(2, 0)
    seeds = {trial_seed(s, i) for s in range(20) for i in range(50)}
    assert len(seeds) == 1000
    assert hri.simulate_subject.__defaults__[-1] is trial_seed


# ------------------------------------------------------------------------------------------
# The pHHI twin's subjects: each trial from its own seed (Chapter 2, Sections 2.1.1-2.1.5).

def test_simulate_subject_uses_trial_seeds(cfg):
    c = with_scenario(cfg, ["U", "D"], ["U", "D"], settle_after_end_s=0.5)
    trials = hhi.simulate_subject(c, "s02", 5, [("t01", "Test"), ("t02", "Test")])
    assert [t.meta["trial"] for t in trials] == ["t01", "t02"]
    assert [t.meta["seed"] for t in trials] == [hhi.trial_seed(5, 0), hhi.trial_seed(5, 1)]
    assert not np.array_equal(trials[0].data["E_Fy"], trials[1].data["E_Fy"])
