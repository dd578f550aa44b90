"""Mental simulation: TBG, VTGS and the PMP internal body model (Sect. 4.2.1-4.2.2, Appendices B-C).

Knows the body (the kinematic chain read from the MJCF), not the eyes. The learning loop calls
:func:`imagine` with a population of :class:`ShapingParams` and reads the predicted brush-tip paths
(for the AMP) and joint trajectories (the motor command set) from :class:`MentalSimulation`.
MuJoCo is imported only when a chain is read from a model (or by the reference / benchmark).
"""

from __future__ import annotations

from shapeshaper.motor.chain import KinematicChain, chain_from_model
from shapeshaper.motor.pmp import BodyModel, MentalSimulation, PmpConfig, ShapingParams, imagine, time_grid
from shapeshaper.motor.tbg import (
    tbg_gamma,
    tbg_step_gain,
    tbg_step_log_gain,
    tbg_survival,
    tbg_xi,
)
from shapeshaper.motor.vtgs import virtual_trajectory, vtgs_step

__all__ = [
    "KinematicChain",
    "chain_from_model",
    "BodyModel",
    "MentalSimulation",
    "PmpConfig",
    "ShapingParams",
    "imagine",
    "time_grid",
    "tbg_gamma",
    "tbg_step_gain",
    "tbg_step_log_gain",
    "tbg_survival",
    "tbg_xi",
    "virtual_trajectory",
    "vtgs_step",
]
