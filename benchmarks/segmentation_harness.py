"""Light harness: pHHI segmentation agreement on the default twin and twin-sensitivity
variants, without a Snakemake run (docs/segmentation_pHHI.md, "Measured").

    python benchmarks/segmentation_harness.py simulate default S01,S02 [scratch]
    python benchmarks/segmentation_harness.py simulate 001 S01,S02,S03,S04 [scratch]
    python benchmarks/segmentation_harness.py agree default[,001,...] ['{"key": value}'] [scratch]
    python benchmarks/segmentation_harness.py agree default '{}' [scratch] --by-sequence

``simulate`` runs the pHHI twin once per dyad (seed 1000 + subject number, as in
config/subjects.tsv; variant = a row of the shipped twin_sensitivity design) and stores
the torque tables and ground truth in ``scratch`` (default /tmp/hapsal_seg); ``agree``
segments every stored trial with config/sections/segmentation.yaml (optionally overriding
``segmentation.hhi`` keys with a JSON object) and prints the pooled agreement.
"""

from __future__ import annotations

import json
import pickle
import sys
from pathlib import Path

import yaml

from hapsal.config_models import typed
from hapsal.io.schema import PARTNERS
from hapsal.segmentation.agreement import agreement, agreement_table
from hapsal.segmentation.auto import expected_sequence, segment_trial
from hapsal.torque.summation import torque_table
from hapsal.twin import hhi
from hapsal.twin import variants as sens

ROOT = Path(__file__).resolve().parents[1]


def simulate(which: str, subjects: list[str], scratch: Path) -> None:
    order = yaml.safe_load((ROOT / "config/config.yaml").read_text())["hhi"]["trial_order"]
    trials = [(f"T{i + 1:02d}", s) for i, s in enumerate(order)]
    cfg = hhi.load_config(ROOT / "config/sections/twin_hhi.yaml")
    if which != "default":
        ts = yaml.safe_load((ROOT / "config/sections/twin_sensitivity.yaml").read_text())[
            "twin_sensitivity"]
        design = sens.draw_variants(ts["parameters"], ts["m"], ts["seed"], ts["method"])
        cfg = typed("twin_hhi", sens.variant_config(
            cfg.as_dict(), sens.variant_values(design, which, list(ts["parameters"]))))
    out = scratch / which
    out.mkdir(parents=True, exist_ok=True)
    for s in subjects:
        sims = hhi.simulate_subject(cfg, s, 1000 + int(s[1:]), trials)
        recs = [{"scenario": x.meta["scenario"], "truth": x.truth,
                 "table": torque_table(x.data, x.meta["sensors"], PARTNERS["hhi"])}
                for x in sims]
        with open(out / f"{s}.pkl", "wb") as fh:
            pickle.dump(recs, fh)


def agree(which: str, override: dict, scratch: Path, by_sequence: bool = False) -> None:
    """Pooled agreement of every stored trial; ``by_sequence``: also pooled per matched
    sequence (Table 2.1's order or a documented alternative), to see where misses sit."""
    cfg = yaml.safe_load((ROOT / "config/sections/segmentation.yaml").read_text())[
        "segmentation"]
    cfg["hhi"].update(override)
    cfg = typed("segmentation", cfg, "config/sections/segmentation.yaml")  # as a stage takes it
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


if __name__ == "__main__":
    cmd, which = sys.argv[1], sys.argv[2]
    if cmd == "simulate":
        simulate(which, sys.argv[3].split(","),
                 Path(sys.argv[4] if len(sys.argv) > 4 else "/tmp/hapsal_seg"))
    else:
        by_sequence = "--by-sequence" in sys.argv
        argv = [a for a in sys.argv if a != "--by-sequence"]
        over = json.loads(argv[3]) if len(argv) > 3 else {}
        scratch = Path(argv[4] if len(argv) > 4 else "/tmp/hapsal_seg")
        for w in which.split(","):
            agree(w, over, scratch, by_sequence)
