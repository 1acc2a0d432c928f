"""Canonical raw-table schema shared by every reader and stage (docs/data_formats.md).

pHHI (Sec. 2.1.1): two ATI Mini40 F/T sensors sampled at 1 kHz, experimenter ``E`` and
subject ``S``, plus the camera pose of the object. pHRI (Sec. 3.1.1): two ATI Mini45
sensors sampled at 125 Hz, human handle ``H`` and robot side ``R``, plus the object pose
from the robot kinematics and optional ``ctrl_*`` controller-log columns.

All input errors raised by :mod:`hapsal.io` are :class:`HapsalInputError` with the message
pattern ``"<file>: <field/column/row>: <problem>. Fix: <fix>"`` (see :func:`input_error`).
"""

from __future__ import annotations

from os import PathLike

from hapsal import protocol as _protocol

__all__ = [
    "CANONICAL_UNITS",
    "CTRL_PREFIX",
    "DEFAULT_CALIBRATION",
    "FT_AXES",
    "HapsalInputError",
    "NOMINAL_RATE_HZ",
    "PARTNERS",
    "POSE_COLUMNS",
    "RATE_RANGE_HZ",
    "SENSOR_CALIBRATIONS",
    "STUDIES",
    "UNIT_TABLE",
    "ft_columns",
    "input_error",
    "required_columns",
    "unit_dimension",
]


class HapsalInputError(ValueError):
    """Bad raw input (file, sidecar or configuration). Message names file, field and fix."""


def input_error(
    path: str | PathLike | None, field: str, problem: str, fix: str
) -> HapsalInputError:
    """Build a :class:`HapsalInputError` as ``"<file>: <field>: <problem>. Fix: <fix>"``."""
    where = "<config>" if path is None else str(path)
    problem = problem.rstrip(".")
    fix = fix.rstrip(".")
    return HapsalInputError(f"{where}: {field}: {problem}. Fix: {fix}.")


#: The two partners of each study: pHHI experimenter/subject (Sec. 2.1.1),
#: pHRI human/robot (Sec. 3.1.1).
PARTNERS: dict[str, tuple[str, str]] = {"hhi": ("E", "S"), "hri": ("H", "R")}
STUDIES: tuple[str, ...] = tuple(PARTNERS)

#: Scenario names each study knows: Table 2.1 (Sc1-Sc6), Table 3.1 (TS1-TS16) and the
#: validation scenarios of Section 3.2.2 (ES1-ES3), from :mod:`hapsal.protocol`.
KNOWN_SCENARIOS = _protocol.KNOWN_SCENARIOS

#: Nominal DAQ rates (1 kHz pHHI, 125 Hz pHRI); the check uses the sidecar's declared rate.
NOMINAL_RATE_HZ: dict[str, float] = {"hhi": 1000.0, "hri": 125.0}

#: Sensor rates the pipeline accepts (Hz): from 100 Hz motion-capture-synchronised loggers
#: to 2 kHz DAQs. Trials keep their own rate through torque and features.
RATE_RANGE_HZ: tuple[float, float] = (100.0, 2000.0)

#: Calibrated sensing ranges of the ATI Mini40 (pHHI, Sec. 2.1.1) and Mini45 (pHRI,
#: Sec. 3.1.1) metric calibrations, from the vendor's datasheets (ATI Industrial
#: Automation, "Mini40" / "Mini45" F/T sensor specifications): name ->
#: ((Fx, Fy, Fz) in N, (Tx, Ty, Tz) in N*m). A reading beyond the calibrated range is not
#: a measurement (the gauges or the DAQ saturate); check the sensor's own calibration
#: certificate and declare it per sensor (``calibration`` or ``range_force_n`` /
#: ``range_torque_nm``) if it differs.
SENSOR_CALIBRATIONS: dict[str, tuple[tuple[float, float, float], tuple[float, float, float]]] = {
    "Mini40/SI-20-1": ((20.0, 20.0, 60.0), (1.0, 1.0, 1.0)),
    "Mini40/SI-40-2": ((40.0, 40.0, 120.0), (2.0, 2.0, 2.0)),
    "Mini40/SI-80-4": ((80.0, 80.0, 240.0), (4.0, 4.0, 4.0)),
    "Mini45/SI-145-5": ((145.0, 145.0, 290.0), (5.0, 5.0, 5.0)),
    "Mini45/SI-290-10": ((290.0, 290.0, 580.0), (10.0, 10.0, 10.0)),
    "Mini45/SI-580-20": ((580.0, 580.0, 1160.0), (20.0, 20.0, 20.0)),
}

#: Calibration assumed when neither the sidecar, the import spec nor ``io.sensors``
#: names one (the shipped ``config/sections/io.yaml`` always does).
DEFAULT_CALIBRATION: dict[str, str] = {"hhi": "Mini40/SI-40-2", "hri": "Mini45/SI-145-5"}

FT_AXES: tuple[str, ...] = ("Fx", "Fy", "Fz", "Tx", "Ty", "Tz")
POSE_COLUMNS: tuple[str, ...] = ("pos_x", "pos_y", "pos_z", "rot_x", "rot_y", "rot_z")
CTRL_PREFIX = "ctrl_"


def ft_columns(partner: str) -> list[str]:
    """Force/torque columns of one partner's sensor, e.g. ``E_Fx ... E_Tz``."""
    return [f"{partner}_{axis}" for axis in FT_AXES]


def _check_study(study: str) -> None:
    if study not in PARTNERS:
        raise input_error(
            None, "study", f"unknown study {study!r}", f"use one of {sorted(PARTNERS)}"
        )


def required_columns(study: str) -> list[str]:
    """Canonical required columns of a raw trial, in canonical order.

    ``time``, the first partner's ``Fx..Tz``, the second partner's ``Fx..Tz``, then the pose
    ``pos_x..rot_z`` (docs/data_formats.md). ``ctrl_*`` columns (pHRI) are optional and follow.
    """
    _check_study(study)
    first, second = PARTNERS[study]
    return ["time", *ft_columns(first), *ft_columns(second), *POSE_COLUMNS]


def _canonical_units() -> dict[str, str]:
    units = {"time": "s"}
    for partners in PARTNERS.values():
        for partner in partners:
            for axis in FT_AXES:
                units[f"{partner}_{axis}"] = "N" if axis.startswith("F") else "N*m"
    units.update({c: ("m" if c.startswith("pos") else "rad") for c in POSE_COLUMNS})
    return units


#: Canonical SI unit of every canonical column (both studies): s, N, N*m, m, rad.
CANONICAL_UNITS: dict[str, str] = _canonical_units()

#: Accepted declared units: name -> (dimension, factor to the canonical SI unit).
#: Several spellings of N*m are accepted because DAQ exports differ.
UNIT_TABLE: dict[str, tuple[str, float]] = {
    # time
    "s": ("time", 1.0),
    "ms": ("time", 1e-3),
    "us": ("time", 1e-6),
    # force
    "N": ("force", 1.0),
    "mN": ("force", 1e-3),
    "kN": ("force", 1e3),
    # torque
    "N*m": ("torque", 1.0),
    "N·m": ("torque", 1.0),
    "N.m": ("torque", 1.0),
    "Nm": ("torque", 1.0),
    "mN*m": ("torque", 1e-3),
    "mNm": ("torque", 1e-3),
    "N*mm": ("torque", 1e-3),
    "Nmm": ("torque", 1e-3),
    # length
    "m": ("length", 1.0),
    "cm": ("length", 1e-2),
    "mm": ("length", 1e-3),
    # angle
    "rad": ("angle", 1.0),
    "mrad": ("angle", 1e-3),
    "deg": ("angle", 0.017453292519943295),  # pi / 180
}


def unit_dimension(unit: str) -> str:
    """Physical dimension (time, force, torque, length, angle) of an accepted unit."""
    return UNIT_TABLE[unit][0]
