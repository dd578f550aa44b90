"""Inspecting a lesson: a rerun recording of the whole loop, and pictures (PNG).

Observes the stages through one :class:`LessonRecording` passed in (never a global stream), and
the objects the stages hand over; the mental simulations it shows come from
:mod:`shapeshaper.learning.replay`.

- :mod:`~shapeshaper.inspect.schema`: application id, timelines, entity paths, layout.
- :mod:`~shapeshaper.inspect.scene`: the room's geometry, bodies and eyes.
- :mod:`~shapeshaper.inspect.execution`: the robot drawing, over physics time.
- :mod:`~shapeshaper.inspect.recording`: :class:`LessonRecording`, every stage.
- :mod:`~shapeshaper.inspect.files`: ``.rrd`` files and the commands' ``--rrd`` / ``--spawn``.
- :mod:`~shapeshaper.inspect.observer`: recording while ``teach`` runs, or after.
- :mod:`~shapeshaper.inspect.pictures`: PNG pictures of a lesson.
"""

from shapeshaper.inspect.files import FileRecording, cli_recording, has_display, open_recording
from shapeshaper.inspect.observer import LessonObserver, record_lesson
from shapeshaper.inspect.pictures import (
    demonstration_png,
    ink_over_demo_png,
    joints_and_gains_png,
    lesson_pictures,
    mental_montage_png,
)
from shapeshaper.inspect.recording import LessonRecording
from shapeshaper.inspect.scene import geom_entity
from shapeshaper.inspect.schema import APPLICATION_ID, ENTITIES, TIMELINES, default_blueprint

__all__ = [
    "APPLICATION_ID",
    "ENTITIES",
    "TIMELINES",
    "FileRecording",
    "LessonRecording",
    "LessonObserver",
    "cli_recording",
    "default_blueprint",
    "geom_entity",
    "has_display",
    "open_recording",
    "record_lesson",
    "demonstration_png",
    "ink_over_demo_png",
    "joints_and_gains_png",
    "lesson_pictures",
    "mental_montage_png",
]
