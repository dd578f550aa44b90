"""Inspecting a lesson: a rerun recording of the whole loop, and pictures (PNG).

Observes the stages through one :class:`LessonRecording` passed in (never a global stream).
"""

from shapeshaper.inspect.recording import (
    APPLICATION_ID,
    ENTITIES,
    TIMELINES,
    LessonRecording,
    MentalSnapshot,
    cli_recording,
    default_blueprint,
    has_display,
    learned_simulations,
    open_recording,
    record_lesson,
)

__all__ = [
    "APPLICATION_ID",
    "ENTITIES",
    "TIMELINES",
    "LessonRecording",
    "MentalSnapshot",
    "cli_recording",
    "default_blueprint",
    "has_display",
    "learned_simulations",
    "open_recording",
    "record_lesson",
]
