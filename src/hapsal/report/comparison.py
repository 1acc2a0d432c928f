"""``results/paper_comparison.md``: the paper's headline figures beside ours, and whether
each qualitative claim holds. The paper's numbers come from ``config/paper_reference.yaml``.

Decision rules for the qualitative claims are stated in the output next to each verdict.

Inputs are named by role (:data:`INPUTS`: role -> what the file is; where the workflow puts
it is the workflow's own ``workflow/paper_comparison_inputs.yaml``);
:func:`paper_comparison` receives a mapping role -> path and reads only those files, so
the rule passes exactly its declared inputs and a reviewer can point any role at a file of
their choice. A Chapter is reported when its gate role is
given (``classification_hhi``, ``ci_hri``); roles marked optional add their section when
given and are left out otherwise.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import pandas as pd
import yaml

from hapsal.classification import claims
from hapsal.report.comparison_inputs import INPUTS  # role -> what the file is

#: the cohort re-draws' own report (``snakemake cohort_redraws_hri``, outside ``all``):
#: a file of its own, so that paper_comparison.md never depends on whether it ran
COHORT_REPORT = "results/cohort_redraws_hri.md"



def inputs_from_layout(results: str | Path, layout: Mapping[str, str],
                       prefix: str = "results/", roles: Mapping[str, str] = INPUTS,
                       what: str = "paper-comparison") -> dict[str, Path]:
    """Role -> path of every role of ``layout`` (role -> path, as the workflow writes it,
    starting with ``prefix``) whose file is present under the folder ``results``: a by-hand
    comparison of a whole results folder of that layout. ``roles``: the known roles (the
    comparison's by default; :mod:`hapsal.report.glance` passes its own); a path without
    ``prefix`` (a repository file such as the paper reference) is taken as it is."""
    root, out = Path(results), {}
    for role, rel in layout.items():
        if role not in roles:
            raise ValueError(f"{what} layout: role {role}: unknown. Fix: use one of "
                             f"{', '.join(roles)}.")
        if not rel.startswith(prefix):
            if Path(rel).is_file():
                out[role] = Path(rel)
            continue
        rel = rel[len(prefix):]
        if (root / rel).is_file():
            out[role] = root / rel
    return out


def check_inputs(inputs: Mapping[str, str | Path]) -> dict[str, Path]:
    """``inputs`` as role -> Path; an unknown role or a missing file is a one-line error."""
    out = {}
    for role, path in inputs.items():
        if role not in INPUTS:
            raise ValueError(f"paper-comparison: --input {role}=...: unknown role. Fix: use "
                             f"one of {', '.join(INPUTS)}.")
        if not Path(path).is_file():
            raise ValueError(f"{path}: paper-comparison input {role}: file not found. Fix: "
                             "give an existing file or leave the role out.")
        out[role] = Path(path)
    return out


def _dataset_rates(inputs: Mapping[str, Path], role: str) -> tuple[float | None, float | None]:
    """(training rate, recording rate) in Hz from a dataset's provenance (``hapsal
    dataset``); the training rate is None for every sample."""
    import json

    cfg = json.loads(_path(inputs, role).read_text())["config"]
    return cfg.get("rate_hz"), cfg.get("source_rate_hz")


def _path(inputs: Mapping[str, Path], role: str) -> Path:
    """The file of ``role``; a role a section needs but was not given is a one-line error."""
    if role not in inputs:
        raise ValueError(f"paper-comparison: input {role} ({INPUTS[role]}) is needed but "
                         f"was not given. Fix: pass --input {role}=<that file>.")
    return inputs[role]


def _read(inputs: Mapping[str, Path], role: str, **kw) -> pd.DataFrame:
    """The CSV of ``role`` (:func:`_path`)."""
    return pd.read_csv(_path(inputs, role), **kw)




def _fmt_ci(row: pd.Series, key: str, scale: float = 1.0, nd: int = 2) -> str:
    lo, hi = row.get(f"ci_{key}_low"), row.get(f"ci_{key}_high")
    if lo is None or pd.isna(lo):
        return "—"
    return f"[{lo * scale:.{nd}f}, {hi * scale:.{nd}f}]"


def _verdict(ok: bool | None) -> str:
    return {True: "holds", False: "does not hold", None: "not testable"}[ok]


#: Why the force-only sets no longer confuse HT and HR on the twin (issue 22 point 6),
#: measured on the default twin (6 dyads, 72 trials, ground-truth HT/HR frames; scratch
#: harness of the ch2seg branch, docs/segmentation_pHHI.md "HT and HR on the twin").
HT_HR_CAUSE = (
    "**Why force-only sets separate HT and HR on the twin.** The twin's partners turn the "
    "object mainly with their wrists: during ground-truth HR the measured handle torque "
    "|τ^m_x| averages 0.28 N m per partner while the lateral hand forces stay small "
    "(|F_y| 0.71 N for E, 0.64 N for S; the force couple |τ^c_x| = |r × F|_x is 0.11 N m). "
    "During HT the same forces are more than twice as large (|F_y| 1.67 / 1.39 N, net "
    "horizontal force 1.51 N against 0.68 N in HR), because they accelerate the object. So "
    "on the twin the force magnitudes alone tell the two apart. In the paper's data a person "
    "turning a 30 × 25 cm box by its handles also pushes and pulls the handles sideways (a "
    "force couple), which gives HR lateral forces like those of HT and makes force-only "
    "metrics confuse the two; the twin's wrist-dominated rotation (its agents' yaw "
    "impedance acts as a wrist torque, hapsal.twin.hhi) does not produce that couple. A "
    "twin change that drives part of the yaw through opposing lateral hand forces would "
    "test this explanation."
)


def hhi_section(ref: dict, inputs: Mapping[str, Path], alpha: float,
                ci_pct: str = "95%") -> list[str]:
    """Chapter 2 part from the ``*_hhi`` roles of ``inputs``; a McNemar p below ``alpha``
    (``statistics.alpha``) is significant; ``ci_pct`` labels the bootstrap intervals
    (``bootstrap.level``)."""
    cls = _read(inputs, "classification_hhi").set_index("run")
    loso_mean = _read(inputs, "loso_hhi").set_index("run").loc["L1O_mean"]
    lines = _hhi_accuracy_lines(ref, inputs, cls, loso_mean, ci_pct)
    rows = _hhi_claim_rows(ref, inputs, cls, loso_mean, alpha)
    rep = _read(inputs, "repeated_splits_claims_hhi") if "repeated_splits_claims_hhi" in \
        inputs else None
    lines += _hhi_claims_lines(inputs, rows, rep)
    if rep is not None:
        lines += robustness_section(inputs, rep, ci_pct)
    lines += matched_sequence_lines(inputs, "segmentation_agreement_hhi" in inputs
                                    and rep is not None)
    return lines


def _hhi_accuracy_lines(ref: dict, inputs: Mapping[str, Path], cls: pd.DataFrame,
                        lm: pd.Series, ci_pct: str) -> list[str]:
    """The accuracy/BER table of Table 2.3 and Figs. 2.8-2.10 beside ours."""
    lines = ["## Chapter 2 (pHHI): accuracy and BER", "",
             f"| run | paper acc. (%) | ours acc. (%) | {ci_pct} CI | paper BER | ours BER "
             f"| {ci_pct} CI |",
             "|---|---|---|---|---|---|---|"]

    def row(label, paper, r):
        lines.append(
            f"| {label} | {paper['accuracy']:.2f} | {r['accuracy_pct']:.2f} | "
            f"{_fmt_ci(r, 'accuracy', 100)} | {paper['ber']:.3f} | {r['ber']:.3f} | "
            f"{_fmt_ci(r, 'ber', 1, 3)} |"
        )

    for s, paper in ref["trial_split"].items():
        row(f"{s} (RF, trial split)", paper, cls.loc[f"{s}_rf"])
    lines.append(
        f"| WPB L1O (mean of folds ± SD) | {ref['loso_WPB']['accuracy']:.2f} | "
        f"{lm['accuracy_pct']:.2f} ± {lm['accuracy_pct_sd']:.2f} | — | "
        f"{ref['loso_WPB']['ber']:.3f} | {lm['ber']:.3f} ± {lm['ber_sd']:.3f} | — |"
    )
    if "ci_hhi" in inputs:
        ci = _read(inputs, "ci_hhi").set_index("run")
        if "L1O_pooled" in ci.index:
            r = ci.loc["L1O_pooled"].add_prefix("ci_")
            lines.append(
                f"| WPB L1O (pooled held-out predictions) | — | {100 * r['ci_accuracy']:.2f} | "
                f"{_fmt_ci(r, 'accuracy', 100)} | — | {r['ci_ber']:.3f} | "
                f"{_fmt_ci(r, 'ber', 1, 3)} |"
            )
    for n, paper in ref["forward_selection"].items():
        key = f"forward_{n}"
        if key in cls.index:
            row(f"WPB top-{n} MDI features", paper, cls.loc[key])
    for m in ("svm", "mlp"):
        if f"WPB_{m}" in cls.index:
            r = cls.loc[f"WPB_{m}"]
            lines.append(f"| WPB {m.upper()} (Fig. 2.10) | — | {r['accuracy_pct']:.2f} | "
                         f"{_fmt_ci(r, 'accuracy', 100)} | — | {r['ber']:.3f} | "
                         f"{_fmt_ci(r, 'ber', 1, 3)} |")
    fwd = cls[cls.index.str.startswith("forward_")]
    if len(fwd):
        best = fwd["accuracy_pct"].idxmax()
        lines += ["", f"Our forward-selection optimum: {fwd.loc[best, 'n_features']} feature(s), "
                  f"{fwd.loc[best, 'accuracy_pct']:.2f}% (paper: 25 features, 91.25%)."]
    return lines


def _hhi_claim_rows(ref: dict, inputs: Mapping[str, Path], cls: pd.DataFrame,
                    lm: pd.Series, alpha: float) -> list[tuple]:
    """(claim, verdict, evidence, key in the repeated-split claims table) of the default
    split, each by the rule of :mod:`hapsal.classification.claims`."""
    mdi = _read(inputs, "mdi_ranking_hhi")
    mcn = _read(inputs, "mcnemar_hhi")
    acc = cls["accuracy_pct"]

    def mcnemar_p(a, b):
        m = mcn[(mcn["a"] == a) & (mcn["b"] == b)]
        return float(m["pvalue"].iloc[0]) if len(m) else float("nan")

    def pair_results(claim):
        res = [(a, b, mcnemar_p(f"{a}_rf", f"{b}_rf")) for a, b in claims.PAIRS[claim]]
        return [claims.beats(acc[f"{a}_rf"], acc[f"{b}_rf"], p, alpha) for a, b, p in res], res

    rows = []
    for claim, label in (("plane > space", "Plane-based beats space-based (FPB>FSB, TPB>TSB, "
                          "WPB>WSB)"),
                         ("wrench > single modality", "Wrench beats force-only and torque-only "
                          "(WSB>FSB,TSB; WPB>FPB,TPB)")):
        ok, res = pair_results(claim)
        rows.append((label, all(ok), f"each pair: higher accuracy and McNemar p < "
                     f"{alpha:g} on the same test samples; p = "
                     + ", ".join(f"{p:.2g}" for *_, p in res),
                     (claim, "all pairs")))
    conf = {}
    for s in ("FSB", "FPB", "WPB"):
        c = _read(inputs, f"confusion_{s}_hhi").set_index("true")
        conf[s] = 0.5 * (c.loc["HT", "HR"] + c.loc["HR", "HT"])
    rows.append((
        "Force-only sets confuse HT and HR", claims.force_sets_confuse(conf),
        "mean HT↔HR confusion ≥ 10% and ≥ twice WPB's: FSB "
        f"{100 * conf['FSB']:.1f}%, FPB {100 * conf['FPB']:.1f}%, WPB {100 * conf['WPB']:.1f}%",
        ("force-only sets confuse HT and HR", None),
    ))
    gap = abs(lm["accuracy_pct"] - acc["WPB_rf"])
    rows.append((
        "L1O is close to the trial split (WPB)",
        claims.loso_close(lm["accuracy_pct"], acc["WPB_rf"]),
        f"L1O − trial split = {gap:.2f} points in absolute value (rule: ≤ 5; paper: 2.33)",
        ("L1O is close to the trial split (WPB)", None),
    ))
    top4 = list(mdi.sort_values("rank")["feature"][:4])
    rows.append((
        "Top four MDI features are torque features", claims.top4_torque(top4),
        f"our top four: {', '.join(top4)}; paper: {', '.join(ref['mdi_top4'])}",
        ("Top four MDI features are torque features", None),
    ))
    return rows


def _hhi_claims_lines(inputs: Mapping[str, Path], rows: list[tuple],
                      rep: pd.DataFrame | None) -> list[str]:
    """The claims table: default split, K repeated splits and, when a
    ``snakemake twin_sensitivity`` run left its claims, the twin variants."""
    sens = twin_variant_claims(inputs)
    lines = ["", "## Chapter 2: qualitative claims", "",
             "Default split (the paper table) and K repeated trial splits (same rule in "
             "every split; `results/tables/repeated_splits_claims_hhi.csv`)"
             + ("" if sens is None else
                f"; twin variants: the last `snakemake twin_sensitivity` run, "
                f"{int(sens['m'].max())} variants of the pHHI twin with the same rules "
                "(`results/sensitivity/claims.csv`, `results/sensitivity/summary.md`)")
             + ".", "",
             "| claim | default split | evidence | repeated splits |"
             + ("" if sens is None else " twin variants |"),
             "|---|---|---|---|" + ("" if sens is None else "---|")]
    for label, ok, evidence, key in rows:
        cells = f"| {label} | {_verdict(ok)} | {evidence} | {_repeated(rep, *key)} |"
        lines.append(cells if sens is None else f"{cells} {_variants(sens, *key)} |")
    if sens is None:
        lines += ["", NO_SENSITIVITY_RUN]
    return lines + ["", HT_HR_CAUSE]


#: What the claims table says when the comparison was built without a twin sensitivity
#: summary (role ``twin_sensitivity_claims_hhi``).
NO_SENSITIVITY_RUN = (
    "No `twin_sensitivity` run: the claims over twin variants (\"holds in x of M "
    "variants\") are not shown. `snakemake twin_sensitivity` (outside the default run; "
    "docs/twin_sensitivity.md) writes `results/sensitivity/claims.csv`, and the next "
    "`snakemake` adds its verdicts to this table as a column \"twin variants\"."
)

#: Columns the twin sensitivity claims summary must have
#: (:func:`hapsal.classification.robustness.claim_fractions`).
VARIANT_CLAIM_COLUMNS = ("claim", "criterion", "holds_in", "m")


def twin_variant_claims(inputs: Mapping[str, Path]) -> pd.DataFrame | None:
    """The claims summary of the last twin sensitivity run (role
    ``twin_sensitivity_claims_hhi``: ``claim, criterion, holds_in, m, fraction``, one row
    per claim and criterion, :func:`hapsal.classification.robustness.claim_fractions`), or
    None when the role is not given."""
    if "twin_sensitivity_claims_hhi" not in inputs:
        return None
    path = _path(inputs, "twin_sensitivity_claims_hhi")
    d = pd.read_csv(path)
    missing = [c for c in VARIANT_CLAIM_COLUMNS if c not in d.columns]
    if missing:
        raise ValueError(f"{path}: columns {missing}: missing (input "
                         "twin_sensitivity_claims_hhi: the claims summary of a twin "
                         "sensitivity run). Fix: rebuild it with `snakemake twin_sensitivity`"
                         " or leave the role out.")
    if d.empty:
        raise ValueError(f"{path}: no rows (input twin_sensitivity_claims_hhi). Fix: "
                         "rebuild it with `snakemake twin_sensitivity` or leave the role out.")
    return d


def _variants(sens: pd.DataFrame, claim: str, criterion: str | None) -> str:
    """'holds in x of M variants' for one claim: the row of ``criterion`` (the claim's last
    row, its decision rule, when None: :func:`hapsal.classification.repeated.claim_table`
    writes the rule after the claim's parts), then the claim's other rows as counts."""
    d = sens[sens["claim"] == claim]
    if d.empty:
        return "—"
    rule = d[d["criterion"] == criterion] if criterion else d.iloc[[-1]]
    if rule.empty:
        return "—"
    head = rule.iloc[-1]
    text = f"holds in {int(head['holds_in'])} of {int(head['m'])} variants"
    parts = d[d["criterion"] != head["criterion"]]
    if len(parts):
        text += " (" + ", ".join(f"{r.criterion}: {int(r.holds_in)}"
                                 for r in parts.itertuples()) + ")"
    return text


def matched_sequence_lines(inputs: Mapping[str, Path], under_agreement: bool) -> list[str]:
    """Trials per matched sequence (Table 2.1's or a documented alternative,
    :data:`hapsal.segmentation.auto.SEQUENCE_ALTERNATIVES`) from the per-trial table of
    role ``matched_sequences_hhi`` (:mod:`hapsal.segmentation.sequences`); a subsection of
    the segmentation agreement when that one precedes (``under_agreement``)."""
    if "matched_sequences_hhi" not in inputs:
        return []
    from hapsal.segmentation.auto import SEQUENCE_ALTERNATIVES
    from hapsal.segmentation.sequences import sequence_counts

    table = _read(inputs, "matched_sequences_hhi", dtype=str, keep_default_na=False)
    counts = sequence_counts(table)
    head = ("### Sequences" if under_agreement else "## Chapter 2: sequences")
    lines = ["", f"{head} matched by the segmentation", "",
             "Each trial's episodes are placed on Table 2.1's expected sequence or on a "
             "documented alternative (`segmentation.hhi.sequence_alternatives`; "
             "docs/segmentation_pHHI.md, \"Sequences that depart from Table 2.1\"); per trial "
             "in `results/hhi/segments/matched_sequences.csv`.", "",
             "| matched sequence | trials | share (%) | trials per scenario |",
             "|---|---|---|---|"]
    lines += [f"| {r.matched_sequence} | {r.trials} | {100 * r.share:.1f} | {r.scenarios} |"
              for r in counts.itertuples()]
    auto = table[table["method"] == "auto"]
    short = int((auto["missing"].astype(int) > 0).sum())
    lines += ["", f"{short} of {len(auto)} automatically segmented trials leave a Table 2.1 "
              "behaviour without an episode. Alternatives: "
              + "; ".join(f"`{k}`: {v}" for k, v in SEQUENCE_ALTERNATIVES.items())
              + (" (`table`: Table 2.1's sequence only; names joined by `+`: both "
                 "alternatives in one trial; `annotation`: a manual annotation replaced the "
                 "matcher).")]
    return lines


def _repeated(rep: pd.DataFrame | None, claim: str, criterion: str | None) -> str:
    """'holds in x of K splits' for one claim, with the paired tests across splits."""
    if rep is None:
        return "—"
    d = rep[rep["claim"] == claim]
    if d.empty:
        return "—"
    rule = d[d["criterion"] == criterion] if criterion else d[d["verdict"] == "no test"]
    head = rule.iloc[-1]
    text = f"holds in {int(head['holds_in'])} of {int(head['k'])} splits"
    tests = d[d["verdict"] != "no test"]
    if len(tests):
        text += "; corrected paired t-test across splits: " + ", ".join(
            f"{r.criterion} {r.mean_diff_pct:+.1f} pts, p = {r.pvalue:.2g}"
            if pd.notna(r.pvalue) else f"{r.criterion}: not testable"
            for r in tests.itertuples())
    return text


def robustness_section(inputs: Mapping[str, Path], rep: pd.DataFrame,
                       ci_pct: str = "95%") -> list[str]:
    """Repeated splits, training rate and label source (beyond the paper)."""
    lines = []
    summary = _read(inputs, "repeated_splits_summary_hhi")
    cls = _read(inputs, "classification_hhi").set_index("run")
    runs = _read(inputs, "repeated_splits_hhi", dtype={"split": str})
    k = int(summary["k"].max())
    n_test = len(str(runs["test_trials"].iloc[0]).split(","))
    lines += ["", f"## Chapter 2: {k} repeated trial splits", "",
              f"Each split holds out {n_test} trial(s) of every subject "
              "(`classification.hhi.repeated_splits`; test trials per split in "
              "`results/tables/repeated_splits_hhi.csv`). Mean ± SD and the 2.5–97.5 "
              "percentile range over the splits; the default split is the paper table's.", "",
              "| set | default acc. (%) | mean ± SD acc. (%) | 2.5–97.5% | default BER | "
              "mean ± SD BER | 2.5–97.5% |", "|---|---|---|---|---|---|---|"]
    for r in summary.itertuples():
        d = cls.loc[f"{r.feature_set}_rf"]
        lines.append(
            f"| {r.feature_set} | {d['accuracy_pct']:.2f} | {100 * r.accuracy_mean:.2f} ± "
            f"{100 * r.accuracy_sd:.2f} | [{100 * r.accuracy_p_low:.2f}, "
            f"{100 * r.accuracy_p_high:.2f}] | {d['ber']:.3f} | {r.ber_mean:.3f} ± "
            f"{r.ber_sd:.3f} | [{r.ber_p_low:.3f}, {r.ber_p_high:.3f}] |")
    splits = runs.drop_duplicates("split")[["split", "test_trials"]]
    lines += ["", "Test trials per split: " + "; ".join(
        f"{r.split}: {r.test_trials.replace(',', ' ')}" for r in splits.itertuples()) + "."]
    if "rate_sensitivity_hhi" in inputs:
        rt = _read(inputs, "rate_sensitivity_hhi")
        lines += ["", "## Chapter 2: training-rate sensitivity (WPB, default split)", "",
                  f"| rate (Hz) | train / test samples | accuracy (%) | {ci_pct} CI | BER |",
                  "|---|---|---|---|---|"]
        lines += [f"| {r.rate_hz:g} | {r.n_train} / {r.n_test} | {r.accuracy_pct:.2f} | "
                  f"[{r.accuracy_pct_low:.2f}, {r.accuracy_pct_high:.2f}] | {r.ber:.3f} |"
                  for r in rt.itertuples()]
    if "label_ablation_hhi" in inputs:
        ab = _read(inputs, "label_ablation_hhi")
        lines += ["", "## Chapter 2: label-source ablation (twin only)", "",
                  "The same forests trained and tested on the twins' ground-truth segments "
                  "instead of the automatic segmentation (default split; the default "
                  "pipeline never uses the ground truth for labels).", "",
                  f"| set | labels | accuracy (%) | {ci_pct} CI | BER | recall HT / CT / HR / CR |",
                  "|---|---|---|---|---|---|"]
        lines += [f"| {r.feature_set} | {r.labels} | {r.accuracy_pct:.2f} | "
                  f"[{r.accuracy_pct_low:.2f}, {r.accuracy_pct_high:.2f}] | {r.ber:.3f} | "
                  + " / ".join(f"{getattr(r, f'recall_{c}'):.2f}" for c in
                               ("HT", "CT", "HR", "CR")) + " |" for r in ab.itertuples()]
    if "segmentation_agreement_hhi" in inputs:
        sg = _read(inputs, "segmentation_agreement_hhi").rename(columns={"class": "behaviour"})
        lines += ["", "## Chapter 2: automatic segmentation vs the twins' ground truth", "",
                  "| class | recall | precision |", "|---|---|---|"]
        lines += [f"| {r.behaviour} | {r.recall:.3f} | {r.precision:.3f} |"
                  for r in sg.itertuples()]
        lines += ["", f"Frame accuracy (non-pause) {sg['accuracy'].iloc[0]:.3f}, Cohen's κ "
                  f"{sg['kappa'].iloc[0]:.3f}."]
    lines += segmentation_readings_lines(inputs)
    lines += segmentation_by_resolution_lines(inputs)
    return lines


def segmentation_by_resolution_lines(inputs: Mapping[str, Path]) -> list[str]:
    """The configured segmentation's agreement per way the twin's conflicts ended (ours;
    :func:`hapsal.segmentation.agreement.agreement_by_group` over ``twin.conflict_mode``),
    and how many twin trials ran into the duration cap (``twin_trials_hhi``)."""
    if "segmentation_by_resolution_hhi" not in inputs:
        return []
    br = _read(inputs, "segmentation_by_resolution_hhi")
    lines = ["", "### By how the twin's conflicts ended (ours, twin only)", "",
             "The protocol had the subject give way: \"they should aid him to complete the "
             "task in case they felt conflicts\" (Section 2.1.3). The twin also ends conflicts "
             "by a compromise or by the experimenter's hold weakening, assumptions of its "
             "own (`twin_hhi.conflict.resolution_probabilities`). The configured "
             "segmentation per resolution (`results/tables/"
             "segmentation_by_resolution_hhi.csv`; `all` is the table above):", "",
             "| resolution | trials | recall CT | recall CR | κ | share of truth CT | "
             "share of missed CT |", "|---|---|---|---|---|---|---|"]
    for group, g in br.groupby("group", sort=False):
        by = g.set_index("class")

        def cell(c: str, col: str, by=by) -> str:
            return f"{by.loc[c, col]:.3f}" if c in by.index else "n/a"

        lines.append(f"| {group} | {int(g['trials'].iloc[0])} | {cell('CT', 'recall')} | "
                     f"{cell('CR', 'recall')} | {g['kappa'].iloc[0]:.3f} | "
                     f"{cell('CT', 'share_of_truth')} | {cell('CT', 'share_of_misses')} |")
    if "twin_trials_hhi" in inputs:
        tt = _read(inputs, "twin_trials_hhi")
        capped = int((tt["ended"] == "cap").sum())
        lines += ["", f"{capped} of {len(tt)} simulated trials ran into the duration cap "
                  "(`results/tables/twin_trials_hhi.csv`, column `ended`)."]
    return lines


def segmentation_readings_lines(inputs: Mapping[str, Path]) -> list[str]:
    """The segmentation under each reading of the conflict direction (ours;
    :mod:`hapsal.segmentation.readings`): recall of every class and kappa per reading."""
    if "segmentation_readings_hhi" not in inputs:
        return []
    rd = _read(inputs, "segmentation_readings_hhi")
    classes = list(dict.fromkeys(rd["class"]))
    lines = ["", "### The two readings of a conflict's direction (ours, twin only)", "",
             "Section 2.1.5: translation conflicts are \"changes in forces applied in the "
             "direction of conflict\", \"in opposite directions to each other along z-axis\". "
             "`grasp` reads z only (a lateral opposition shows in the torques); `horizontal` "
             "reads the horizontal plane and takes from the rotation departure half the "
             "couple of the handle forces (`segmentation.hhi.conflict_axes`; "
             "`results/tables/segmentation_readings_hhi.csv`, docs/segmentation_pHHI.md). "
             "Same trials, same truth; the configured reading is the table above.", "",
             "| reading | configured | " + " | ".join(f"recall {c}" for c in classes)
             + " | precision CT | κ |", "|---|---|" + "---|" * len(classes) + "---|---|"]
    for reading, g in rd.groupby("reading", sort=False):
        by = g.set_index("class")
        lines.append(f"| {reading} | {'yes' if bool(g['configured'].iloc[0]) else 'no'} | "
                     + " | ".join(f"{by.loc[c, 'recall']:.3f}" for c in classes)
                     + f" | {by.loc['CT', 'precision']:.3f} | {g['kappa'].iloc[0]:.3f} |")
    return lines


# Significance statements of Section 3.2.2.1.1: (metric, scenario, A, B, relation)
# relation ">" / "<": A significantly higher / lower than B; "ns": not significant.
HRI_STATEMENTS = [
    ("V_AVE", "ES2", "C2", "C1", ">"), ("V_AVE", "ES2", "C3", "C1", ">"),
    ("V_AVE", "ES3", "C2", "C1", ">"), ("V_AVE", "ES3", "C3", "C1", ">"),
    ("TCT", "ES2", "C2", "C1", "<"), ("TCT", "ES2", "C3", "C1", "<"),
    ("TCT", "ES3", "C2", "C1", "<"), ("TCT", "ES3", "C3", "C1", "<"),
    ("V_AVE", "ES1", "C2", "C1", "ns"), ("V_AVE", "ES1", "C3", "C1", "ns"),
    ("TCT", "ES1", "C2", "C1", "ns"), ("TCT", "ES1", "C3", "C1", "ns"),
    ("V_AVE", "ES1", "C3", "C2", "ns"), ("V_AVE", "ES2", "C3", "C2", "ns"),
    ("V_AVE", "ES3", "C3", "C2", "ns"), ("TCT", "ES1", "C3", "C2", "ns"),
    ("TCT", "ES2", "C3", "C2", "ns"), ("TCT", "ES3", "C3", "C2", "ns"),
    ("F_H_AVE", "ES2", "C3", "C1", "<"), ("F_H_AVE", "ES2", "C3", "C2", "<"),
    ("F_H_AVE", "ES3", "C3", "C1", "<"), ("F_H_AVE", "ES3", "C3", "C2", "<"),
    ("F_H_AVE", "ES1", "C3", "C1", "<"),
    ("F_H_AVE", "ES1", "C2", "C1", "<"), ("F_H_AVE", "ES1", "C2", "C3", "<"),
    ("F_H_AVE", "ES2", "C2", "C1", ">"), ("F_H_AVE", "ES3", "C2", "C1", ">"),
    ("P_AVE", "ES1", "C2", "C1", "<"), ("P_AVE", "ES1", "C3", "C1", "<"),
    ("P_AVE", "ES2", "C3", "C2", "<"),
]


def _pair(tukey: pd.DataFrame, metric: str, scenario: str, a: str, b: str):
    t = tukey[(tukey["metric"] == metric) & (tukey["scenario"] == scenario)]
    m = t[(t["A"] == a) & (t["B"] == b)]
    if len(m):
        r = m.iloc[0]
        return float(r["diff"]), float(r["p_tukey"])
    m = t[(t["A"] == b) & (t["B"] == a)]
    if len(m):
        r = m.iloc[0]
        return -float(r["diff"]), float(r["p_tukey"])
    return None


def _reduction(means: pd.DataFrame, metric: str, a: str, b: str) -> float:
    return 100.0 * (means.loc[b, metric] - means.loc[a, metric]) / means.loc[b, metric]


def _parking_lines(tm: pd.DataFrame) -> list[str]:
    if "parked" not in tm.columns:
        return []
    capped = tm[~tm["parked"].astype(bool)]
    c2es3 = tm[(tm["condition"] == "C2") & (tm["scenario"] == "ES3")]
    ok = int(c2es3["parked"].astype(bool).sum())
    line = (f"Parking check: {ok} of {len(c2es3)} C2/ES3 trials parked (the robot pulls toward "
            "B while the human parks at C); ")
    if capped.empty:
        line += f"no trial of the {len(tm)} hit the time cap."
    else:
        line += (f"{len(capped)} of {len(tm)} trials hit the time cap: "
                 + ", ".join(f"{r.subject}/{r.trial} ({r.scenario} {r.condition})"
                             for r in capped.itertuples()) + ".")
    return ["", line]


def _oracle_lines(inputs: Mapping[str, Path]) -> list[str]:
    if "tukey_oracle_hri" not in inputs:
        return []
    tk = _read(inputs, "tukey_oracle_hri")
    lines = ["", "C3_oracle (ours) against C3 and C1 (Tukey over all four conditions; "
             "A − B and p):", "", "| metric | scenario | C3_oracle − C3 | C3_oracle − C1 |",
             "|---|---|---|---|"]
    for metric in ("V_AVE", "TCT", "F_H_AVE", "P_AVE"):
        for sc in sorted(tk["scenario"].unique()):
            cells = []
            for other in ("C3", "C1"):
                res = _pair(tk, metric, sc, "C3_oracle", other)
                cells.append("—" if res is None else f"{res[0]:.3g}, p = {res[1]:.2g}")
            lines.append(f"| {metric} | {sc} | {cells[0]} | {cells[1]} |")
    return lines


def _online_lines(inputs: Mapping[str, Path]) -> list[str]:
    if "online_quality_hri" not in inputs:
        return []
    oq = _read(inputs, "online_quality_hri")
    lines = ["", "### Online classification in the loop (ours, not in the paper)", "",
             "Against the twin's ground truth (`results/tables/online_quality_hri.csv`): "
             "decision accuracy = share of the voting buffer's decisions equal to the truth; "
             "WH proactive = share of ground-truth WH time after the first target estimate "
             "with the robot proactive; latency = ground-truth CD/CP onset (robot proactive) "
             "to the switch to follower; false switches = switches during ground-truth WH. "
             "After a CD/CP decision the robot is a follower by design (until it re-estimates "
             "after a CD, for the rest of the trial after a CP), so in ES2/ES3 the WH "
             "proactive share stays below 1 even for the oracle.",
             "", "| condition | scenario | decision acc. | WH proactive | conflicts detected "
             "| latency (s) | false switches / trial |", "|---|---|---|---|---|---|---|"]
    for r in oq.itertuples():
        lat = "—" if pd.isna(r.latency_mean_s) else f"{r.latency_mean_s:.2f}"
        lines.append(f"| {r.condition} | {r.scenario} | {r.pp_accuracy:.3f} | "
                     f"{r.wh_proactive_frac:.2f} | {r.detected}/{r.conflicts} | {lat} | "
                     f"{r.false_switches_per_trial:.2f} |")
    es1 = oq[(oq["condition"] == "C3") & (oq["scenario"] == "ES1")]
    if len(es1):
        r = es1.iloc[0]
        verdict = "most" if r.wh_proactive_frac >= 0.5 else "less than half"
        lines += ["", f"In ES1 (pure harmony) the C3 robot was proactive during {verdict} of "
                  f"the WH time after its target estimate ({100 * r.wh_proactive_frac:.0f}%)."]
        if r.false_switches_per_trial > 0:
            lines[-1] += (
                f" Measured cause: {r.false_switches_per_trial:.2f} false switches to follower "
                f"per trial ({int(r.false_CP)} on a CP decision, after which the robot stays a "
                f"follower by design, {int(r.false_CD)} on CD), on average "
                f"{r.false_switch_delay_mean_s:.2f} s after the hand-over, i.e. at one of the "
                "first votes; the forest's raw predictions in the 20 samples after the "
                f"hand-over were WH {100 * r.handover_raw_WH:.0f}%, CD "
                f"{100 * r.handover_raw_CD:.0f}%, CP {100 * r.handover_raw_CP:.0f}%.")
            orc = oq[(oq["condition"] == "C3_oracle") & (oq["scenario"] == "ES1")]
            if len(orc):
                n = float(orc.iloc[0].votes_per_trial)
                lines[-1] += (
                    f" A trial that stays proactive takes about {n:.0f} decisions (C3_oracle); "
                    "if each erred independently at C3's decision accuracy of "
                    f"{100 * r.pp_accuracy:.1f}%, all of them would be right in "
                    f"{100 * r.pp_accuracy ** n:.0f}% of the trials, and a single wrong one ends "
                    "the help.")
        lines += ["", f"Mean first target estimate at {r.t_estimate_s:.2f} s (the follower "
                  "phase before it is not helped), "
                  f"{100 * r.target_error_m:.1f} cm from the human's target on average (the "
                  "ray/boundary intersection of the settled force direction)."]
    return lines


def handover_sensitivity_lines(inputs: Mapping[str, Path]) -> list[str]:
    """The hand-over sensitivity table (ours, twin-only; :mod:`hapsal.hri.handover_sensitivity`):
    C3 / C3_oracle reductions of F_H_AVE and P_AVE against C1 with the first hand-over forced
    at fixed times, beside the measured hand-over (median and quartiles of its times)."""
    if "handover_sensitivity_hri" not in inputs:
        return []
    hs = _read(inputs, "handover_sensitivity_hri")
    lines = ["", "### Hand-over sensitivity (ours, twin-only, not in the paper)", "",
             "How much of the C3 effect depends on when the robot turns proactive "
             "(`results/tables/handover_sensitivity_hri.csv`, figure "
             "`results/figures/handover_sensitivity_hri`): the first hand-over forced at a "
             "fixed time toward the human's initial target (a perfect target), against C1 "
             "over the same subjects, scenarios and repetitions; `measured` = the "
             "estimator's own hand-over (median [quartiles] of its times).", "",
             "| condition | hand-over | trials | hand-over time (s) | F_H_AVE red. vs C1 (%) "
             "| P_AVE red. vs C1 (%) |", "|---|---|---|---|---|---|"]
    order = hs.assign(_m=hs["handover"] == "measured").sort_values(
        ["condition", "_m", "forced_handover_s"], kind="stable")
    for r in order.itertuples():
        if r.handover == "measured":
            when = (f"{r.handover_median_s:.2f} [{r.handover_q25_s:.2f}, "
                    f"{r.handover_q75_s:.2f}]")
        else:
            when = f"{r.forced_handover_s:.2f} (forced)"
        lines.append(f"| {r.condition} | {r.handover} | {r.trials} | {when} | "
                     f"{r.F_H_AVE_reduction_vs_C1_pct:.2f} | {r.P_AVE_reduction_vs_C1_pct:.2f} |")
    return lines


def hri_rate_lines(inputs: Mapping[str, Path], ci_pct: str = "95%") -> list[str]:
    """The pHRI forest at its training rate and at the control rate (role
    ``rate_sensitivity_hri``: the last ``snakemake hri_rate_125`` run, outside ``all``)."""
    if "rate_sensitivity_hri" not in inputs:
        return []
    rt = _read(inputs, "rate_sensitivity_hri")
    return ["", "Training rate of the pHRI forest (ours; the last `snakemake hri_rate_125` "
            "run, `results/tables/rate_sensitivity_hri.csv`; 24/8 split, tested at the rate "
            "it was trained at):", "",
            f"| rate (Hz) | train / test samples | accuracy (%) | {ci_pct} CI | BER |",
            "|---|---|---|---|---|",
            *[f"| {r.rate_hz:g} | {r.n_train} / {r.n_test} | {r.accuracy_pct:.2f} | "
              f"[{r.accuracy_pct_low:.2f}, {r.accuracy_pct_high:.2f}] | {r.ber:.3f} |"
              for r in rt.itertuples()]]


def deviations_lines(inputs: Mapping[str, Path]) -> list[str]:
    """The deviations table measured in this run (ours; :mod:`hapsal.hri.deviations`): per
    variant the C3_oracle and C2 reductions against C1, windows ``trial_end``
    [``target_reached``], the effect against ``old`` and the first hand-over. The rule
    ``deviations_hri`` is outside ``all`` (docs/speed.md section 7): without the role, one
    line says how to add the table."""
    if "deviations_hri" not in inputs:
        return ["", "The deviations table (ours, twin-only: each reading of the text that "
                "the project makes its own changed alone, docs/chapter3_reading.md): not in "
                "this run, it is outside the default run for its budget. `snakemake --cores 2 "
                "deviations_hri` measures it; the next `snakemake` adds it here."]
    dv = _read(inputs, "deviations_hri")
    nan = float("nan")
    by = {(r.variant, r.window): r for r in dv.itertuples()}

    def pair(variant: str, col: str) -> str:
        a, b = (getattr(by[variant, w], col, nan) for w in ("trial_end", "target_reached"))
        return "—" if pd.isna(a) else f"{a:.2f} [{b:.2f}]"

    lines = ["", "### The deviations table, measured (ours, twin-only)", "",
             "Each reading of the text that the project makes its own changed alone "
             "(`results/tables/deviations_hri.csv`; the sentences are quoted in "
             "docs/chapter3_reading.md). C3_oracle stands in for C3 (no forest: control "
             "separated from classification); reductions against C1 in %, window "
             "`trial_end` [`target_reached`]; effect = the variant's C3_oracle reduction "
             "minus `old`'s (`alt_*` rows: minus `new`'s; points, `trial_end`); hand-over "
             "= mean time of the first "
             "turn proactive. Trials per variant: "
             f"{int(dv['trials'].iloc[0])}.", "",
             "| variant | what changes | F_H_AVE red. | P_AVE red. | effect "
             "(force / power) | hand-over (s) | C2 vs C1 F_H_AVE red. |",
             "|---|---|---|---|---|---|---|"]
    for variant in dict.fromkeys(dv["variant"]):
        te = by[variant, "trial_end"]
        ref = "new" if str(variant).startswith("alt_") else "old"
        lines.append(
            f"| {variant} | {te.label} | "
            f"{pair(variant, 'F_H_AVE_reduction_C3_oracle_vs_C1_pct')} | "
            f"{pair(variant, 'P_AVE_reduction_C3_oracle_vs_C1_pct')} | "
            f"{getattr(te, f'F_H_AVE_effect_vs_{ref}_pp', nan):+.2f} / "
            f"{getattr(te, f'P_AVE_effect_vs_{ref}_pp', nan):+.2f} | "
            f"{te.handover_mean_s:.2f} | {pair(variant, 'F_H_AVE_reduction_C2_vs_C1_pct')} |")
    lines += ["", "Paper (C3 vs C1): F_H_AVE 42.65 %, P_AVE 46.27 %; C2 between C1 and C3."]
    return lines


#: columns of the cohort re-draws' summary (:func:`hapsal.hri.cohorts.summarise_cohorts`)
COHORT_SUMMARY_COLUMNS = ("kind", "metric", "scenario", "A", "B", "relation", "cohorts")


def cohort_summary(inputs: Mapping[str, Path]) -> pd.DataFrame | None:
    """The summary of the last ``snakemake cohort_redraws_hri`` run (role
    ``cohort_redraws_summary_hri``), or None when the role is not given."""
    if "cohort_redraws_summary_hri" not in inputs:
        return None
    path = _path(inputs, "cohort_redraws_summary_hri")
    d = pd.read_csv(path, keep_default_na=False, na_values=[""])
    missing = [c for c in (*COHORT_SUMMARY_COLUMNS, "holds_in", "mean", "min", "max")
               if c not in d.columns]
    if missing or d.empty:
        raise ValueError(f"{path}: " + (f"columns {missing}: missing" if missing else
                                        "no rows") + " (input cohort_redraws_summary_hri: the "
                         "summary of a cohort re-draw run). Fix: rebuild it with `snakemake "
                         "cohort_redraws_hri` or leave the role out.")
    return d


def _cohort_holds(cohorts: pd.DataFrame, metric: str, scenario: str, a: str, b: str,
                  rel: str) -> str:
    """'x of R' for one Section 3.2.2.1.1 statement; '—' if the run did not test it."""
    m = cohorts[(cohorts["kind"] == "statement") & (cohorts["metric"] == metric)
                & (cohorts["scenario"] == scenario) & (cohorts["A"] == a)
                & (cohorts["B"] == b) & (cohorts["relation"] == rel)]
    if m.empty:
        return "—"
    return f"{int(m['holds_in'].iloc[0])} of {int(m['cohorts'].iloc[0])}"


def _cohort_reduction(cohorts: pd.DataFrame, metric: str, a: str, b: str) -> str:
    """'mean [min, max]' (%) of one reduction over the cohorts; '—' if absent."""
    m = cohorts[(cohorts["kind"] == "reduction") & (cohorts["metric"] == metric)
                & (cohorts["A"] == a) & (cohorts["B"] == b)]
    if m.empty:
        return "—"
    r = m.iloc[0]
    return f"{r['mean']:.2f} [{r['min']:.2f}, {r['max']:.2f}]"


def cohort_pointer_lines(cohorts: pd.DataFrame | None = None) -> list[str]:
    """Where the statements over re-drawn cohorts come from. The target
    ``cohort_redraws_hri`` is outside ``all``: the rule reads its summary only when a run
    left one (as on disk, like the twin variants), and says so when none did."""
    if cohorts is None:
        return ["", "Statements over re-drawn validation cohorts (\"holds in x of R\", ours): "
                "no `snakemake cohort_redraws_hri` run yet (not part of the default run); "
                "after one, the next `snakemake` adds a \"re-drawn cohorts\" column to the "
                f"two tables above; the run's own report is `{COHORT_REPORT}`."]
    R = int(cohorts["cohorts"].max())
    return ["", f"\"Re-drawn cohorts\": the last `snakemake cohort_redraws_hri` run, the "
            f"validation cohort drawn R = {R} times with new subject seeds, the trained "
            "forest online in C3 (`results/tables/cohort_redraws_hri_summary.csv`; report "
            f"`{COHORT_REPORT}`)."]


def cohort_redraws_report(summary: pd.DataFrame) -> str:
    """:data:`COHORT_REPORT` from the cohort re-draws' summary
    (:func:`hapsal.hri.cohorts.summarise_cohorts`): every Section 3.2.2.1.1 statement as
    "holds in x of R" and the four reductions (mean [min, max] over the cohorts)."""
    st = summary[summary["kind"] == "statement"]
    red = summary[summary["kind"] == "reduction"]
    R = int(summary["cohorts"].max()) if len(summary) else 0
    rel = {"<": "lower", ">": "higher", "ns": "not significant"}
    lines = ["# Chapter 3 statements over re-drawn validation cohorts (ours)", "",
             f"The validation cohort re-drawn R = {R} times with new subject seeds "
             "(`hapsal.hri.cohorts`; `twin_hri.cohort_redraws.R`), the trained forest online "
             "in C3; per cohort the paper's Tukey family as in `results/paper_comparison.md`.",
             "", "| metric | scenario | statement | holds in |", "|---|---|---|---|"]
    for r in st.itertuples():
        stmt = f"{r.A} vs {r.B}: {rel.get(r.relation, r.relation)}"
        lines.append(f"| {r.metric} | {r.scenario} | {stmt} | {int(r.holds_in)} of "
                     f"{int(r.cohorts)} |")
    if len(st):
        every = int((st["holds_in"] == st["cohorts"]).sum())
        lines += ["", f"{every} of {len(st)} statements hold in every cohort."]
    lines += ["", "Reductions (mean over the trials of a condition, %; A relative to B):", "",
              "| metric | A vs B | mean | min | max |", "|---|---|---|---|---|"]
    for r in red.itertuples():
        lines.append(f"| {r.metric} | {r.A} vs {r.B} | {r.mean:.2f} | {r.min:.2f} | "
                     f"{r.max:.2f} |")
    return "\n".join(lines) + "\n"


def hri_section(ref: dict, inputs: Mapping[str, Path], alpha: float,
                ci_pct: str = "95%") -> list[str]:
    """Chapter 3 part from the ``*_hri`` roles of ``inputs``; a Tukey p below ``alpha``
    (``statistics.alpha``) is significant."""
    lines = ["", "## Chapter 3 (pHRI)", ""]
    ci = _read(inputs, "ci_hri").set_index("run")
    r = ci.loc["WPB_rf"]
    import json

    if "dataset_prov_hri" in inputs:
        rate, source = _dataset_rates(inputs, "dataset_prov_hri")
        lines += [(f"The pHRI forest trains and tests on features decimated to {rate:g} Hz "
                   f"and classifies online at the {source:g} Hz control rate" if rate else
                   "The pHRI forest trains and tests on every sample of the control rate")
                  + " (`classification.hri.rate_hz`; `snakemake hri_rate_125` adds the "
                  "forest at the control rate: `results/tables/rate_sensitivity_hri.csv`).", ""]

    m = json.loads(_path(inputs, "metrics_hri").read_text())
    p = ref["training_WPB"]
    lines += [f"| run | paper acc. (%) | ours acc. (%) | {ci_pct} CI | paper BER | ours BER "
              f"| {ci_pct} CI |",
              "|---|---|---|---|---|---|---|",
              f"| WH/CD/CP RF, WPB, 24/8 split | {p['accuracy']:.2f} | "
              f"{100 * m['accuracy']:.2f} | {_fmt_ci(r.add_prefix('ci_'), 'accuracy', 100)} | "
              f"{p['ber']:.3f} | {m['ber']:.3f} | {_fmt_ci(r.add_prefix('ci_'), 'ber', 1, 3)} |"]
    lines += hri_rate_lines(inputs, ci_pct)
    if "task_metrics_hri" not in inputs:
        return lines
    tm = _read(inputs, "task_metrics_hri")
    means = tm.groupby("condition")[["F_H_AVE", "P_AVE"]].mean()
    oracle = "C3_oracle" in means.index
    cohorts = cohort_summary(inputs)
    lines += ["", "Reductions (mean over all validation trials of a condition; reduction of A "
              "relative to B = 100·(B − A)/B; F_H_AVE and P_AVE in the xy plane):", "",
              "| metric | vs | paper C3 (%) | ours C3 (%) |"
              + (" ours C3_oracle (%) |" if oracle else "")
              + ("" if cohorts is None else " ours C3, re-drawn cohorts: mean [min, max] |"),
              "|---|---|---|---|" + ("---|" if oracle else "")
              + ("" if cohorts is None else "---|")]
    for metric, paper in ref["reductions_pct"].items():
        for other in ("C1", "C2"):
            row = (f"| {metric} | {other} | {paper[f'C3_vs_{other}']:.2f} | "
                   f"{_reduction(means, metric, 'C3', other):.2f} |")
            if oracle:
                row += f" {_reduction(means, metric, 'C3_oracle', other):.2f} |"
            if cohorts is not None:
                row += f" {_cohort_reduction(cohorts, metric, 'C3', other)} |"
            lines.append(row)
    tukey = _read(inputs, "tukey_hri")
    lines += ["", "Significance statements of Section 3.2.2.1.1 (Tukey over C1–C3 as in the "
              f"paper, p < {alpha:g}):", "",
              "| metric | scenario | statement | ours: diff (A−B), p | verdict |"
              + ("" if cohorts is None else " re-drawn cohorts |"),
              "|---|---|---|---|---|" + ("" if cohorts is None else "---|")]
    n_hold = 0
    for metric, sc, a, b, rel in HRI_STATEMENTS:
        res = _pair(tukey, metric, sc, a, b)
        if res is None:
            ok, ev = None, "—"
        else:
            d, pv = res
            ok = statement_holds(d, pv, rel, alpha)
            ev = f"{d:.3g}, {pv:.3g}"
        n_hold += bool(ok)
        stmt = f"{a} vs {b}: " + {"<": "lower", ">": "higher", "ns": "not significant"}[rel]
        row = f"| {metric} | {sc} | {stmt} | {ev} | {_verdict(ok)} |"
        if cohorts is not None:
            row += f" {_cohort_holds(cohorts, metric, sc, a, b, rel)} |"
        lines.append(row)
    lines += ["", f"{n_hold} of {len(HRI_STATEMENTS)} statements hold in our twin."]
    lines += metric_window_lines(tm, ref)
    lines += analysis_readings_lines(tm, alpha)
    lines += _parking_lines(tm)
    lines += _oracle_lines(inputs)
    lines += _online_lines(inputs)
    lines += handover_sensitivity_lines(inputs)
    lines += deviations_lines(inputs)
    lines += cohort_pointer_lines(cohorts)
    lines += analysis_choice(inputs, alpha)
    return lines


#: the two readings of t_f ("the ending time of the trial", 3.2.2.1.1); task_metrics.py
WINDOW_READINGS = {
    "trial_end": "t_f = end-of-trial message (the 2-s stay at the target included)",
    "target_reached": "t_f = logged target-reached event (the stay excluded)",
}


def metric_window_lines(tm: pd.DataFrame, ref: dict) -> list[str]:
    """Both metric-window readings side by side (``<metric>_trial_end`` and
    ``<metric>_target_reached`` columns of the task-metrics table): mean per condition of
    F_H_AVE, P_AVE, V_AVE, TCT and the reductions C3 vs C1/C2 and C2 vs C1 (ours, in %;
    positive = lower in the first condition, for V_AVE this means slower)."""
    lines = ["", "Task metrics as in 3.2.2.1.1, forces and power in the xy plane (\"We "
             "concentrated on the forces applied in the xy plane\"): t_i = first sample whose "
             "object speed (centred 0.1-s moving average) exceeds 2% of the trial's maximum; "
             "t_f = \"the ending time of the trial\", read two ways (the statistics above use "
             "`twin_hri.task_window`; see "
             "docs/chapter3_reading.md); TCT = t_f − t_i."]
    cols = [f"{m}_{w}" for w in WINDOW_READINGS for m in ("F_H_AVE", "P_AVE", "V_AVE", "TCT")]
    if not set(cols) <= set(tm.columns):
        return lines
    conds = [c for c in ("C1", "C2", "C3", "C3_oracle") if c in set(tm["condition"])]
    means = tm.groupby("condition")[cols].mean()
    pairs = [("C3", "C1"), ("C3", "C2"), ("C2", "C1")]
    if "C3_oracle" in conds:
        pairs.append(("C3_oracle", "C1"))
    lines += ["", "| reading | metric | " + " | ".join(f"mean {c}" for c in conds) + " | "
              + " | ".join(f"{a} vs {b} (%)" for a, b in pairs) + " | paper C3 vs C1 (%) |",
              "|---|---|" + "---|" * (len(conds) + len(pairs) + 1)]
    paper = ref.get("reductions_pct", {})
    for w in WINDOW_READINGS:
        for m in ("F_H_AVE", "P_AVE", "V_AVE", "TCT"):
            c = f"{m}_{w}"
            red = {(a, b): (_reduction(means, c, a, b) if {a, b} <= set(means.index)
                            else float("nan")) for a, b in pairs}
            p = paper.get(m, {}).get("C3_vs_C1")
            lines.append(f"| {w} | {m} | " + " | ".join(f"{means.loc[k, c]:.4g}" for k in conds)
                         + " | " + " | ".join(f"{v:.2f}" for v in red.values())
                         + f" | {'—' if p is None else f'{p:.2f}'} |")
    lines += ["", "Readings: " + "; ".join(f"{k}: {v}" for k, v in WINDOW_READINGS.items())
              + "."]
    return lines


def statements_holding(tukey: pd.DataFrame, alpha: float) -> int:
    """How many of the :data:`HRI_STATEMENTS` hold in a Tukey table (``p < alpha``)."""
    n = 0
    for metric, sc, a, b, rel in HRI_STATEMENTS:
        res = _pair(tukey, metric, sc, a, b)
        n += res is not None and statement_holds(*res, rel, alpha)
    return n


def analysis_readings_lines(tm: pd.DataFrame, alpha: float) -> list[str]:
    """Two readings of Section 3.2.2.1.1 the formulas leave open, each changed alone against
    the default (xy force, subject means): ``|F_H|`` over x, y, z (column ``F_H_AVE_xyz``)
    and trials instead of subject means as the unit of the ANOVA/Tukey. Per reading: the
    F_H_AVE reductions of C3 vs C1 / C2 (%, trial means) and the statements that hold."""
    from hapsal.statistics.task_performance import TASK_METRICS, task_statistics

    need = {"F_H_AVE_xyz", "subject", "scenario", "condition", *TASK_METRICS}
    if not need <= set(tm.columns) or not {"C1", "C2", "C3"} <= set(tm["condition"]):
        return []
    xyz = tm.drop(columns="F_H_AVE").rename(columns={"F_H_AVE_xyz": "F_H_AVE"})
    readings = [("default: \\|F_H\\| in the xy plane, subject means", tm, "subject"),
                ("\\|F_H\\| over x, y, z (`F_H_AVE_xyz`)", xyz, "subject"),
                ("trials as the unit (no subject means)", tm, "trial")]
    lines = ["", "### Two readings of the analysis (ours)", "",
             "The formulas of 3.2.2.1.1 name no plane for \\|F_H\\| (\"We concentrated on the "
             "forces applied in the xy plane\" is said of Figure 3.9), and \"a one-way ANOVA "
             "with Tukey corrected post-hoc tests\" does not say whether a case is a subject "
             "or a trial. Each reading changed alone (docs/chapter3_reading.md, rows 13-14):",
             "", "| reading | F_H_AVE C3 vs C1 (%) | F_H_AVE C3 vs C2 (%) | statements holding |",
             "|---|---|---|---|"]
    for name, table, unit in readings:
        means = table.groupby("condition")[["F_H_AVE"]].mean()
        tukey = task_statistics(table, list(TASK_METRICS), alpha, unit=unit)["tukey"]
        lines.append(f"| {name} | {_reduction(means, 'F_H_AVE', 'C3', 'C1'):.2f} | "
                     f"{_reduction(means, 'F_H_AVE', 'C3', 'C2'):.2f} | "
                     f"{statements_holding(tukey, alpha)} of {len(HRI_STATEMENTS)} |")
    return lines


def statement_holds(diff: float, p: float, rel: str, alpha: float) -> bool:
    """Verdict of one significance statement: ``rel`` is ``"<"``/``">"`` (A significantly
    lower/higher than B: ``p < alpha`` and the sign of ``diff = A - B``) or ``"ns"`` (no
    significant difference: ``p >= alpha``)."""
    if rel == "ns":
        return bool(p >= alpha)
    return bool(p < alpha and (diff > 0) == (rel == ">"))


def analysis_choice(inputs: Mapping[str, Path], alpha: float) -> list[str]:
    """Which ANOVA fits the design, and whether the two analyses disagree (beyond paper);
    significance is ``p < alpha``. Roles ``anova_hri`` and (optional) ``rm_anova_hri``."""
    one = _read(inputs, "anova_hri")
    rm = _read(inputs, "rm_anova_hri") if "rm_anova_hri" in inputs else pd.DataFrame()
    lines = ["", "### One-way vs repeated-measures ANOVA", ""]
    if "p_GG_corr" not in rm.columns:
        return lines + ["Repeated-measures ANOVA not available for this subject set "
                        "(see results/tables/rm_anova_hri.csv)."]
    m = one.merge(rm, on=["scenario", "metric"], suffixes=("_one", "_rm"))
    sig_one = m["p_unc_one"] < alpha
    sig_rm = m["p_GG_corr"] < alpha
    differ = m.loc[sig_one != sig_rm, ["scenario", "metric"]]
    lines.append(
        "Every subject performed every condition, so the design is within-subject and the "
        "repeated-measures ANOVA (Greenhouse–Geisser corrected) is the analysis that fits; "
        "the paper's one-way ANOVA treats the conditions as independent groups and ignores "
        f"the between-subject variance. Significance at p < {alpha} agrees in "
        f"{len(m) - len(differ)} of {len(m)} scenario × metric cells"
        + ("." if differ.empty else "; it differs in: "
           + ", ".join(f"{r.scenario}/{r.metric}" for r in differ.itertuples()) + ".")
    )
    return lines


def ci_label(inputs: Mapping[str, Path]) -> str:
    """``"95%"`` for intervals of ``level`` 0.95: the level the bootstrap tables record
    (``classification.bootstrap.level``; roles ``ci_hhi``, ``ci_hri``), 95% when none has one."""
    for role in ("ci_hhi", "ci_hri"):
        if role in inputs:
            levels = _read(inputs, role).get("level")
            if levels is not None and len(levels):
                return f"{100 * float(levels.iloc[0]):g}%"
    return "95%"


def paper_comparison(reference: str | Path, inputs: Mapping[str, str | Path],
                     alpha: float) -> str:
    """The whole ``paper_comparison.md`` from the files ``inputs`` (role -> path, roles of
    :data:`INPUTS`; nothing else is read); ``alpha`` is ``statistics.alpha``."""
    ref = yaml.safe_load(Path(reference).read_text())
    inputs = check_inputs(inputs)
    ci_pct = ci_label(inputs)
    lines = [
        "# Paper comparison",
        "",
        "Our numbers come from the digital twins (simulated dyads and subjects), not the "
        "original recordings; the twins were not tuned to the paper's figures. CIs are "
        f"{ci_pct} "
        "subject-clustered bootstrap intervals. Paper figures: `config/paper_reference.yaml`.",
        "",
    ]
    if "classification_hhi" in inputs:
        if "dataset_prov_hhi" in inputs:
            rate, _ = _dataset_rates(inputs, "dataset_prov_hhi")
            lines += [f"Chapter 2 classifiers train and test on features decimated to "
                      f"{rate:g} Hz" if rate else "Chapter 2 classifiers use the full 1 kHz "
                      "stream", "(`classification.hhi.rate_hz`; features are computed at the "
                      "recording rate).", ""]
        lines += hhi_section(ref["hhi"], inputs, alpha, ci_pct)
    if "ci_hri" in inputs:
        lines += hri_section(ref["hri"], inputs, alpha, ci_pct)
    return "\n".join(lines) + "\n"
