"""benchmarks/segmentation_misses.py runs end to end on one simulated trial, and its pooled
agreement is the pipeline's own (hapsal.segmentation.agreement on the same segments)."""

from __future__ import annotations

import re

from benchmark_scripts import load_script

from hapsal.segmentation.agreement import agreement, agreement_table

misses = load_script("segmentation_misses.py")


def test_misses_table_runs_on_one_trial_and_reports_the_pipelines_kappa(
        tmp_path, monkeypatch, capsys):
    twin, seg, _ = misses._cfgs()
    # one Sc4 trial (Table 2.1: CR, HT, CT, ...) instead of the configured 12
    monkeypatch.setattr(misses, "_cfgs", lambda: (twin, seg, ["Sc4"]))
    misses.simulate(["S01"], tmp_path)
    assert (tmp_path / "S01.pkl").exists()
    capsys.readouterr()
    misses.table(tmp_path)
    out = capsys.readouterr().out
    assert "1 dyads, 1 trials" in out and "=== truth CT:" in out
    kappas = [float(k) for k in re.findall(r"^kappa (-?[0-9.]+)$", out, re.M)]
    assert len(kappas) == len(misses.READINGS)
    # the default reading (static, pause) recomputed with the pipeline's functions
    import pickle

    import numpy as np

    (r,) = pickle.loads((tmp_path / "S01.pkl").read_bytes())
    truth = misses._truth(twin, r, (True, "pause"))
    res = agreement(np.arange(r["n"]) / r["fs"], r["auto"], truth, misses.CLASSES)
    expected = agreement_table([res])["kappa"].iloc[0]
    assert kappas[1] == round(float(expected), 3)
