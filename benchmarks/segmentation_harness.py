"""Light harness: pHHI segmentation agreement on the default twin and twin-sensitivity
variants, without a Snakemake run (docs/segmentation_pHHI.md, "Measured").

    python benchmarks/segmentation_harness.py simulate default S01,S02 [scratch]
    python benchmarks/segmentation_harness.py simulate 001 S01,S02,S03,S04 [scratch]
    python benchmarks/segmentation_harness.py simulate protocol S01,S02 [scratch]
    python benchmarks/segmentation_harness.py agree default[,001,...] ['{"key": value}'] [scratch]
    python benchmarks/segmentation_harness.py agree default '{}' [scratch] --by-sequence
    python benchmarks/segmentation_harness.py stalls default[,001,...] [scratch]
    python benchmarks/segmentation_harness.py confusion default ['{"key": value}'] [scratch]

``simulate`` runs the pHHI twin once per dyad (seed 1000 + subject number, as in
config/subjects.tsv; variant = a row of the shipped twin_sensitivity design, or
``protocol``: the default twin with every conflict resolved as the paper's protocol
instructs, the subject yielding, Sections 2.1.3-2.1.4) and stores
the torque tables and ground truth in ``scratch`` (default /tmp/hapsal_seg); ``agree``
segments every stored trial with config/sections/segmentation.yaml (optionally overriding
``segmentation.hhi`` keys with a JSON object) and prints the pooled agreement; ``stalls``
lists the stored trials that ran into the twin's duration cap or in which both partners
followed at once (nobody holding the pose; CHANGELOG, a weakened hold that gave in to a
returning object); ``confusion`` says what the segmentation made of the truth-CT samples
(share per automatic label, and the share of those whose lateral differential force
|F_S_y - F_E_y| / 2 exceeds the grasp-axis one: docs/segmentation_pHHI.md, "Why grasp
stays the default").
"""

from __future__ import annotations

import json
import pickle
import sys
from pathlib import Path

import numpy as np
import yaml

from hapsal.config_models import typed
from hapsal.io.schema import PARTNERS
from hapsal.segmentation.agreement import agreement, agreement_table
from hapsal.segmentation.auto import expected_sequence, label_samples, segment_trial
from hapsal.torque.summation import torque_table
from hapsal.twin import hhi
from hapsal.twin import variants as sens
from hapsal.twin.hhi.loop import run_compiled
from hapsal.twin.hhi.simulate import finish_trial, prepare

ROOT = Path(__file__).resolve().parents[1]


def _segmentation_config(override: dict):
    """The shipped ``segmentation`` section with ``segmentation.hhi`` keys overridden, typed
    as a stage takes it."""
    cfg = yaml.safe_load((ROOT / "config/sections/segmentation.yaml").read_text())[
        "segmentation"]
    cfg["hhi"].update(override)
    return typed("segmentation", cfg, "config/sections/segmentation.yaml")


def simulate(which: str, subjects: list[str], scratch: Path) -> None:
    order = yaml.safe_load((ROOT / "config/config.yaml").read_text())["hhi"]["trial_order"]
    trials = [(f"T{i + 1:02d}", s) for i, s in enumerate(order)]
    cfg = hhi.load_config(ROOT / "config/sections/twin_hhi.yaml")
    if which == "protocol":
        data = cfg.as_dict()
        data["conflict"]["resolution_probabilities"] = {
            "subject_yields": 1.0, "compromise": 0.0, "hold_weakens": 0.0}
        cfg = typed("twin_hhi", data)
    elif which != "default":
        ts = yaml.safe_load((ROOT / "config/sections/twin_sensitivity.yaml").read_text())[
            "twin_sensitivity"]
        design = sens.draw_variants(ts["parameters"], ts["m"], ts["seed"], ts["method"])
        cfg = typed("twin_hhi", sens.variant_config(
            cfg.as_dict(), sens.variant_values(design, which, list(ts["parameters"]))))
    out = scratch / which
    out.mkdir(parents=True, exist_ok=True)
    for s in subjects:
        seed = 1000 + int(s[1:])
        dyad = hhi.draw_dyad(cfg, seed)  # as hhi.simulate_subject, keeping the intention log
        recs = []
        for k, (tid, scen) in enumerate(trials):
            setup = prepare(cfg, dyad, scen, hhi.trial_seed(seed, k))
            res = run_compiled(setup)
            x = finish_trial(setup, res, scen, tid, s, hhi.trial_seed(seed, k))
            I = res.intents
            both = (I[:, 1] == hhi._K_FOLLOW) & (I[:, 6] == hhi._K_FOLLOW)
            recs.append({"scenario": scen, "truth": x.truth,
                         "table": torque_table(x.data, x.meta["sensors"], PARTNERS["hhi"]),
                         "ended": res.ended, "duration_s": res.n_out / setup.fs,
                         "both_follow_s": float(both.sum()) * setup.dec / setup.fs})
        with open(out / f"{s}.pkl", "wb") as fh:
            pickle.dump(recs, fh)


def agree(which: str, override: dict, scratch: Path, by_sequence: bool = False) -> None:
    """Pooled agreement of every stored trial; ``by_sequence``: also pooled per matched
    sequence (Table 2.1's order or a documented alternative), to see where misses sit."""
    cfg = _segmentation_config(override)
    res, seqs = [], {}
    for f in sorted((scratch / which).glob("*.pkl")):
        with open(f, "rb") as fh:
            for r in pickle.load(fh):
                t = r["table"]
                seg = segment_trial(t, expected_sequence("hhi", r["scenario"]), cfg, "hhi")
                a = agreement(t["time"].to_numpy(), seg, r["truth"], ["HT", "CT", "HR", "CR"])
                seqs.setdefault(seg.attrs["sequence"], []).append(a)
                res.append(a)
    print(which, len(res), "trials; matched sequences:", {k: len(v) for k, v in seqs.items()})
    print(agreement_table(res).to_string())
    if by_sequence:
        for name, part in sorted(seqs.items()):
            tb = agreement_table(part).set_index("class")
            print(f"  {name:20s} {len(part):3d} trials  kappa {tb['kappa'].iloc[0]:.3f}  "
                  + "  ".join(f"{c} recall {tb.loc[c, 'recall']:.2f}" for c in tb.index))


def stalls(which: str, scratch: Path) -> None:
    """Stored trials that hit the duration cap or had both partners following at once."""
    n = capped = 0
    for f in sorted((scratch / which).glob("*.pkl")):
        with open(f, "rb") as fh:
            for k, r in enumerate(pickle.load(fh)):
                n += 1
                if "ended" not in r:
                    raise SystemExit(f"{f}: stored by an older harness; run simulate again")
                capped += r["ended"] == "cap"
                if r["ended"] == "cap" or r["both_follow_s"] > 0:
                    print(f"{which} {f.stem} T{k + 1:02d} {r['scenario']}: ended {r['ended']} "
                          f"after {r['duration_s']:.1f} s, both following "
                          f"{r['both_follow_s']:.2f} s")
    print(f"{which}: {n} trials, {capped} ran into the duration cap")


def confusion(which: str, override: dict, scratch: Path) -> None:
    """Truth-CT samples by automatic label, with the share of lateral-dominant ones."""
    cfg = _segmentation_config(override)
    count: dict[str, list[int]] = {}
    for f in sorted((scratch / which).glob("*.pkl")):
        with open(f, "rb") as fh:
            for r in pickle.load(fh):
                t = r["table"]
                time = t["time"].to_numpy()
                seg = segment_trial(t, expected_sequence("hhi", r["scenario"]), cfg, "hhi")
                truth, auto = label_samples(time, r["truth"]), label_samples(time, seg)
                lateral = (np.abs(t["F_S_y"] - t["F_E_y"]).to_numpy()
                           > np.abs(t["F_S_z"] - t["F_E_z"]).to_numpy())
                ct = truth == "CT"
                for lab in np.unique(auto[ct]):
                    m = ct & (auto == lab)
                    c = count.setdefault(str(lab), [0, 0])
                    c[0] += int(m.sum())
                    c[1] += int((m & lateral).sum())
    n = sum(c[0] for c in count.values())
    for lab, (c, lat) in sorted(count.items()):
        print(f"{which} truth CT -> {lab or 'pause':5s} {c / n:.3f} of truth CT; lateral-dominant "
              f"{lat / max(c, 1):.2f} of these")


if __name__ == "__main__":
    cmd, which = sys.argv[1], sys.argv[2]
    if cmd == "simulate":
        simulate(which, sys.argv[3].split(","),
                 Path(sys.argv[4] if len(sys.argv) > 4 else "/tmp/hapsal_seg"))
    elif cmd == "confusion":
        over = json.loads(sys.argv[3]) if len(sys.argv) > 3 else {}
        for w in which.split(","):
            confusion(w, over, Path(sys.argv[4] if len(sys.argv) > 4 else "/tmp/hapsal_seg"))
    elif cmd == "stalls":
        for w in which.split(","):
            stalls(w, Path(sys.argv[3] if len(sys.argv) > 3 else "/tmp/hapsal_seg"))
    else:
        by_sequence = "--by-sequence" in sys.argv
        argv = [a for a in sys.argv if a != "--by-sequence"]
        over = json.loads(argv[3]) if len(argv) > 3 else {}
        scratch = Path(argv[4] if len(argv) > 4 else "/tmp/hapsal_seg")
        for w in which.split(","):
            agree(w, over, scratch, by_sequence)
