"""Digital twin of the pHRI co-manipulation experiments (Chapter 3), 125 Hz.

Setup (3.1.1): a UR5-like arm rigidly holds one end of a 2.5 kg box through an F/T sensor
(``R``); the human holds the other end through a handle with its own F/T sensor (``H``); the
box only translates in the horizontal xy plane of the robot base frame.  Modules:

* :mod:`~hapsal.twin.hri.plans` -- configuration access, training and validation plans;
* :mod:`~hapsal.twin.hri.human` -- the simulated human partner;
* :mod:`~hapsal.twin.hri.plant` -- robot motion controller, box (Newton-Euler) and sensors;
* :mod:`~hapsal.twin.hri.loop` -- the closed loop with the robot controller
  (:class:`hapsal.hri.controller.RobotController`), ground truth and logged events.
"""

from importlib import import_module

#: public name -> the submodule defining it; imported on first use (PEP 562), so reading a
#: plan (the Snakefile's parse, ``hapsal.plan``) does not load the closed loop and SciPy
_EXPORTS = {
    **dict.fromkeys(("CONDITIONS", "DATA_COLUMNS", "SimulatedHriTrial", "behaviour_segments",
                     "simulate_training_trial", "simulate_validation_trial"), "loop"),
    **dict.fromkeys(("load_config", "training_plan", "validation_plan"), "plans"),
    **dict.fromkeys(("draw_subject", "simulate_subject", "trial_seed"), "subject"),
}

__all__ = ["SimulatedHriTrial", "draw_subject", "simulate_subject", "trial_seed",
           "load_config", "training_plan", "validation_plan",
           "simulate_training_trial", "simulate_validation_trial", "behaviour_segments",
           "DATA_COLUMNS", "CONDITIONS"]


def __getattr__(name: str):
    if name in _EXPORTS:
        return getattr(import_module(f"{__name__}.{_EXPORTS[name]}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted([*globals(), *_EXPORTS])
