"""Inspecting a lesson: a rerun recording of the whole loop, and pictures (PNG).

Observes the stages through one :class:`LessonRecording` passed in (never a global stream).
"""

from shapeshaper.inspect.recording import (
    APPLICATION_ID,
    ENTITIES,
    TIMELINES,
    LessonObserver,
    LessonRecording,
    MentalSnapshot,
    MentalTap,
    cli_recording,
    default_blueprint,
    explore_stroke,
    geom_entity,
    has_display,
    learned_simulations,
    open_recording,
    record_lesson,
)
from shapeshaper.inspect.pictures import (
    demonstration_png,
    ink_over_demo_png,
    joints_and_gains_png,
    lesson_pictures,
    mental_montage_png,
)

__all__ = [
    "APPLICATION_ID",
    "ENTITIES",
    "TIMELINES",
    "LessonRecording",
    "LessonObserver",
    "MentalSnapshot",
    "MentalTap",
    "cli_recording",
    "default_blueprint",
    "explore_stroke",
    "geom_entity",
    "has_display",
    "learned_simulations",
    "open_recording",
    "record_lesson",
    "demonstration_png",
    "ink_over_demo_png",
    "joints_and_gains_png",
    "lesson_pictures",
    "mental_montage_png",
]
