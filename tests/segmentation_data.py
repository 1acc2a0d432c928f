"""Shared set-up of the segmentation tests (tests/segmentation/)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import yaml

import hapsal.io.readers as readers

ROOT = Path(__file__).resolve().parents[1]


def fake_readers(monkeypatch, meta, raw) -> list[tuple[str, Path]]:
    """Make ``readers.read_sidecar`` return ``meta`` and ``readers.read_table`` return
    ``raw`` (for the test's duration); the returned list records each call, in order, as
    ``("sidecar" | "table", path)``, so a test can pin which files a stage reads."""
    calls = []

    def read_sidecar(path, defaults=None):
        calls.append(("sidecar", Path(path)))
        return meta

    def read_table(path):
        calls.append(("table", Path(path)))
        return raw

    monkeypatch.setattr(readers, "read_sidecar", read_sidecar)
    monkeypatch.setattr(readers, "read_table", read_table)
    return calls


def write_annotation(folder: Path, text: str) -> Path:
    """``folder/T01.annotation.csv`` holding ``text`` (a hand-written annotation table)."""
    p = folder / "T01.annotation.csv"
    p.write_text(text)
    return p


# Hand-made pHHI trials (tests/segmentation/test_auto.py, test_readings.py): a dyad that
# squeezes the object along the grasp axis z and, on top, a translation conflict along z, a
# lateral push-against-hold, or opposing wrist twists.
#: the shipped segmentation section (config/sections/segmentation.yaml)
SEGMENTATION_CFG = yaml.safe_load(
    (ROOT / "config/sections/segmentation.yaml").read_text())["segmentation"]


# The stages take the section typed (hapsal.config_models), as the CLI passes it.
def seg_cfg(data: dict | None = None):
    """``data`` (default: the shipped section) as the typed ``segmentation`` section; a
    partial mapping gives a section of which only the keys given are readable."""
    from hapsal.config_models import typed

    return typed("segmentation", SEGMENTATION_CFG if data is None else data, "test")


def seg_hhi(base: dict | None = None, **over):
    """The typed ``segmentation.hhi`` part: ``base`` (default: the shipped one) with
    ``over`` set."""
    from hapsal.config_models import SegmentationHhi, build

    return build(SegmentationHhi, {**(SEGMENTATION_CFG["hhi"] if base is None else base),
                                   **over}, "segmentation.hhi", "test")


def seg_hri(base: dict | None = None, **over):
    """The typed ``segmentation.hri`` part (as :func:`seg_hhi`)."""
    from hapsal.config_models import SegmentationHri, build

    return build(SegmentationHri, {**(SEGMENTATION_CFG["hri"] if base is None else base),
                                   **over}, "segmentation.hri", "test")


def seg_events(base: dict | None = None, **over):
    """The typed ``segmentation.hri.events`` part (as :func:`seg_hhi`)."""
    from hapsal.config_models import SegmentationEvents, build

    return build(SegmentationEvents, {**(SEGMENTATION_CFG["hri"]["events"] if base is None
                                         else base), **over}, "segmentation.hri.events", "test")


#: the shipped segmentation section, typed
SEG = seg_cfg()


def min_jerk(t, t0, t1):
    """Minimum-jerk 0 -> 1 between t0 and t1."""
    s = np.clip((t - t0) / (t1 - t0), 0, 1)
    return 10 * s**3 - 15 * s**4 + 6 * s**5


def squeeze_trial(squeeze, conflict_N=0.0, t_on=8.0, t_yield=9.5, move_m=0.0, seed=0):
    """16-s trial at 1 kHz: lift 5.0-5.5 s, put-down 14.0-14.5 s, 25-Hz camera.

    ``squeeze(t)``: internal force (N, > 0 squeeze) along z. The conflict: S pulls along
    -z with ``conflict_N`` (min-jerk rise over 0.5 s from ``t_on``) and E resists, so the
    differential force (F_S_z - F_E_z) / 2 falls by ``conflict_N`` while the net force is
    zero; at ``t_yield`` the push collapses (time constant 0.15 s). ``move_m`` > 0: the
    conflict ends by a compromise, both partners then move the object by ``move_m`` along
    world y in 1.2 s.
    """
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, 16.0, 0.001)
    n = t.size
    air = min_jerk(t, 5.0, 5.5) - min_jerk(t, 14.0, 14.5)
    push = conflict_N * min_jerk(t, t_on, t_on + 0.5)
    push = np.where(t < t_yield, push, conflict_N * np.exp(-(t - t_yield) / 0.15))
    sq = squeeze(t) * air
    y = move_m * min_jerk(t, t_yield, t_yield + 1.2)
    cam = np.searchsorted(t, np.floor(t * 25.0) / 25.0 - 1e-12)

    def noisy(x, s):
        return x + rng.normal(0.0, s, n)

    return pd.DataFrame({
        "time": t, "pos_x": noisy(0.15 * air, 1e-3)[cam], "pos_y": noisy(y, 1e-3)[cam],
        "pos_z": noisy(0 * t, 1e-3)[cam], "rot_x": noisy(0 * t, 5e-3)[cam],
        "F_E_y": noisy(0 * t, 0.3), "F_S_y": noisy(0 * t, 0.3),
        "F_E_z": noisy(-sq + push, 0.3), "F_S_z": noisy(sq - push, 0.3),
        "tau_E_x": noisy(0 * t, 0.05), "tau_S_x": noisy(0 * t, 0.05),
    })


def constant_squeeze(t):
    return np.full(t.size, 8.0)


def drifting_squeeze(t):
    # 6 N with a 1-N slow swing (period 6 s): the twin's OU squeeze has sd 1 N and a
    # 2-s time constant, so this is a typical within-trial drift
    return 6.0 + np.sin(2 * np.pi * t / 6.0)



def with_couple(table: pd.DataFrame, lateral_N=0.0, twist_Nm=0.0, t_on=8.0, t_yield=9.5):
    """``table`` plus a lateral push-against-hold of ``lateral_N`` and/or opposing wrist
    twists of ``twist_Nm`` (E +, S -), both with the push profile of :func:`squeeze_trial`."""
    t = table["time"].to_numpy()
    air = min_jerk(t, 5.0, 5.5) - min_jerk(t, 14.0, 14.5)
    rise = min_jerk(t, t_on, t_on + 0.5)
    prof = np.where(t < t_yield, rise, np.exp(-(t - t_yield) / 0.15)) * air
    f = lateral_N * prof
    out = table.copy()
    out["F_E_y"] += f
    out["F_S_y"] -= f
    out["tau_c_E_x"] = -0.2 * out["F_E_y"]  # -z F_y at z = +0.2 m
    out["tau_c_S_x"] = +0.2 * out["F_S_y"]  # at z = -0.2 m
    out["tau_E_x"] += out["tau_c_E_x"] + twist_Nm * prof
    out["tau_S_x"] += out["tau_c_S_x"] + 0.4 * f - twist_Nm * prof  # S's wrist holds C
    return out
