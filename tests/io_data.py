"""Shared set-up of the raw-data I/O tests (tests/io/, and the CLI and feature-level tests
that read through ``hapsal.io``).

Three kinds of input, each built here once:

- *canonical frames* (:func:`make_frame`, :func:`make_sidecar`, :func:`write_trial`): short
  trials already in canonical columns and SI units, at the study's rate, with the hapsal
  sidecar beside them (docs/data_formats.md);
- a *foreign export* (:func:`write_subject`): another lab's recording -- two 6-axis F/T
  sensors at 120 Hz, the lab's own column names, torques in N*mm, positions in mm, time in
  ms or no time column at all, orientation as a w-last quaternion, and no hapsal sidecar --
  read through a per-subject ``import.yaml`` (:func:`spec`);
- *feature-level tables* (:func:`feature_values`): the 30 plane-based features of Section
  2.3 in the package order, for the feature-level entry point.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import yaml
from recorded_data import CONFIG, ROOT, trial_frame
from scipy.spatial.transform import Rotation

from hapsal.features.sets import plane_based_names
from hapsal.io import atomic
from hapsal.io.schema import CANONICAL_UNITS, PARTNERS, required_columns

# ------------------------------------------------------------------------ canonical frames
#: The studies' nominal sample rates (Sections 2.1.1 and 3.1): pHHI 1 kHz, pHRI 125 Hz.
STUDY_RATE_HZ = {"hhi": 1000.0, "hri": 125.0}


def rot_x(angle: float) -> list[list[float]]:
    """The rotation matrix about x by ``angle`` rad, as a sidecar's nested list."""
    c, s = np.cos(angle), np.sin(angle)
    return [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]


def make_frame(study: str = "hhi", n: int = 50, seed: int = 0) -> pd.DataFrame:
    """Canonical frame with deterministic random channel values at the study rate.

    Scales are those of a handled object (forces ~5 N, torques ~0.1 N*m, pose ~1 cm /
    0.1 rad), well inside the sensors' calibrated ranges.
    """
    rng = np.random.default_rng(seed)
    cols = required_columns(study)
    scale = np.array([5.0 if "_F" in c else 0.1 if "_T" in c else 0.01 for c in cols])
    data = rng.normal(size=(n, len(cols))) * scale
    data[:, 0] = np.arange(n) / STUDY_RATE_HZ[study]
    return pd.DataFrame(data, columns=cols)


def make_sidecar(study: str = "hhi", units: dict | None = None) -> dict:
    """Sidecar of a :func:`make_frame` trial: canonical units unless ``units`` is given."""
    first, second = PARTNERS[study]
    return {
        "study": study,
        "subject": "s01",
        # no "trial": it is the file name (trial.parquet, struct.mat, ...)
        "scenario": "Sc4" if study == "hhi" else "TS1",
        "sample_rate_hz": STUDY_RATE_HZ[study],
        "units": dict(units)
        if units is not None
        else {c: CANONICAL_UNITS[c] for c in required_columns(study)},
        "sensors": {
            first: {"position_m": [0.0, 0.0, 0.17], "rotation_sensor_to_object": rot_x(0.5)},
            second: {"position_m": [0.0, 0.0, -0.17], "rotation_sensor_to_object": rot_x(-0.5)},
        },
        "source": "simulated",
    }


def write_trial(
    tmp_path: Path,
    df: pd.DataFrame,
    suffix: str = ".parquet",
    sidecar: dict | None = None,
    study: str = "hhi",
) -> Path:
    """Write ``trial<suffix>`` (parquet or csv) and its ``trial.json`` sidecar."""
    path = tmp_path / f"trial{suffix}"
    if suffix == ".parquet":
        atomic.write_parquet(df, path)
    elif suffix == ".csv":
        df.to_csv(path, index=False)
    else:
        raise AssertionError(suffix)
    atomic.write_json(
        sidecar if sidecar is not None else make_sidecar(study), path.with_suffix(".json")
    )
    return path


def io_section() -> dict:
    """The shipped io section with the minimum-duration check off: the tests that use it
    read 4-50-sample frames (that check, like the other plausibility checks, is tested with
    full-length trials in tests/io/test_plausibility.py)."""
    cfg = yaml.safe_load((ROOT / "config/sections/io.yaml").read_text())["io"]
    cfg["checks"]["min_duration"].update(hhi=0.0, hri=0.0)
    return cfg


def typed_io(io: dict):
    """``io`` (an io section mapping, e.g. :func:`io_section` or ``subject_io(...)``) as the
    typed :class:`~hapsal.config_models.Io` the stages take (a recorded subject's
    ``subject`` block kept), as the CLI types it (``hapsal.cli._typed_io``)."""
    from hapsal.config_models import typed

    return typed("io", io, "test", extra=("subject",))


# ------------------------------------------------------------------------ foreign export
FOREIGN_RATE_HZ = 120.0

FOREIGN = {  # canonical -> the other lab's names
    "time": "t_ms", "E_Fx": "fx_a", "E_Fy": "fy_a", "E_Fz": "fz_a", "E_Tx": "mx_a",
    "E_Ty": "my_a", "E_Tz": "mz_a", "S_Fx": "fx_b", "S_Fy": "fy_b", "S_Fz": "fz_b",
    "S_Tx": "mx_b", "S_Ty": "my_b", "S_Tz": "mz_b", "pos_x": "obj_x", "pos_y": "obj_y",
    "pos_z": "obj_z",
}

TWIN_SENSORS = CONFIG["twin_hhi"]["sensors"]


def canonical_trial(n: int = 720, seed: int = 4) -> pd.DataFrame:
    """6 s at 120 Hz in canonical SI columns, with a yaw ramp through +pi."""
    df = trial_frame(n=n, rate_hz=FOREIGN_RATE_HZ, seed=seed)
    df["rot_x"] = np.angle(np.exp(1j * np.linspace(2.5, 3.8, n)))  # wrapped to (-pi, pi]
    df["rot_y"] = 0.05 * np.sin(np.arange(n) / 50)
    df["rot_z"] = -0.1
    return df


def foreign_export(df: pd.DataFrame, with_time: bool) -> pd.DataFrame:
    """``df`` as the other lab exports it: its names, N*mm, mm, ms and a w-last quaternion."""
    out = pd.DataFrame({FOREIGN[c]: df[c] for c in FOREIGN if c != "time"})
    out[[FOREIGN[c] for c in ("E_Tx", "E_Ty", "E_Tz", "S_Tx", "S_Ty", "S_Tz")]] *= 1000.0
    out[[FOREIGN[c] for c in ("pos_x", "pos_y", "pos_z")]] *= 1000.0
    q = Rotation.from_euler("XYZ", df[["rot_x", "rot_y", "rot_z"]].to_numpy()).as_quat()
    out[["qx", "qy", "qz", "qw"]] = q * np.where(q[:, 3:] < 0, -1.0, 1.0)  # w >= 0 export
    if with_time:
        out.insert(0, "t_ms", df["time"] * 1000.0)
    return out


def spec(with_time: bool, **extra) -> dict:
    """The ``import.yaml`` that reads :func:`foreign_export` back; ``extra`` keys win."""
    column_map = {k: v for k, v in FOREIGN.items() if with_time or k != "time"}
    return {
        "study": "hhi",
        "sample_rate_hz": FOREIGN_RATE_HZ,
        "time_source": "column" if with_time else "sample_rate",
        "column_map": column_map,
        "units": {"time": "ms", **{f"{k}_T{a}": "N*mm" for k in "ES" for a in "xyz"},
                  "pos_x": "mm", "pos_y": "mm", "pos_z": "mm"},
        "orientation": {"format": "quaternion_xyzw", "columns": ["qx", "qy", "qz", "qw"]},
        "sensors": {k: {"position_m": TWIN_SENSORS[k]["position_m"],
                        "rotation_sensor_to_object": TWIN_SENSORS[k]["rotation_sensor_to_object"],
                        "calibration": "Mini40/SI-40-2"} for k in "ES"},
        "scenarios": {"T01": "Sc4", "T02": "Sc5"},
        **extra,
    }


def write_subject(folder: Path, with_time: bool, **extra) -> tuple[Path, pd.DataFrame]:
    """``folder/T01.csv`` (a foreign export) and ``folder/import.yaml``; returns the csv and
    the canonical trial it was made from."""
    folder.mkdir(parents=True, exist_ok=True)
    df = canonical_trial()
    foreign_export(df, with_time).to_csv(folder / "T01.csv", index=False)
    (folder / "import.yaml").write_text(yaml.safe_dump(spec(with_time, **extra)))
    return folder / "T01.csv", df


# ------------------------------------------------------------------------ feature-level tables
CLASSES = ["HT", "CT", "HR", "CR"]

#: The 30 plane-based features in the package order (Section 2.3).
PB = plane_based_names(("E", "S"))


def feature_values(n: int = 40, seed: int = 0) -> pd.DataFrame:
    """Plane-based features in the package order, values in [0, 1]."""
    rng = np.random.default_rng(seed)
    return pd.DataFrame(rng.uniform(0, 1, (n, 30)), columns=PB)
