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

import importlib
from typing import TYPE_CHECKING

_EXPORTS: dict[str, str] = {
    "APPLICATION_ID": "schema",
    "ENTITIES": "schema",
    "TIMELINES": "schema",
    "default_blueprint": "schema",
    "FileRecording": "files",
    "cli_recording": "files",
    "has_display": "files",
    "open_recording": "files",
    "LessonObserver": "observer",
    "record_lesson": "observer",
    "LessonRecording": "recording",
    "geom_entity": "scene",
    "demonstration_png": "pictures",
    "ink_over_demo_png": "pictures",
    "joints_and_gains_png": "pictures",
    "lesson_pictures": "pictures",
    "mental_montage_png": "pictures",
}
"""Exported name -> the submodule defining it. Submodules load on first use (PEP 562), so that the
pictures of a lesson do not load rerun (~0.5 s), which only the recordings need. ``__all__`` names
them again, literally, for static tools (``tests/test_inspect_pictures.py`` checks they agree)."""

if TYPE_CHECKING:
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


def __getattr__(name: str):
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f"{__name__}.{module}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))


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
