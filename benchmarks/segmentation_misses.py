"""Where the pHHI segmentation misses the twin's ground-truth conflicts (docs/
segmentation_truth.md): the confusion of truth CT / CR samples with the segmented class,
broken down by the truth's internal state.

    python benchmarks/segmentation_misses.py simulate S01,S02,... [scratch]
    python benchmarks/segmentation_misses.py table [scratch]

``simulate`` runs the default pHHI twin (config/sections/twin_hhi.yaml, subject seed 1000 +
number as in config/subjects.tsv, the trial order of config/config.yaml) once per dyad,
segments every trial with config/sections/segmentation.yaml and stores, per trial, what the
breakdown needs (auto segments, the agents' intention log, the noise-free object pose of the
loop, the conflict-resolution mode) in ``scratch`` (default /tmp/hapsal_misses). ``table``
prints the breakdown tables and the agreement under the readings of the ground truth
(``twin_hhi.truth.conflict_requires_static`` false; true with ``after_movement`` pause or
conflict), from the stored trials only.

The noise-free pose is the simulation's state, read only here and by the ground truth; no
label is ever written into a signal.
"""

from __future__ import annotations

import copy
import pickle
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import yaml

from hapsal.config_models import typed
from hapsal.io.schema import PARTNERS
from hapsal.segmentation.agreement import agreement, agreement_table
from hapsal.segmentation.auto import expected_sequence, label_samples, segment_trial
from hapsal.torque.summation import torque_table
from hapsal.twin import hhi
from hapsal.twin.hhi.loop import prepare, run_compiled
from hapsal.twin.hhi.simulate import finish_trial
from hapsal.twin.hhi.truth import _K_FOLLOW, _K_HOLD, _K_R, _K_T, true_motion, truth_segments

ROOT = Path(__file__).resolve().parents[1]
CLASSES = ["HT", "CT", "HR", "CR"]
SCRATCH = Path("/tmp/hapsal_misses")
# Physical bins of the object's motion (the segmentation's own harmony thresholds,
# config/sections/segmentation.yaml: HT above 0.05 m/s, HR above 0.15 rad/s; static below
# the conflict core's 0.02 m/s / 0.05 rad/s).
SPEED_BINS = (0.02, 0.05)
RATE_BINS = (0.05, 0.15)
EDGE_S = 0.3  # onset / offset margin of a truth segment (the segmentation's min_duration_s)
_INTENT = {0: "idle", _K_T: "translates", _K_R: "rotates (not started)", _K_HOLD: "holds",
           _K_FOLLOW: "follows", 5: "lifts / puts down"}


def _cfgs() -> tuple[dict, Any, list[str]]:
    twin = hhi.load_config(ROOT / "config/sections/twin_hhi.yaml")
    seg = typed("segmentation", yaml.safe_load(
        (ROOT / "config/sections/segmentation.yaml").read_text())["segmentation"])
    order = yaml.safe_load((ROOT / "config/config.yaml").read_text())["hhi"]["trial_order"]
    return twin, seg, order


def simulate(subjects: list[str], scratch: Path) -> None:
    """Simulate, segment and store the trials of ``subjects`` (see the module docstring)."""
    twin, seg_cfg, order = _cfgs()
    scratch.mkdir(parents=True, exist_ok=True)
    for s in subjects:
        seed = 1000 + int(s[1:])
        dyad = hhi.draw_dyad(twin, seed)
        recs = []
        for k, scen in enumerate(order):
            setup = prepare(twin, dyad, scen, hhi.trial_seed(seed, k))
            res = run_compiled(setup)
            sim = finish_trial(setup, res, scen, f"T{k + 1:02d}", s, hhi.trial_seed(seed, k))
            table = torque_table(sim.data, sim.meta["sensors"], PARTNERS["hhi"])
            auto = segment_trial(table, expected_sequence("hhi", scen), seg_cfg, "hhi")
            recs.append({"scenario": scen, "mode": setup.mode, "n": res.n_out,
                         "fs": setup.fs, "auto": pd.DataFrame(auto), "intents": res.intents,
                         "log_pose": res.log[:, :12].astype(np.float64)})
        with open(scratch / f"{s}.pkl", "wb") as fh:
            pickle.dump(recs, fh)
        print(s, "done", flush=True)


#: readings of the ground truth: (conflict_requires_static, after_movement)
READINGS = ((False, "pause"), (True, "pause"), (True, "conflict"))


def _truth(twin, r: dict, reading: tuple[bool, str]) -> pd.DataFrame:
    data = copy.deepcopy(twin.as_dict())  # the reading set on the mapping, then typed again
    static = reading[0]
    data["truth"]["conflict_requires_static"], data["truth"]["after_movement"] = reading
    cfg = typed("twin_hhi", data)
    dec = int(round(r["fs"] * float(cfg.truth.decimation_s)))
    if not static:
        return truth_segments(cfg, r["intents"], r["n"] / r["fs"])
    return truth_segments(cfg, r["intents"], r["n"] / r["fs"],
                          r["log_pose"][::dec][: len(r["intents"])])


def _frames(twin, recs: list[dict], subject: str,
            reading: tuple[bool, str] = READINGS[0]) -> pd.DataFrame:
    """One row per truth CT / CR sample (1 kHz): segmented label and the truth's state."""
    rows = [pd.DataFrame()]
    for k, r in enumerate(recs):
        fs, n = r["fs"], r["n"]
        time = np.arange(n) / fs
        truth = _truth(twin, r, reading)
        lab_t = label_samples(time, truth)
        lab_a = label_samples(time, r["auto"])
        lab_a = np.where(lab_a == "", "pause", lab_a)
        conf = np.isin(lab_t, ["CT", "CR"])
        if not conf.any():
            continue
        speed, rate = true_motion(r["log_pose"], fs)
        # per-sample intention (decimated log -> 1 kHz by index)
        dec = int(round(fs * float(twin.truth.decimation_s)))
        I = r["intents"][np.minimum(np.arange(n) // dec, len(r["intents"]) - 1)]
        kE, kS, eE, eS = I[:, 1], I[:, 6], I[:, 5], I[:, 10]
        # truth segment of each sample, its bounds and what follows it (touching segment)
        t0, t1 = truth["t_start"].to_numpy(), truth["t_end"].to_numpy()
        beh = truth["behaviour"].to_numpy(object)
        follow = np.array([beh[j + 1] if j + 1 < len(beh) and t0[j + 1] - t1[j] < 0.05
                           else "none" for j in range(len(beh))], dtype=object)
        idx = np.flatnonzero(conf)
        seg = np.searchsorted(t0, time[idx], side="right") - 1
        i0 = np.round(t0[seg] * fs).astype(int)
        yaw = np.unwrap(np.arctan2(-r["log_pose"][:, 5], r["log_pose"][:, 8]))
        pos = r["log_pose"][:, 10:12]
        # who pushes (is engaged) and what the other partner intends meanwhile
        s_pushes = eS[idx] > 0
        other = np.where(s_pushes, kE[idx], kS[idx]).astype(int)
        case = np.where(s_pushes, "S pushes, E ", "E pushes, S ").astype(object) + np.array(
            [_INTENT.get(o, "?") for o in other], dtype=object)
        case[(eE[idx] > 0) & s_pushes] = "both engaged, goals differ"
        rows.append(pd.DataFrame({
            "subject": subject, "trial": k, "scenario": r["scenario"], "mode": r["mode"],
            "truth": lab_t[idx], "auto": lab_a[idx], "speed": speed[idx], "rate": rate[idx],
            "excursion_m": np.hypot(*(pos[idx] - pos[i0]).T),
            "excursion_rad": np.abs(yaw[idx] - yaw[i0]),
            "since_onset_s": time[idx] - t0[seg], "to_offset_s": t1[seg] - time[idx],
            "followed_by": follow[seg], "case": case}))
    return pd.concat(rows, ignore_index=True)


def _bins(x: np.ndarray, edges: tuple[float, float], unit: str) -> np.ndarray:
    a, b = edges
    return np.where(x < a, f"< {a:g} {unit}",
                    np.where(x < b, f"{a:g}-{b:g} {unit}", f">= {b:g} {unit}"))


def _crosstab(df: pd.DataFrame, by: str, kind: str) -> pd.DataFrame:
    """Samples, share of the truth-``kind`` samples and of their misses, and share of each
    segmented class per value of ``by``."""
    ct = pd.crosstab(df[by], df["auto"])
    for c in ["HT", "CT", "HR", "CR", "pause"]:
        if c not in ct:
            ct[c] = 0
    n = ct.sum(axis=1)
    out = ct[["HT", "CT", "HR", "CR", "pause"]].div(n, axis=0).round(3)
    missed = n - ct[kind]
    out.insert(0, "share_of_misses", (missed / missed.sum()).round(3))
    out.insert(0, "share_of_truth", (n / n.sum()).round(3))
    out.insert(0, "n", n)
    return out


def _breakdown(twin, df: pd.DataFrame, full: bool) -> None:
    """Print the crosstabs of truth CT and CR samples (``full``: all groupings)."""
    tr = twin.truth
    for kind, mv, edges, unit, lim, exc in (
            ("CT", "speed", SPEED_BINS, "m/s", tr.static_excursion_m, "excursion_m"),
            ("CR", "rate", RATE_BINS, "rad/s", tr.static_excursion_rad, "excursion_rad")):
        d = df[df["truth"] == kind].copy()
        d["motion"] = _bins(d[mv].to_numpy(), edges, unit)
        d["edge"] = np.where(d["since_onset_s"] < EDGE_S, "onset (first 0.3 s)",
                             np.where(d["to_offset_s"] < EDGE_S, "offset (last 0.3 s)",
                                      "interior"))
        d["excursion"] = np.where(d[exc] > lim, f"> {lim:g} from onset pose",
                                  f"<= {lim:g} from onset pose")
        d["mode_x_motion"] = d["mode"] + " | " + d["motion"]
        d["mode_x_case"] = d["mode"] + " | " + d["case"]
        print(f"\n=== truth {kind}: {len(d)} samples, recall "
              f"{(d['auto'] == kind).mean():.3f} ===")
        groups = (("mode", "motion", "excursion", "followed_by", "edge", "mode_x_motion",
                   "mode_x_case") if full else ("mode", "mode_x_motion", "mode_x_case"))
        for by in groups:
            print(f"\n-- by {by}\n{_crosstab(d, by, kind).to_string()}")


def table(scratch: Path) -> None:
    """Print the breakdown tables and both readings' agreement (module docstring)."""
    twin, _, _ = _cfgs()
    all_recs = {}
    for f in sorted(scratch.glob("S*.pkl")):
        with open(f, "rb") as fh:
            all_recs[f.stem] = pickle.load(fh)
    for reading in READINGS:
        df = pd.concat([_frames(twin, recs, s, reading) for s, recs in all_recs.items()],
                       ignore_index=True)
        print(f"\n##### ground truth conflict_requires_static={reading[0]}, "
              f"after_movement={reading[1]}: "
              f"{len(all_recs)} dyads, {sum(len(v) for v in all_recs.values())} trials, "
              f"{len(df)} truth CT/CR samples")
        _breakdown(twin, df, full=not reading[0])
    for reading in READINGS:
        res = []
        for recs in all_recs.values():
            for r in recs:
                time = np.arange(r["n"]) / r["fs"]
                res.append(agreement(time, r["auto"], _truth(twin, r, reading), CLASSES))
        t = agreement_table(res).set_index("class")
        print(f"\n=== agreement, conflict_requires_static={reading[0]}, "
              f"after_movement={reading[1]} ===")
        print(t[["n_truth", "n_auto", "n_both", "recall", "precision"]].round(3).to_string())
        print(f"kappa {t['kappa'].iloc[0]:.3f}")
        for mode in ("subject_yields", "compromise", "hold_weakens"):
            sub = [x for x, r in zip(res, [r for v in all_recs.values() for r in v],
                                     strict=True) if r["mode"] == mode]
            if sub:
                tm = agreement_table(sub).set_index("class")
                print(f"  {mode:15s} {len(sub):3d} trials: kappa {tm['kappa'].iloc[0]:.3f}, "
                      f"CT recall {tm.loc['CT', 'recall']:.2f}, "
                      f"CR recall {tm.loc['CR', 'recall']:.2f}")


if __name__ == "__main__":
    cmd = sys.argv[1]
    if cmd == "simulate":
        simulate(sys.argv[2].split(","), Path(sys.argv[3]) if len(sys.argv) > 3 else SCRATCH)
    elif cmd == "table":
        table(Path(sys.argv[2]) if len(sys.argv) > 2 else SCRATCH)
    else:
        raise SystemExit(f"unknown command {cmd!r}: use 'simulate' or 'table'")
