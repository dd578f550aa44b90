"""A curriculum: waves of lessons run in parallel (Ray, the optional extra ``[scale]``) or one after
another, sharing one long-term memory merged deterministically wave by wave; resumable, with a
report (``shapeshaper curriculum``).

Floor 5, beside ``inspect`` and ``env``: :mod:`~shapeshaper.curriculum.plan` reads plans,
:mod:`~shapeshaper.curriculum.task` is what a worker runs, :mod:`~shapeshaper.curriculum.merge`
merges a wave's memory, :mod:`~shapeshaper.curriculum.engine` runs tasks,
:mod:`~shapeshaper.curriculum.runner` strings a run together, :mod:`~shapeshaper.curriculum.report`
writes its report.
"""

from shapeshaper.curriculum.engine import RayEngine, SequentialEngine, make_engine, ray_available
from shapeshaper.curriculum.merge import merge_wave, new_entries
from shapeshaper.curriculum.plan import LessonSpec, Plan, PlanError, check_shapes, load_plan, plan_from_shapes
from shapeshaper.curriculum.runner import run_curriculum

__all__ = ["LessonSpec", "Plan", "PlanError", "load_plan", "plan_from_shapes", "check_shapes", "merge_wave",
           "new_entries", "run_curriculum", "RayEngine", "SequentialEngine", "make_engine", "ray_available"]
