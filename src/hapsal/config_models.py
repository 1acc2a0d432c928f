"""Typed models of every config key: the single source of the config schemas.

One pydantic model per section of :data:`hapsal.config.SECTIONS` and
:data:`hapsal.config.OPTIONAL_SECTIONS` (``config/sections/<name>.yaml``) and one for the
core keys of ``config/config.yaml``. Each field states its type, bounds, allowed values,
default and description (units in the key name, as in the config: ``_s``, ``_m``, ``_N``,
``_Nm``, ``_hz`` ...). ``extra="forbid"`` (:class:`Closed`) where an unknown key is an error,
``extra="allow"`` (:class:`Open`) where the schemas always let extra keys through.

The JSON schemas in ``workflow/schemas/`` are *generated* from these models
(:func:`hapsal.config_schemas.generate_schemas`, ``hapsal config schemas --write``) and
validated with jsonschema by :func:`hapsal.config.validate_config` and Snakemake alike; a
test fails when the committed files differ from what the models generate.

Conventions: a field typed ``X | MISSING = MISSING`` is optional without a default (the key
may be left out and nothing is filled in); a field with a plain default is optional and the
validator fills the default in; a field without a default is required. JSON Schema
keywords pydantic does not express (``uniqueItems``, ``contains``, ``minProperties``,
``dependentRequired``) are given as ``json_schema_extra``.
"""

from __future__ import annotations

import functools
import types
import typing
from typing import Annotated, Any, Literal

from pydantic import (
    MISSING,
    BaseModel,
    ConfigDict,
    Field,
    PrivateAttr,
    RootModel,
    StringConstraints,
)

from hapsal import protocol
from hapsal.config import ConfigError, params_dict, section_dict
from hapsal.io import schema as io_schema

# ----------------------------------------------------------------------------- base models


class _Section(BaseModel):
    """A part of the config as a stage receives it (:func:`typed`): attribute access
    to the values passed, in their types; a field the rule did not pass raises
    :class:`hapsal.config.ConfigError` naming it instead of falling back to a default."""

    _where: str = PrivateAttr("")
    _what: str = PrivateAttr("config")
    _raw: Any = PrivateAttr(None)

    def __getattr__(self, item: str) -> Any:
        if item in type(self).__pydantic_fields__:
            where = object.__getattribute__(self, "__pydantic_private__") or {}
            section, _, rest = f"{where.get('_where', '')}.{item}".lstrip(".").partition(".")
            raise ConfigError(
                f"{where.get('_what', 'config')}: {section}.{rest}: not passed by the rule. "
                f"Fix: add '{rest}' to the rule's stage_params({section!r}, ...) in "
                "workflow/rules/, or run the stage by hand with --config FILE (the whole "
                "config).")
        return super().__getattr__(item)

    def origin(self) -> str:
        """Where the values came from (``--params-json``, a config file ...), as errors name
        it; a section derived from this one (a variant) keeps it."""
        return self._what

    def as_dict(self) -> Any:
        """The mapping this part was built from, in the config's own key order (for
        provenance records and JSON params; do not modify it)."""
        return self._raw


class Closed(_Section):
    """An object whose unknown keys are errors (``additionalProperties: false``).

    ``defer_build``: a stage types its section without validating it (:func:`build`), so
    pydantic's validators are built only by the schema generator (less start-up per job)."""

    model_config = ConfigDict(extra="forbid", strict=True, defer_build=True)


class Open(_Section):
    """An object that lets unknown keys through (the twins' sections, as before)."""

    model_config = ConfigDict(extra="allow", strict=True, defer_build=True)


# ----------------------------------------------------------------------------- scalar types
Pos = Annotated[float, Field(gt=0)]
NonNeg = Annotated[float, Field(ge=0)]
Fraction = Annotated[float, Field(ge=0, le=1)]
OpenFraction = Annotated[float, Field(gt=0, lt=1)]
PosInt = Annotated[int, Field(ge=1)]
NonNegInt = Annotated[int, Field(ge=0)]
NonEmptyStr = Annotated[str, Field(min_length=1)]
Vec2 = Annotated[list[float], Field(min_length=2, max_length=2)]
Vec3 = Annotated[list[float], Field(min_length=3, max_length=3)]
PosVec3 = Annotated[list[Pos], Field(min_length=3, max_length=3)]
Mat3 = Annotated[list[Vec3], Field(min_length=3, max_length=3)]


def _lit(values: Any) -> Any:
    """``Literal[*values]`` (an enum of the given constants)."""
    return Literal[tuple(values)]


def _unique(**kw: Any) -> Any:
    return Field(json_schema_extra={"uniqueItems": True}, **kw)


# ============================================================================ core keys
class Stages(Closed):
    """Switch whole parts of the DAG off (default all on)."""

    chapter2: bool | MISSING = MISSING
    chapter3: bool | MISSING = MISSING
    report: bool | MISSING = MISSING


class Hhi(Closed):
    trial_order: Annotated[list[_lit(protocol.KNOWN_SCENARIOS["hhi"])], Field(
        min_length=1,
        description="scenario of each trial T01, T02, ... (same order for every dyad)")]
    sample_rate_hz: Pos


class Features(Closed):
    eps: Annotated[Pos, Field(
        description="denominator tolerance of the metrics (N or N*m); see features.metrics")]


class Figures(Closed):
    forward_marks: Annotated[list[PosInt], Field(
        description="forward-selection subset sizes shown in Figure 2.13 and kept in "
                    "classification_hhi.csv (our optimum is added)")]


class CoreConfig(Open):
    """hapsal workflow configuration. Core keys are defined here; each stage's section has
    its own schema in sections/<section>.schema.yaml, for every section of
    hapsal.config.SECTIONS (the one list; hapsal.config.validate_config applies them all). A
    wrong value stops the run with a message naming the key."""

    subjects: Annotated[str, Field(description="path of the subject sheet (TSV)")]
    paper_reference: Annotated[str, Field(description="YAML with the paper's headline figures")]
    stages: Stages | MISSING = MISSING
    hhi: Hhi
    features: Features
    twin_sensitivity: Annotated[dict[str, Any], Field(
        description="overrides of config/sections/twin_sensitivity.yaml (read by "
                    "workflow/rules/sensitivity.smk, merged there and validated with "
                    "sections/twin_sensitivity.schema.yaml; kept out of the default config "
                    "so that the default run's recorded config is unchanged)")] | MISSING = MISSING
    figures: Figures


# ============================================================================ io
Policy = Literal["error", "warn", "off"]
HhiColumn = _lit(io_schema.required_columns("hhi"))
HriColumn = _lit(io_schema.required_columns("hri"))


class Unit(RootModel[_lit(io_schema.UNIT_TABLE)]):
    """Declared unit of a raw column (hapsal.io.schema.UNIT_TABLE); a named definition, as
    workflow/schemas/import.schema.yaml refers to it."""

RecordedName = NonEmptyStr


class Orientation(Closed):
    format: Literal["euler_xyz", "quaternion_wxyz", "quaternion_xyzw", "matrix"]
    columns: Annotated[list[NonEmptyStr], Field(
        min_length=3, max_length=9,
        description="recorded column names in the format's order (3, 4 or 9)")] | MISSING = MISSING


class IoSensor(Closed):
    model_config = ConfigDict(json_schema_extra={"dependentRequired": {
        "range_force_n": ["range_torque_nm"], "range_torque_nm": ["range_force_n"]}})

    calibration: Annotated[_lit(io_schema.SENSOR_CALIBRATIONS), Field(
        description="ATI calibration (hapsal.io.schema.SENSOR_CALIBRATIONS)")] | MISSING = MISSING
    range_force_n: PosVec3 | MISSING = MISSING
    range_torque_nm: PosVec3 | MISSING = MISSING
    position_m: Vec3 | MISSING = MISSING
    rotation_sensor_to_object: Mat3 | MISSING = MISSING


class PerStudy(Closed):
    """Base of the per-study mappings of io."""


class ColumnMaps(PerStudy):
    hhi: dict[HhiColumn, RecordedName] | MISSING = MISSING
    hri: dict[HriColumn | Annotated[str, StringConstraints(pattern="^ctrl_")],
              RecordedName] | MISSING = MISSING


class Units(PerStudy):
    hhi: dict[HhiColumn, Unit] | MISSING = MISSING
    hri: dict[HriColumn, Unit] | MISSING = MISSING


class Orientations(PerStudy):
    hhi: Orientation | MISSING = MISSING
    hri: Orientation | MISSING = MISSING


class IoHhiSensors(Closed):
    E: IoSensor | MISSING = MISSING
    S: IoSensor | MISSING = MISSING


class IoHriSensors(Closed):
    H: IoSensor | MISSING = MISSING
    R: IoSensor | MISSING = MISSING


class IoSensors(Closed):
    hhi: IoHhiSensors | MISSING = MISSING
    hri: IoHriSensors | MISSING = MISSING


class SampleRateCheck(Closed):
    policy: Policy | MISSING = MISSING
    min_hz: Pos | MISSING = MISSING
    max_hz: Pos | MISSING = MISSING


class MinDurationCheck(Closed):
    policy: Policy | MISSING = MISSING
    hhi: NonNeg | MISSING = MISSING
    hri: NonNeg | MISSING = MISSING


class TimeGapCheck(Closed):
    policy: Policy | MISSING = MISSING
    max_samples: NonNegInt | MISSING = MISSING


class RangeCheck(Closed):
    policy: Policy | MISSING = MISSING


class SaturationCheck(Closed):
    policy: Policy | MISSING = MISSING
    min_samples: Annotated[int, Field(ge=2)] | MISSING = MISSING
    fraction: Annotated[float, Field(gt=0, le=1)] | MISSING = MISSING


class RestTiltCheck(Closed):
    policy: Policy | MISSING = MISSING
    window_s: Pos | MISSING = MISSING
    max_deg: Annotated[float, Field(gt=0, le=180)] | MISSING = MISSING


class CarryTiltCheck(Closed):
    policy: Policy | MISSING = MISSING
    max_deg: Annotated[float, Field(gt=0, le=180)] | MISSING = MISSING
    percentile: Annotated[float, Field(gt=0, le=100)] | MISSING = MISSING


class Checks(Closed):
    """Plausibility checks (hapsal.io.plausibility): error, warn or off each."""

    sample_rate: SampleRateCheck | MISSING = MISSING
    min_duration: MinDurationCheck | MISSING = MISSING
    time_gap: TimeGapCheck | MISSING = MISSING
    range: RangeCheck | MISSING = MISSING
    saturation: SaturationCheck | MISSING = MISSING
    rest_tilt: RestTiltCheck | MISSING = MISSING
    carry_tilt: CarryTiltCheck | MISSING = MISSING


class Io(Closed):
    """Raw-data import: column map, units, orientation, sensors, checks (hapsal.io)."""

    column_map: Annotated[ColumnMaps, Field(
        description="Per study: canonical column -> recorded column name; unlisted = identity.")]
    units: Annotated[Units, Field(
        description="Per study: default declared unit per canonical column (sidecar wins).")]
    orientation: Annotated[Orientations, Field(
        description="Per study: orientation format of the pose columns (sidecar wins).")]
    sensors: Annotated[IoSensors, Field(
        description="Per study and partner: calibration (and optional geometry) defaults.")]
    checks: Checks
    gap_policy: Annotated[Literal["error", "interpolate"], Field(
        description="Non-finite samples: 'error' reports them, 'interpolate' bridges short "
                    "gaps.")]
    max_gap_samples: Annotated[NonNegInt, Field(
        description="Longest run of non-finite samples bridged by linear interpolation.")]
    rate_tolerance: Annotated[float, Field(
        gt=0, le=0.5,
        description="Allowed relative deviation of 1/median(dt) from the sidecar "
                    "sample_rate_hz.")]


# ============================================================================ segmentation
def _d(text: str) -> Any:
    return Field(description=text)


class SegmentationHhi(Closed):
    smoothing_s: Annotated[Pos, _d("Centred moving-average window (s).")]
    rest_window_s: Annotated[Pos, _d("Resting height = median pos_x over the first seconds.")]
    lift_height_m: Annotated[NonNeg, _d("Airborne when pos_x exceeds rest by this (m).")]
    restrict_to_airborne: Annotated[bool, _d("Candidates only while airborne.")]
    ht_speed_threshold_m_s: Annotated[Pos, _d("HT: horizontal speed above (m/s).")]
    hr_yaw_rate_threshold_rad_s: Annotated[Pos, _d("HR: |yaw rate| above (rad/s).")]
    ct_force_threshold_N: Annotated[Pos, _d(
        "CT: opposing horizontal force rise above baseline (N).")]
    ct_max_speed_m_s: Annotated[Pos, _d("CT: horizontal speed below (m/s).")]
    cr_torque_threshold_Nm: Annotated[Pos, _d("CR: opposing tau_x rise above baseline (N m).")]
    cr_max_yaw_rate_rad_s: Annotated[Pos, _d("CR: |yaw rate| below (rad/s).")]
    ct_onset_force_N: Annotated[Pos, _d("CT extent: opposing force rise above (N).")]
    cr_onset_torque_Nm: Annotated[Pos, _d("CR extent: opposing torque rise above (N m).")]
    ct_max_excursion_m: Annotated[Pos, _d(
        "A conflict's horizontal pose range stays below (m).")]
    cr_max_excursion_rad: Annotated[Pos, _d("A conflict's yaw range stays below (rad).")]
    conflict_reference: Annotated[Literal["held_state", "trailing_quantile"], _d(
        "Reference of the conflict forces: departure from the held state (default) or "
        "opposition above a trailing quantile.")]
    conflict_axes: Annotated[Literal["grasp", "horizontal"], _d(
        "held_state: translation conflicts along the grasp axis z only (grasp), or in the "
        "horizontal plane with the rotation departure less half the handle-force couple "
        "(horizontal).")] = "grasp"
    reference_s: Annotated[Pos, _d(
        "Held state = median over this long after each considerable movement (s).")]
    release_fraction: Annotated[Fraction, _d(
        "A conflict ends when its departure falls below this share of its recent peak.")]
    release_window_s: Annotated[Pos, _d(
        "Trailing window of that peak (s).")]
    baseline_window_s: Annotated[Pos, _d("Trailing baseline window (s).")]
    baseline_quantile: Annotated[Fraction, _d("Rolling quantile used as baseline.")]
    split_dip_ratio: Annotated[Fraction, _d(
        "Split repeated HT/HR at dips below ratio x peaks; 0 disables.")]
    min_duration_s: Annotated[NonNeg, _d("Shortest kept episode (s).")]
    gap_close_s: Annotated[NonNeg, _d("Gaps shorter than this are closed (s).")]
    overlap_tolerance_s: Annotated[NonNeg, _d(
        "Allowed overlap with the previous matched episode (s), clipped.")]
    sequence_alternatives: Annotated[list[Literal["gave_way", "displaced"]], _d(
        "Documented departures from Table 2.1 the matcher accepts; [] = the table only.")]


class SegmentationEvents(Closed):
    """Event-based pHRI segmentation (method: events)."""

    reaction_s: Annotated[NonNeg, _d(
        "Visual choice reaction time after the screen shows a new target (s).")]
    smoothing_s: Annotated[Pos, _d(
        "Moving-average window of forces and motion for the WH->CP change point; shortest "
        "WH/CP part (s).")]


class SegmentationHri(Closed):
    method: Annotated[Literal["events", "forces"], _d(
        "events: split Table 3.1's sequence at the logged events (hapsal.segmentation.hri_events); "
        "forces: force-threshold candidates (hapsal.segmentation.auto).")]
    events: SegmentationEvents
    smoothing_s: Annotated[Pos, _d("Centred moving-average window (s).")]
    wh_speed_threshold_m_s: Annotated[Pos, _d("WH: planar speed above (m/s).")]
    direction_min_speed_m_s: Annotated[Pos, _d("Motion direction defined above this speed "
                                               "(m/s).")]
    cd_force_threshold_N: Annotated[Pos, _d("CD: opposing lateral forces above (N).")]
    cp_force_threshold_N: Annotated[Pos, _d("CP: opposing forces along the motion above (N).")]
    cp_after_peak_fraction: Annotated[Annotated[float, Field(gt=0, le=1)] | None, _d(
        "CP only after the speed first reached this share of its peak; null = anywhere.")]
    cp_window_before_stop_s: Annotated[Pos | None, _d(
        "If a number, CP only within this time before the final stop; null = anywhere.")]
    stop_speed_m_s: Annotated[Pos, _d("Final stop = last time the speed exceeds this (m/s).")]
    min_duration_s: Annotated[NonNeg, _d("Shortest kept episode (s).")]
    gap_close_s: Annotated[NonNeg, _d("Gaps shorter than this are closed (s).")]
    overlap_tolerance_s: Annotated[NonNeg, _d(
        "Allowed overlap with the previous matched episode (s), clipped.")]


class Segmentation(Closed):
    """Automatic behaviour segmentation thresholds and windows, per study
    (hapsal.segmentation.auto; Section 2.1.5 pHHI, Section 3.2.1.3 pHRI)."""

    hhi: SegmentationHhi
    hri: SegmentationHri


# ============================================================================ classification
class RandomForest(Open):
    """RandomForestClassifier keyword arguments (others are checked in code)."""

    n_estimators: PosInt | MISSING = MISSING
    criterion: Literal["gini", "entropy", "log_loss"] | MISSING = MISSING
    max_depth: PosInt | None | MISSING = MISSING
    n_jobs: int | None | MISSING = MISSING


class Svm(Open):
    """SVC keyword arguments (RBF kernel; inputs standardised)."""

    C: Pos | MISSING = MISSING
    gamma: Literal["scale", "auto"] | Pos | MISSING = MISSING


class Mlp(Open):
    """MLPClassifier keyword arguments (inputs standardised)."""

    hidden_layer_sizes: Annotated[list[PosInt], Field(min_length=1)] | MISSING = MISSING
    max_iter: PosInt | MISSING = MISSING


class Models(Closed):
    rf: RandomForest
    svm: Svm
    mlp: Mlp


class Bootstrap(Closed):
    n_boot: PosInt
    seed: NonNegInt
    level: Annotated[OpenFraction, _d(
        "Central coverage of the percentile intervals (0.95 = 95% CI).")]


class RepeatedSplits(Closed):
    """K repeated trial splits (hapsal.classification.repeated); k: 0 disables."""

    k: NonNegInt
    seed: NonNegInt
    scheme: Literal["one_repetition", "trials"]
    n_test_trials: PosInt


class Study(Closed):
    """Keys both studies' classification reads (``hapsal train-eval``: classes, default
    split, decimation rate). Base of :class:`HhiStudy` and :class:`HriStudy`."""

    classes: Annotated[list[NonEmptyStr], _unique(
        min_length=2, description="Behaviour labels in confusion-matrix order.")]
    test_trials: Annotated[
        Annotated[list[NonEmptyStr], _unique(min_length=1)] | Annotated[int, Field(ge=2)],
        _d("Test trial ids (all subjects), or an integer k = every k-th sorted trial.")]
    rate_hz: Annotated[Pos | None, _d(
        "Decimate to this rate before training (integer divisor of the recording rate); "
        "null = full rate.")]


class HhiStudy(Study):
    """``classification.hhi``: the shared keys plus the Chapter 2 analyses that only the pHHI
    study runs (forward selection 2.5.1, repeated splits, rate sensitivity, label ablation).
    All required: workflow/rules/common.smk builds the DAG from them."""

    forward_max: Annotated[int, Field(
        ge=1, le=30,
        description="Forward selection over the first 1..forward_max MDI-ranked "
                    "features.")]
    forward_chunk: Annotated[PosInt, _d(
        "Forward-selection subset sizes fitted per job (1 = one job per size).")]
    repeated_splits: RepeatedSplits
    rate_sensitivity_hz: Annotated[list[Pos], _unique(
        description="WPB trained at these rates (Hz) on the default split.")]
    label_ablation_feature_sets: Annotated[
        list[_lit(protocol.FEATURE_SET_NAMES)],
        _unique(description="Feature sets also trained/tested on the twins' ground-truth "
                            "labels; [] disables it.")]


class HriStudy(Study):
    """``classification.hri``: the shared keys only (Section 3.2.1.3: one train/test split, no
    forward selection or split analyses), so an hhi-only key here is an error."""


class Classification(Closed):
    """Classifiers, train/test protocol, decimation and bootstrap (Sections 2.4.2, 2.5,
    3.2.1.3)."""

    seed: Annotated[NonNegInt, _d("random_state of every classifier.")]
    models: Models
    bootstrap: Bootstrap
    hhi: HhiStudy
    hri: HriStudy


# ============================================================================ statistics
class Statistics(Closed):
    """One-way ANOVA with Tukey post-hoc tests and optional repeated-measures ANOVA
    (hapsal.statistics.anova; Section 3.2.2.1.1)."""

    alpha: Annotated[OpenFraction, _d(
        "Significance level of the study's tests: family-wise level of the Tukey "
        "simultaneous confidence intervals (Chapter 3) and the level of Chapter 2's "
        "'A beats B' claims (McNemar, repeated-split t-test; hapsal.classification.claims).")]
    effect_size: Annotated[Literal["none", "cohen", "hedges", "r", "eta_square", "odds_ratio",
                                   "AUC", "CLES"],
                           _d("Effect size reported by pingouin.pairwise_tukey.")]
    rm_correction: Annotated[bool, _d(
        "Report the Greenhouse-Geisser corrected p-value in rm_anova.")]


# ============================================================================ twin_hhi
Token = Annotated[str, StringConstraints(pattern=r"^(-|U|D|R_x[+-]|T_[yz][+-][:@][A-Za-z_]+)$")]


class Dist(Closed):
    """Truncated normal, clipped to [min, max]."""

    mean: float
    sd: NonNeg
    min: float
    max: float


class PerPartnerVec3(Open):
    E: Vec3
    S: Vec3


class HhiSensorPose(Open):
    position_m: Vec3
    rotation_sensor_to_object: Mat3


class HhiObject(Open):
    body_mass_kg: Pos
    handle_mass_kg: NonNeg
    sensor_mass_kg: NonNeg
    sensor_outboard_fraction: Fraction
    size_m: PosVec3
    handle_com_m: PerPartnerVec3
    grip_m: PerPartnerVec3


class HhiSensors(Open):
    E: HhiSensorPose
    S: HhiSensorPose
    noise_force_n: NonNeg
    noise_torque_nm: NonNeg
    bias_force_n: NonNeg
    bias_torque_nm: NonNeg
    resolution_force_n: Pos
    resolution_torque_nm: Pos
    range_force_n: PosVec3
    range_torque_nm: PosVec3


class Camera(Open):
    rate_hz: Annotated[float, Field(ge=1, le=1000)]
    noise_position_m: NonNeg
    noise_angle_rad: NonNeg


class Table(Open):
    stiffness_n_per_m: Annotated[float, Field(gt=0, le=1000000)]
    damping_ns_per_m: NonNeg
    tangential_damping_ns_per_m: NonNeg
    friction_coefficient: Annotated[float, Field(ge=0, le=5)]


class Task(Open):
    lift_height_m: Annotated[float, Field(ge=0.01, le=1)]
    d_red_m: Pos
    d_black_m: Pos
    red_direction_world: Vec3
    black_direction_world: Vec3
    rotation_deg: Annotated[float, Field(gt=0, le=180)]
    put_down_depth_m: Annotated[float, Field(ge=0, le=0.05)]
    release_s: Pos
    subject_script: Annotated[list[Token], Field(min_length=1)]


class HhiScenario(Closed):
    """One row of Table 2.1: the experimenter's script. The behaviours it is expected to
    produce are protocol facts (hapsal.protocol.EXPECTED_HHI), not config."""

    experimenter: Annotated[list[Token], Field(
        min_length=1, json_schema_extra={"contains": {"const": "D"}})]


class Primitives(Open):
    translation_base_s: NonNeg
    translation_speed_m_s: Pos
    rotation_base_s: NonNeg
    rotation_speed_rad_s: Pos
    vertical_base_s: NonNeg
    vertical_speed_m_s: Pos
    weight_ramp_s: Pos
    grip_ramp_s: Pos
    gate_free_m: NonNeg
    gate_stall_m: Pos
    gate_free_rad: NonNeg
    gate_stall_rad: Pos
    gate_max: Annotated[float, Field(ge=1)]
    skip_distance_m: NonNeg


class Hold(Open):
    __pydantic_extra__: dict[str, NonNeg]

    min_hold_s: NonNeg
    partner_quiet_force_n: NonNeg
    partner_quiet_torque_nm: NonNeg
    partner_quiet_dwell_s: NonNeg
    partner_active_force_n: NonNeg
    partner_active_torque_nm: NonNeg
    partner_active_time_s: NonNeg


class AgentSubject(Open):
    yield_error_m: Pos
    yield_error_rad: Pos
    follow_stiffness_factor: Fraction
    follow_time_constant_s: Pos
    follow_rot_time_constant_s: Pos
    follow_velocity_time_constant_s: Pos


class Agents(Open):
    max_force_n: Pos
    max_wrist_torque_nm: Pos
    tremor_cutoff_hz: Annotated[float, Field(ge=0.1, le=100)]
    quiet_speed_m_s: Pos
    quiet_rate_rad_s: Pos
    quiet_filter_s: Annotated[float, Field(ge=0.0001, le=5)]
    settle_dwell_s: NonNeg
    reaction_jitter_s: NonNeg
    speed_jitter: Annotated[float, Field(ge=0, le=0.5)]
    hold: Hold
    subject: AgentSubject


class InternalForce(Closed):
    """Squeeze (> 0) / stretch (< 0) force along the grip-to-grip axis."""

    dyad_mean_N: Dist
    within_trial_sd_N: NonNeg
    time_constant_s: Annotated[float, Field(ge=0.01)]


class ResolutionProbabilities(Closed):
    subject_yields: Fraction
    compromise: Fraction
    hold_weakens: Fraction


class Conflict(Closed):
    resolution_probabilities: ResolutionProbabilities
    draw_per: Literal["dyad", "trial"]
    compromise_fraction: Fraction
    hold_decay_time_s: Annotated[float, Field(ge=0.001)]


class PartnerDists(Open):
    __pydantic_extra__: dict[str, Dist]

    stiffness_n_per_m: Dist
    damping_ns_per_m: Dist
    rot_stiffness_nm_per_rad: Dist
    rot_damping_nms_per_rad: Dist
    reaction_time_s: Dist
    speed_factor: Dist
    force_noise_n: Dist
    grip_torque_nm: Dist
    weight_share: Dist
    ff_acc_gain: Dist


class SubjectDists(PartnerDists):
    yield_time_s: Dist
    post_yield_dwell_s: Dist


class Dyad(Open):
    experimenter: PartnerDists
    subject: SubjectDists
    amplitude_cv: Annotated[float, Field(ge=0, le=0.35)]
    speed_cv: Annotated[float, Field(ge=0, le=0.35)]


class HhiTruth(Open):
    decimation_s: Annotated[float, Field(ge=0.0001, le=0.1)]
    min_segment_s: NonNeg
    same_target_tolerance_m: Pos
    conflict_requires_static: bool
    static_excursion_m: Pos
    static_excursion_rad: Pos
    after_movement: Literal["pause", "conflict"]


class TwinHhi(Open):
    """Config section `twin_hhi` (pHHI digital twin, Chapter 2, Sections 2.1.1-2.1.5,
    Table 2.1). Defaults: config/sections/twin_hhi.yaml."""

    sample_rate_hz: Annotated[float, Field(ge=100, le=100000)]
    physics_substeps: Annotated[int, Field(ge=1, le=50)]
    beeps_s: Annotated[list[NonNeg], Field(min_length=2, max_length=2)]
    settle_after_end_s: NonNeg
    max_duration_s: Annotated[float, Field(ge=1, le=600)]
    gravity_m_s2: Pos
    object: HhiObject
    sensors: HhiSensors
    camera: Camera
    table: Table
    task: Task
    scenarios: Annotated[dict[str, HhiScenario], Field(json_schema_extra={"minProperties": 1})]
    primitives: Primitives
    agents: Agents
    internal_force: InternalForce
    conflict: Conflict
    dyad: Dyad
    truth: HhiTruth


# ============================================================================ twin_hri
class HriObject(Closed):
    mass_kg: Pos
    damping_Ns_m: NonNeg = 0.0
    com_offset_m: Vec3 | MISSING = MISSING


class HriSensorPose(Closed):
    position_m: Vec3
    rotation_sensor_to_object: Mat3


class HriSensors(Closed):
    H: HriSensorPose
    R: HriSensorPose
    noise_force_N: NonNeg
    noise_torque_Nm: NonNeg


class Targets(Open):
    __pydantic_extra__: dict[str, Vec2]

    A: Vec2
    B: Vec2
    C: Vec2
    D: Vec2
    E: Vec2
    F: Vec2


class Geometry(Closed):
    base_xy: Vec2
    height_m: float
    start: Vec2
    targets: Targets
    boundary_radius_m: Pos
    target_tolerance_m: Pos


class Controller(Closed):
    K_A: Pos
    tau_A: Pos
    motion_tau_s: Pos
    n: PosInt
    theta_thr: Pos
    estimator_min_force_N: Annotated[NonNeg, _d(
        "Force floor of the target estimator [N]; 0 = Section 3.1.3 (no floor).")] = 0.0
    estimator_ray: Annotated[Literal["settled_mean", "last_sample"], _d(
        "Ray direction of the target estimate: the buffer's circular mean (3.1.3) or the "
        "last sample's force.")] = "settled_mean"
    q_start: Annotated[Literal["trial_start", "estimate"], _d(
        "Q_START of eq. 3.2: the object's position at the trial start (3.1.3) or at the "
        "accepted estimate.")] = "trial_start"
    after_cp: Annotated[Literal["follower", "reestimate"], _d(
        "After a CP decision: stay a follower for the rest of the trial (3.1) or estimate a "
        "new target as after a CD.")] = "follower"
    d_t: Pos
    d_s: Pos
    xi: Pos
    fatt_ramp_s: Pos
    vote_window: PosInt
    vote_hop: PosInt


class HriDist(Closed):
    mean: float
    sd: NonNeg
    min: float | MISSING = MISSING
    max: float | MISSING = MISSING


class HriDistPos(Closed):
    mean: float
    sd: NonNeg
    min: Pos
    max: float | MISSING = MISSING


class Human(Closed):
    stiffness_N_m: HriDist
    damping_Ns_m: HriDist
    arm_mass_kg: HriDist
    integral_gain_N_m_s: HriDistPos
    force_max_N: HriDistPos
    feedback_delay_s: HriDistPos
    visual_reaction_s: HriDist
    mean_speed_m_s: HriDistPos
    force_noise_N: HriDist
    vertical_force_N: HriDist
    wrist_torque_noise_Nm: HriDist
    noise_tau_s: Pos
    integral_zone_m: NonNeg
    min_move_time_s: Pos
    gate_free_m: NonNeg
    gate_stall_m: Pos
    adaptation_rate_Ns_m_s: NonNeg
    adaptation_lag: Annotated[Literal["nominal_plan", "accepted_plan"], _d(
        "Plan the effort adaptation's lag is measured against (hapsal.twin.hri.human).")
    ] = "nominal_plan"
    integral_zone_reference: Annotated[Literal["target", "plan"], _d(
        "Final-positioning integral active near the target or near the plan.")] = "target"
    feedforward_prior_Ns_m: NonNeg
    start_reaction_s: HriDistPos


class HriTruth(Closed):
    same_target_tol_m: NonNeg
    same_line_tol_rad: NonNeg


HumanTargets = Annotated[list[str], Field(min_length=2, max_length=2)]
Progress = Annotated[float, Field(gt=0, le=1)] | None


class Familiarisation(Closed):
    robot: str
    human: HumanTargets


class TrainingScenario(Closed):
    robot: str
    human: HumanTargets
    switch_progress: Progress | MISSING = MISSING


class Training(Closed):
    repetitions: PosInt
    order_seed: int
    order: list[str] | None | MISSING = MISSING
    familiarisation: Familiarisation
    scenarios: dict[str, TrainingScenario]


class ValidationScenario(Closed):
    human: HumanTargets
    switch_progress: Progress | MISSING = MISSING


class Validation(Closed):
    repetitions: PosInt
    order_seed: int
    order: list[Annotated[list[str], Field(min_length=2, max_length=2)]] | None | MISSING = MISSING
    conditions: list[_lit(protocol.PAPER_CONDITIONS)]
    extra_conditions: list[Literal["C3_oracle"]] | None | MISSING = MISSING
    c2_robot_target: str
    scenarios: dict[str, ValidationScenario]


class HandoverSensitivity(Closed):
    """Hand-over sensitivity (ours; hapsal.hri.handover_sensitivity)."""

    times_s: Annotated[list[Pos], Field(min_length=1, description=(
        "Forced first hand-over times [s] of C3/C3_oracle."))] = [0.3, 0.5, 0.8, 1.2]
    subjects: Annotated[PosInt, _d("First N simulated validation subjects used.")] = 2
    repetitions: Annotated[PosInt, _d("Repetitions per scenario and run.")] = 1


class CohortRedraws(Closed):
    """Cohort re-draws (ours, not in `all`; hapsal.hri.cohorts)."""

    R: Annotated[PosInt, _d("Number of re-drawn validation cohorts.")] = 5


class Deviations(Closed):
    """The deviations table (ours; hapsal.hri.deviations, docs/chapter3_reading.md)."""

    repetitions: Annotated[PosInt, _d(
        "First N repetitions of each scenario x condition (C1, C2, C3_oracle) of the "
        "validation plan run per variant, for every simulated validation subject.")] = 2


class TwinHri(Closed):
    """pHRI digital twin and robot controller (hapsal.twin.hri, hapsal.hri; Chapter 3)."""

    sample_rate_hz: Pos
    max_duration_s: Pos
    switch_timeout_s: Pos
    park_wait_s: NonNeg
    task_threshold_frac: OpenFraction = 0.02
    task_window: Annotated[Literal["trial_end", "target_reached", "speed"], _d(
        "t_f of the task metrics (3.2.2.1.1): end of the trial (hold included), the logged "
        "target-reached event (hold excluded), or the last above-threshold sample.")
    ] = "trial_end"
    task_speed_filter_s: Annotated[NonNeg, _d(
        "Centred moving average of the speed before the 2% threshold test [s].")] = 0.1
    handover_sensitivity: HandoverSensitivity = HandoverSensitivity()
    cohort_redraws: CohortRedraws = CohortRedraws()
    deviations: Deviations = Deviations()
    object: HriObject
    sensors: HriSensors
    geometry: Geometry
    controller: Controller
    human: Human
    truth: HriTruth
    training: Training
    validation: Validation


# ============================================================================ twin_sensitivity
class TwinSensitivity(Closed):
    """M pHHI twin variants drawn from documented parameter ranges (not in `all`;
    hapsal.twin.variants; docs/twin_phhi.md, "Twin sensitivity analysis")."""

    m: Annotated[PosInt, _d("Number of variants (method sobol runs n(d+2) <= m of them).")]
    seed: Annotated[NonNegInt, _d("Seed of the design (scipy.stats.qmc).")]
    method: Annotated[Literal["lhs", "sobol"], _d(
        "lhs (Latin hypercube) or sobol (Saltelli design, Sobol indices).")]
    parameters: Annotated[
        dict[Annotated[str, StringConstraints(
            pattern=r"^[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)*$")],
            Annotated[list[float], Field(min_length=2, max_length=2)]],
        Field(description="Dotted twin_hhi key -> [lo, hi] range of the variant values.",
              json_schema_extra={"minProperties": 1})]


#: Model of each section of ``hapsal.config.SECTIONS`` + ``OPTIONAL_SECTIONS``.
SECTION_MODELS: dict[str, type[BaseModel]] = {
    "io": Io,
    "twin_hhi": TwinHhi,
    "segmentation": Segmentation,
    "classification": Classification,
    "twin_hri": TwinHri,
    "statistics": Statistics,
    "twin_sensitivity": TwinSensitivity,
}


# ============================================================================ typed sections
def _model_in(annotation: Any) -> tuple[str, type[_Section] | None]:
    """(kind, model) of a field annotation: ``("model", M)`` for ``M`` (or ``M | MISSING``,
    ``Annotated[M, ...]``), ``("dict", M)`` for ``dict[str, M]``, ``("list", M)`` for
    ``list[M]``, else ``("leaf", None)``: the value is kept as it is."""
    origin = typing.get_origin(annotation)
    if origin is Annotated:
        return _model_in(typing.get_args(annotation)[0])
    if origin in (typing.Union, types.UnionType):
        for arg in typing.get_args(annotation):
            kind, model = _model_in(arg)
            if model is not None:
                return kind, model
        return "leaf", None
    if origin in (dict, list):
        args = typing.get_args(annotation)
        kind, model = _model_in(args[-1]) if args else ("leaf", None)
        return (origin.__name__, model) if kind == "model" else ("leaf", None)
    if isinstance(annotation, type) and issubclass(annotation, _Section):
        return "model", annotation
    return "leaf", None


def _typed_value(annotation: Any, value: Any, where: str, what: str) -> Any:
    kind, model = _model_in(annotation)
    if kind == "model" and isinstance(value, dict):
        return build(model, value, where, what)
    if kind == "dict" and isinstance(value, dict):
        return {k: build(model, v, f"{where}.{k}", what) if isinstance(v, dict) else v
                for k, v in value.items()}
    if kind == "list" and isinstance(value, list):
        return [build(model, v, f"{where}.{i}", what) if isinstance(v, dict) else v
                for i, v in enumerate(value)]
    return value


@functools.cache
def _extra_item(model: type[_Section]) -> Any:
    """Type of an :class:`Open` model's unknown keys (its ``__pydantic_extra__``
    annotation, e.g. ``dict[str, Dist]``), Any when it declares none."""
    if not issubclass(model, Open):
        return Any
    hint = typing.get_type_hints(model, include_extras=True).get("__pydantic_extra__")
    return typing.get_args(hint)[-1] if hint is not None else Any


def build(model: type[_Section], data: dict, where: str, what: str = "config",
          extra: tuple[str, ...] = ()) -> _Section:
    """``data`` (already validated: the Snakefile's or :func:`hapsal.config_models.params_section`'s
    schema check) as an instance of ``model``, values kept exactly as given (no coercion, so
    the same config gives the same bytes). A field absent from ``data`` raises on access,
    unless it is optional without a default (``X | MISSING``), which reads as ``MISSING``.
    Unknown keys are kept where the model lets them through (:class:`Open`, typed by its
    ``__pydantic_extra__`` annotation) or where named in ``extra``."""
    fields = model.__pydantic_fields__
    values, extras = {}, {}
    extra_item = _extra_item(model)
    for key, value in data.items():
        if key in fields:
            values[key] = _typed_value(fields[key].annotation, value, f"{where}.{key}", what)
        else:
            extras[key] = _typed_value(extra_item, value, f"{where}.{key}", what)
    for key, field in fields.items():
        if key not in values and field.default is MISSING:
            values[key] = MISSING
    obj = model.__new__(model)
    object.__setattr__(obj, "__dict__", values)
    object.__setattr__(obj, "__pydantic_fields_set__", set(values))
    object.__setattr__(obj, "__pydantic_extra__", extras if (
        extras or model.model_config.get("extra") == "allow") else None)
    object.__setattr__(obj, "__pydantic_private__",
                       {"_where": where, "_what": what, "_raw": data})
    return obj


def typed(name: str, data: Any, what: str = "config", extra: tuple[str, ...] = ()) -> Any:
    """Section ``name`` (a key of :data:`SECTION_MODELS` or a core key: ``features``,
    ``figures``, ``hhi`` ...) of a validated config as its typed model (:func:`build`);
    anything not a mapping (a scalar core key) is returned as it is."""
    if not isinstance(data, dict):
        return data
    model = SECTION_MODELS.get(name)
    if model is None:
        field = CoreConfig.__pydantic_fields__.get(name)
        kind, model = _model_in(field.annotation) if field is not None else ("leaf", None)
        if kind != "model":
            return data
    return build(model, data, name, what, extra)


def params_section(name: str, data: Any, what: str = "--params-json",
                   extra: tuple[str, ...] = ()) -> Any:
    """A rule's part of a section (its ``--params-json``), checked for what it holds
    (:func:`hapsal.config.params_dict`) and typed (:func:`typed`)."""
    return typed(name, params_dict(name, data, what, extra), what, extra)


def section_config(files: tuple[str, ...] | list[str], name: str) -> Any:
    """Section ``name`` of the whole config (the default of the current directory with
    ``files`` merged over it, validated: :func:`hapsal.config.section_dict`), typed."""
    return typed(name, section_dict(files, name), str(files[-1]) if files else "config")
