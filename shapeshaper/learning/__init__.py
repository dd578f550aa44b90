"""Learning to draw (Sect. 4.2.3 and 5): self-evaluated multi-resolution search over the shaping
parameters, long-term motor memory, composition (FIFO of CPs, pen-up / pen-down, words).

Uses only what the robot knows: the CMG (perceived), its internal body model and its joint
readings; scores its own predicted paths with the same CT formalism its eyes use (Eq. 7).
"""

from __future__ import annotations

from shapeshaper.learning.compose import (
    LearnConfig,
    LearnedDrawing,
    StrokeLearning,
    learn_drawing,
    learn_stroke,
    pen_reach,
)
from shapeshaper.learning.encoding import (
    DEFAULT_BOX,
    GENE_NAMES,
    GENE_SIZE,
    NORMAL_STIFFNESS,
    ParamBox,
    to_shaping_params,
)
from shapeshaper.learning.memory import MEMORY_FILE, MEMORY_VERSION, LongTermMemory, MemoryEntry, Recall
from shapeshaper.learning.program import MotorProgram, assemble_program
from shapeshaper.learning.rehearsal import Rehearsal, StrokeGoal, amp_of_path, score_graphs, stroke_goals
from shapeshaper.learning.replay import MentalSnapshot, SimulationLog, explore_stroke, learned_simulations
from shapeshaper.learning.search import SearchConfig, SearchLevel, SearchResult, multires_search
from shapeshaper.learning.vias import ViaConfig, ViaPoints, find_via_points
from shapeshaper.learning.words import even_gap_mm, group_characters, is_word, next_offset_mm

__all__ = [
    "LearnConfig",
    "LearnedDrawing",
    "MotorProgram",
    "StrokeLearning",
    "assemble_program",
    "learn_drawing",
    "learn_stroke",
    "pen_reach",
    "DEFAULT_BOX",
    "GENE_NAMES",
    "GENE_SIZE",
    "NORMAL_STIFFNESS",
    "ParamBox",
    "to_shaping_params",
    "MEMORY_FILE",
    "MEMORY_VERSION",
    "LongTermMemory",
    "MemoryEntry",
    "Recall",
    "Rehearsal",
    "StrokeGoal",
    "amp_of_path",
    "score_graphs",
    "stroke_goals",
    "MentalSnapshot",
    "SimulationLog",
    "explore_stroke",
    "learned_simulations",
    "SearchConfig",
    "SearchLevel",
    "SearchResult",
    "multires_search",
    "ViaConfig",
    "ViaPoints",
    "find_via_points",
    "even_gap_mm",
    "group_characters",
    "is_word",
    "next_offset_mm",
]
