"""The compiled 1 kHz loop of the pHHI twin against its pure-Python reference
(tests/twin_hhi_reference.py), and run-to-run determinism."""

from __future__ import annotations

import copy
import io

import numpy as np
import pytest
import twin_hhi_reference as reference
from twin_data import edited, with_mode, with_scenario

from hapsal.twin import hhi
from hapsal.twin.hhi import loop


def _counting(monkeypatch, name: str) -> list:
    """Count the reference agent's calls of method ``name`` (proves a branch ran)."""
    calls: list = []
    orig = getattr(reference._Agent, name)

    def wrapped(self, *a):
        calls.append(self.role)
        return orig(self, *a)

    monkeypatch.setattr(reference._Agent, name, wrapped)
    return calls


@pytest.mark.parametrize("mode, scenario, method, yields", [
    ("subject_yields", "Sc4", "_yield", (2, 0)),
    ("compromise", "Sc3", "_retract", (0, 0)),
    ("hold_weakens", "Sc4", "_felt_push", (2, 1)),
])
def test_compiled_loop_reproduces_the_reference_loop_in_every_conflict_mode(
        cfg, monkeypatch, mode, scenario, method, yields):
    """Same set-up, both loops: every logged state, wrench and intention agrees within
    1e-9 relative (in fact bit for bit), and the conflict branch of the mode was taken."""
    c = with_mode(cfg, mode)
    dyad = hhi.draw_dyad(c, 11)
    comp = loop.run_compiled(loop.prepare(c, dyad, scenario, 7))
    calls = _counting(monkeypatch, method)
    L, intents, n_out, ended, y_s, y_e = reference.run_reference(
        loop.prepare(c, dyad, scenario, 7))
    assert calls, f"{mode}: the reference never called {method}"
    assert (comp.n_out, comp.ended) == (n_out, ended) and comp.ended == "script"
    assert (comp.subject_yields, comp.experimenter_gives_in) == (y_s, y_e) == yields
    assert comp.log.shape == L.shape == (n_out, loop.N_LOG)
    np.testing.assert_allclose(comp.log, L, rtol=1e-9, atol=1e-12)
    np.testing.assert_array_equal(comp.intents, intents)
    assert comp.log.tobytes() == L.tobytes()


def test_same_seed_gives_the_same_bytes_twice_and_another_seed_does_not(cfg):
    dyad = hhi.draw_dyad(cfg, 3)

    def raw(seed: int) -> bytes:
        sim = hhi.simulate_trial(cfg, dyad, "Sc1", "T01", "S99", seed)
        buf = io.BytesIO()
        sim.data.to_parquet(buf)
        return buf.getvalue() + sim.truth.to_csv().encode() + repr(sim.meta).encode()

    a = raw(5)
    assert a == raw(5)
    assert a != raw(6)


def test_loop_result_counts_are_plain_ints_for_the_sidecar(cfg):
    """The sidecar's yield counts are JSON ints (1, not 1.0) as the reference wrote them."""
    sim = hhi.simulate_trial(with_mode(cfg, "hold_weakens"), hhi.draw_dyad(
        with_mode(cfg, "hold_weakens"), 11), "Sc4", "T01", "S99", 7)
    tw = sim.meta["twin"]
    assert type(tw["subject_yields"]) is int and type(tw["experimenter_gives_in"]) is int
    assert (tw["subject_yields"], tw["experimenter_gives_in"]) == (2, 1)


def test_compiled_loop_reproduces_the_reference_with_substeps_and_at_the_duration_cap(cfg):
    """Two physics steps per sample, and a trial cut by max_duration_s ('cap')."""
    c = edited(cfg, physics_substeps=2, max_duration_s=12.0)
    dyad = hhi.draw_dyad(c, 4)
    comp = loop.run_compiled(loop.prepare(c, dyad, "Sc2", 9))
    L, intents, n_out, ended, _, _ = reference.run_reference(loop.prepare(c, dyad, "Sc2", 9))
    assert (comp.n_out, comp.ended) == (n_out, ended) == (12001, "cap")
    assert comp.log.tobytes() == L.tobytes()
    np.testing.assert_array_equal(comp.intents, intents)


def test_compiled_loop_reproduces_the_reference_when_a_weakened_hold_holds_firm_again(cfg):
    """The subject yields before E's decaying hold reaches follower compliance (decay 1 s,
    yield 0.6 s): both loops keep E holding (no give-in) and agree bit for bit."""
    c = with_scenario(cfg, ["U", "-", "D"], ["U", "R_x+", "D"], mode="hold_weakens")
    c = edited(c, lambda d: d["conflict"].update(hold_decay_time_s=1.0))
    dyad = copy.deepcopy(hhi.draw_dyad(c, 11))
    dyad["subject"]["yield_time_s"] = 0.6
    comp = loop.run_compiled(loop.prepare(c, dyad, "Test", 4))
    L, intents, n_out, ended, y_s, y_e = reference.run_reference(
        loop.prepare(c, dyad, "Test", 4))
    assert (comp.n_out, comp.ended) == (n_out, ended) and ended == "script"
    assert (comp.subject_yields, comp.experimenter_gives_in) == (y_s, y_e) == (1, 0)
    assert comp.log.tobytes() == L.tobytes()
    np.testing.assert_array_equal(comp.intents, intents)
