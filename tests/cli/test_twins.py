"""Tests of ``hapsal.cli.twins`` (src/hapsal/cli/twins.py), by behaviour."""

from __future__ import annotations

import json

from hapsal.config import load_workflow_config


def _simulate(tmp_path, max_duration_s: float) -> dict:
    from hapsal.cli import main

    twin = load_workflow_config()["twin_hhi"]
    twin["max_duration_s"] = max_duration_s
    main(["simulate-hhi", "--params-json", json.dumps(twin), "--subject", "S01",
          "--seed", "3", "--trials", "T01:Sc1", "--out-dir", str(tmp_path)])
    return json.loads((tmp_path / "T01.json").read_text())


def _warnings(caplog) -> list[str]:
    return [r.getMessage() for r in caplog.records if r.levelname == "WARNING"]


def test_a_trial_that_runs_into_the_duration_cap_is_kept_and_warned_about(tmp_path, caplog):
    # Sc1 lasts well over 2 s (grasp beep 0 s, lift at the 5-s start beep): capped at 2 s
    meta = _simulate(tmp_path, 2.0)
    # 2,001 samples (t = 0 ... 2 s, both ends) at 1 kHz: the sidecar's n / fs
    assert meta["twin"]["ended"] == "cap" and meta["twin"]["duration_s"] == 2.001
    (warning,) = _warnings(caplog)
    assert warning.startswith("simulate-hhi: subject S01 trial T01 (Sc1) ran into "
                              "twin_hhi.max_duration_s = 2 s before the experimenter's "
                              "script ended")
    assert (tmp_path / "T01.parquet").exists()


def test_a_trial_that_ends_by_its_script_gives_no_cap_warning(tmp_path, caplog):
    meta = _simulate(tmp_path, 60.0)
    assert meta["twin"]["ended"] == "script" and meta["twin"]["duration_s"] < 60.0
    assert _warnings(caplog) == []


def _sidecar(path, trial: str, ended: str, mode: str) -> str:
    path.write_text(json.dumps({"subject": "S02", "trial": trial, "scenario": "Sc1",
                                "twin": {"ended": ended, "duration_s": 12.5,
                                         "conflict_mode": mode}}))
    return str(path)


def test_twin_trials_tabulates_the_sidecars_and_warns_of_a_capped_trial(tmp_path, caplog):
    import pandas as pd

    from hapsal.cli import main

    paths = [_sidecar(tmp_path / "T02.json", "T02", "cap", "compromise"),
             _sidecar(tmp_path / "T01.json", "T01", "script", "subject_yields")]
    out = tmp_path / "tables" / "twin_trials.csv"
    main(["twin-trials", "--sidecars", *paths, "--out", str(out)])
    table = pd.read_csv(out)
    assert table["trial"].tolist() == ["T01", "T02"]  # sorted by subject and trial
    assert table["ended"].tolist() == ["script", "cap"]
    assert table["conflict_mode"].tolist() == ["subject_yields", "compromise"]
    assert out.with_name(out.name + ".prov.json").exists()
    assert _warnings(caplog) == ["twin-trials: subject S02 trial T02 (Sc1) ran into the "
                                 "duration cap"]


def test_twin_trials_of_a_sidecar_without_a_twin_block_names_the_file(tmp_path, capsys):
    import pytest

    from hapsal.cli import main

    recorded = tmp_path / "T01.json"
    recorded.write_text(json.dumps({"subject": "S01", "trial": "T01", "scenario": "Sc1"}))
    out = tmp_path / "twin_trials.csv"
    with pytest.raises(SystemExit) as exc:
        main(["twin-trials", "--sidecars", str(recorded), "--out", str(out)])
    assert exc.value.code == 2 and not out.exists()
    err = capsys.readouterr().err
    assert err.startswith(f"hapsal: error: {recorded}: field twin.ended is None; expected "
                          "one of ['script', 'cap']")
