"""The paper's numbers, named as in the paper, in one place.

Mohan, Morasso, Zenzeri, Metta, Chakravarthy, Sandini (2011), "Teaching a humanoid robot to draw
'Shapes'", Autonomous Robots 31:21-53. Section and equation numbers refer to that paper.
Units are SI (m, s, rad) unless a name ends in ``_MM`` or ``_PX``.
"""

from __future__ import annotations

import math

# --- Set-up (Sect. 4, Figs. 8, 10, 14) -------------------------------------------------------
BOARD_Y_M = 0.32
"""Distance of the paper's front surface from the waist along y (antero-posterior), m."""
SPONGE_THICKNESS_M = 0.03
"""Sponge layer between board and paper, m (Sect. 4)."""
BRUSH_LENGTH_M = 0.12
"""Paint brush length from the grasp point to the bristle tip, m."""

# --- Eyes (iCub, 320x240; official Gazebo intrinsics) ---------------------------------------
EYE_WIDTH_PX = 320
EYE_HEIGHT_PX = 240
EYE_FX_PX = 343.12
EYE_FY_PX = 343.12
EYE_FOVY_DEG = 2.0 * math.degrees(math.atan(EYE_HEIGHT_PX / 2.0 / EYE_FY_PX))  # 38.55 deg
EYE_BASELINE_M = 0.068
"""Distance between the two eye cameras, m."""
DEMO_FPS = 30.0
"""Frame rate of the eyes while watching a demonstration, Hz."""
DEMO_FRAMES_EXAMPLE = 70
"""Length of the paper's example demonstration, frames."""

# --- Score (Sect. 4.2.3, Eq. 7, Fig. 11) ----------------------------------------------------
REGION_MM = 30.0
"""Radius of a template critical point's region of influence, mm."""
D0_MM = 5.0
"""Distance scale of the position term Psi = exp(-d^2 / d0^2), mm."""
S_TG = 0.86
"""Target score that ends learning."""
S_MIN = 0.65
"""Shortlisting threshold of the multi-resolution search."""
S_PAPER_S = 0.94
"""Score the paper's 'S' reached after composition from bump knowledge (Sect. 5)."""
N_TRIALS_PAPER_S = 9
"""Mental simulations the paper needed for the 'S' from bump knowledge (Sect. 5)."""

# --- PMP internal body model (Sect. 4.2.2, Appendix C) --------------------------------------
A_ARM = 0.4
"""Joint admittance of the 7 arm joints, rad/s/Nm (A_J in the paper)."""
A_TRUNK = 0.02
"""Joint admittance of the 3 trunk joints, rad/s/Nm (A_T in the paper)."""
N_SAMPLES_S = 7500
"""Samples of the paper's 'S' motor command set (7500 x 10 joints): the VTGS's time grid."""
PMP_RELAX_EVERY = 4
"""Beyond the paper: the PMP relaxes once every this many VTGS samples (the virtual trajectory
is the same; the predicted tip tracks it within 0.044 mm RMS instead of 0.019 mm, and the motor
command set has a quarter of the samples; :mod:`shapeshaper.motor.pmp`)."""

# --- VTGS (Sect. 4.2.1) ---------------------------------------------------------------------
EE_DURATION = 1.5
"""Duration of the paper's E-E relaxation, time units."""
EE_ITERATIONS = 2000
"""Iterations of the paper's E-E relaxation."""

# --- Speed (Sect. 4.2.3) --------------------------------------------------------------------
PAPER_MENTAL_SIMS_PER_MIN = 12
"""Mental simulations per minute the paper reports for an 'S' (Core 2 Duo)."""

# --- Joints driven (Sect. 4.2.2): J0-J2 trunk, J3-J9 left arm --------------------------------
TRUNK_JOINTS = ("torso_pitch", "torso_roll", "torso_yaw")
ARM_JOINTS = (
    "l_shoulder_pitch",
    "l_shoulder_roll",
    "l_shoulder_yaw",
    "l_elbow",
    "l_wrist_prosup",
    "l_wrist_pitch",
    "l_wrist_yaw",
)
DRIVEN_JOINTS = TRUNK_JOINTS + ARM_JOINTS
RIGHT_ARM_JOINTS = (
    "r_shoulder_pitch",
    "r_shoulder_roll",
    "r_shoulder_yaw",
    "r_elbow",
    "r_wrist_prosup",
    "r_wrist_pitch",
    "r_wrist_yaw",
)
"""The right arm's joints (URDF names), shoulder to wrist: with the trunk, the chain of ``--arm right``."""

# --- PMP mental simulation (shapeshaper.motor) ----------------------------------------------
PRESS_DEPTH_M = 0.003
"""Depth the internal model keeps the brush tip pressed into the paper (past y = BOARD_Y_M), m."""
PMP_KE_N_PER_M = 2.0e5
"""Stiffness Ke of the virtual spring pulling the brush tip to the virtual trajectory, N/m."""

DEMO_MAX_S = 120.0
"""The longest demonstration the teacher gives, s: both eyes' frames are kept (30 fps, ~460 kB a
pair), so 120 s is ~1.7 GB; a longer one (a long text, a huge or many-stroke file) is refused."""
