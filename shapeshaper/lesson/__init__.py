"""A lesson, the loop of the paper's Fig. 1, and the only room that strings the stages together.

:mod:`~shapeshaper.lesson.calibrate` (the eyes' DLT from arm babbling),
:mod:`~shapeshaper.lesson.demonstration` (the teacher draws, both eyes film),
:mod:`~shapeshaper.lesson.observe` (perception: tracks, paper plane, AVPs, the CMG),
:mod:`~shapeshaper.lesson.draw` (execution, ink, the eyes' look at it, scores, corrections),
:mod:`~shapeshaper.lesson.look` (the look: from home, or leaning in closer),
:mod:`~shapeshaper.lesson.seen_vs_plan` (the seen ink against the plan),
:mod:`~shapeshaper.lesson.teach` (the whole lesson). The modules are imported on use (they load
MuJoCo and the learning); this package imports none of them.
"""

__all__: list[str] = []
