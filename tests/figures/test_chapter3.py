"""Tests of ``hapsal.figures.chapter3`` (src/hapsal/figures/chapter3.py), by behaviour."""

from __future__ import annotations

import numpy as np
import pytest
from recorded_data import hri_trial

from hapsal.figures import chapter3

# ------------------------------------------------------------------------------------------
# Stages read exactly the files they are given (issue 14): the paper comparison by role,
# the Chapter 3 figure and the online-quality table with their ground truth on the command
# line. A file lying where the workflow would put it, but not given, is not read.

# ----------------------------------------------------------------------------- Figure 3.9
def test_match_truth_by_subject_and_trial(tmp_path):
    a = hri_trial(tmp_path / "V01", "T1", truth=True)
    b = hri_trial(tmp_path / "V02", "T1", truth=True)  # same trial name, other subject
    ta, tb = (p.with_name("T1.truth.csv") for p in (a, b))
    assert chapter3.match_truth([a, b], [tb]) == [None, tb]
    assert chapter3.match_truth([a, b], [tb, ta]) == [ta, tb]
    assert chapter3.match_truth([a, b]) == [None, None]
    with pytest.raises(ValueError, match=r"T1\.truth\.csv: --truth: no trial V02/T1 among "
                                         r"--trials\. Fix: "):
        chapter3.match_truth([a], [tb])
    with pytest.raises(ValueError, match="a second ground truth of V01/T1"):
        chapter3.match_truth([a], [ta, ta])
    with pytest.raises(ValueError, match="not a <trial>.truth.csv file"):
        chapter3.match_truth([a], [a.with_suffix(".json")])


def test_figure_3_9_shades_exactly_the_given_truth(tmp_path, monkeypatch):
    trials = [hri_trial(tmp_path / "V01", "T1", truth=True),
              hri_trial(tmp_path / "V01", "T2", truth=True)]  # truth beside, not given
    figs = []
    monkeypatch.setattr(chapter3, "save", lambda fig, stem: figs.append(fig))
    chapter3.figure_online_trials(trials, tmp_path / "fig", [trials[0].with_name(
        "T1.truth.csv")])
    axes = figs[0].axes
    spans = [[(p.get_x(), p.get_x() + p.get_width()) for p in ax.patches] for ax in axes]
    # first column (force and prediction panels): the two truth segments; second: none
    assert spans[0] == spans[2] == [(0.2, 0.8), (1.0, 1.6)]
    assert spans[1] == spans[3] == []


def test_figure_3_9_reads_a_recorded_csv_trial_through_the_subjects_io(tmp_path, monkeypatch):
    """A recorded validation subject's trial (another lab's CSV, time in ms, own column
    names, a partial sidecar, import.yaml) is read as its torque job reads it; without the
    io, the same CSV is not a Parquet file the twin would write."""
    from io_data import io_section, typed_io
    from recorded_data import recorded_hri_subject

    from hapsal.io.importspec import load_import_spec, subject_io

    csv = recorded_hri_subject(tmp_path / "RV09")
    spec = tmp_path / "RV09" / "import.yaml"
    io_cfg = typed_io(subject_io(io_section(), load_import_spec(spec, "hri"), spec))
    table, meta = chapter3.read_online_trial(csv, io_cfg, "RV09")
    assert len(table) == 300 and table["time"].iloc[-1] == pytest.approx(299 / 125.0)
    assert table["H_Fx"].iloc[0] == pytest.approx(1.0 + 0.1 * np.sin(0.0 + 2))
    assert meta["scenario"] == "TS1" and "H" in meta["sensors"]
    figs = []
    monkeypatch.setattr(chapter3, "save", lambda fig, stem: figs.append(fig))
    chapter3.figure_online_trials([csv], tmp_path / "fig", io_cfg=io_cfg, subject="RV09")
    force_axis = figs[0].axes[0]
    assert [ln.get_label() for ln in force_axis.lines] == ["F_Hx", "F_Hy", "F_Rx", "F_Ry"]
    assert force_axis.lines[0].get_ydata()[0] == pytest.approx(1.0 + 0.1 * np.sin(2))
    with pytest.raises(Exception, match="(?i)parquet|magic"):
        chapter3.read_online_trial(csv)
