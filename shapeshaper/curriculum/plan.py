"""A curriculum plan: waves of lessons, read from a TOML file or made from a list of shapes.

The plan file::

    mental_only = true                 # optional: every lesson stops after learning in mental space
    [[wave]]
    name = "primitives"                # optional
    lessons = [{shape = "bump-up", seed = 1}, {text = "ab"}, {shape_file = "x.svg", size = 60}]
    [[wave]]
    lessons = [{shape = "S"}, {shape = "lasa:Sshape", scale = 0.8}]

Each lesson names exactly one of ``shape`` (a built-in name, ``lasa:NAME``, ``kanji:字``), ``text``
or ``shape_file`` (relative to the plan's folder), and optionally ``seed`` (default 0) and one of
``scale`` or ``size`` (mm), as ``shapeshaper teach`` takes them. Anything else is refused with one
line naming the valid keys (:class:`PlanError`, exit code 2).
"""

from __future__ import annotations

import json
import re
import sys
from dataclasses import dataclass
from pathlib import Path

from shapeshaper.errors import UserError

__all__ = ["PlanError", "LessonSpec", "Plan", "load_plan", "plan_from_shapes", "parse_plan", "check_shapes",
           "LESSON_KEYS"]

LESSON_KEYS = ("shape", "text", "shape_file", "seed", "scale", "size")
"""The keys a lesson of a plan may have."""
WAVE_KEYS = ("lessons", "name")
PLAN_KEYS = ("wave", "mental_only")
MAX_LESSONS = 10_000
"""The most lessons one plan may hold."""


class PlanError(UserError):
    """A plan that cannot be run (one line naming the file, the wave and lesson, and the fault)."""


@dataclass(frozen=True)
class LessonSpec:
    """One lesson of a curriculum.

    Attributes:
        wave: index of its wave (0-based).
        index: its position in the whole plan (0-based): the merge order.
        shape, text, shape_file: what the teacher draws (exactly one is not None; ``shape_file``
            is an absolute path).
        seed: random seed of the search.
        scale: size factor of the demonstration, or None.
        size_mm: instead of ``scale``: the drawing's longest side on the paper, mm, or None.
    """

    wave: int
    index: int
    shape: str | None = None
    text: str | None = None
    shape_file: str | None = None
    seed: int = 0
    scale: float | None = None
    size_mm: float | None = None

    @property
    def label(self) -> str:
        """What the teacher draws, as a user would name it (``S``, ``text:ab``, ``file:x.svg``)."""
        if self.shape is not None:
            return self.shape
        if self.text is not None:
            return f"text:{self.text}"
        return f"file:{Path(str(self.shape_file)).name}"

    @property
    def key(self) -> str:
        """A stable name of the lesson within its plan, usable as a file name."""
        slug = re.sub(r"[^A-Za-z0-9_-]+", "_", self.label)[:40].strip("_") or "lesson"
        return f"{self.index:03d}-w{self.wave}-{slug}-s{self.seed}"

    def to_json(self) -> dict:
        return {"wave": self.wave, "index": self.index, "shape": self.shape, "text": self.text,
                "shape_file": self.shape_file, "seed": self.seed, "scale": self.scale, "size_mm": self.size_mm}

    @classmethod
    def from_json(cls, d: dict) -> LessonSpec:
        return cls(**{k: d[k] for k in ("wave", "index", "shape", "text", "shape_file", "seed", "scale", "size_mm")})


@dataclass(frozen=True)
class Plan:
    """Waves of lessons (``waves[k]``: the lessons of wave k, in plan order) and whether every
    lesson stops after learning in mental space."""

    waves: tuple[tuple[LessonSpec, ...], ...]
    mental_only: bool = False
    names: tuple[str, ...] = ()

    @property
    def lessons(self) -> tuple[LessonSpec, ...]:
        """Every lesson, in plan order."""
        return tuple(s for w in self.waves for s in w)

    def to_json(self) -> dict:
        return {"mental_only": self.mental_only, "names": list(self.names),
                "waves": [[s.to_json() for s in w] for w in self.waves]}

    def fingerprint(self) -> str:
        """The plan as one canonical JSON string (two plans that run the same lessons agree)."""
        return json.dumps(self.to_json(), sort_keys=True)


def _is_int(v) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def _lesson(raw, where: str, wave: int, index: int, base: Path) -> LessonSpec:
    from shapeshaper.shapes.placement import check_scale_or_size

    if not isinstance(raw, dict):
        raise PlanError(f"{where}: a lesson is a table such as {{shape = \"S\"}}, got {raw!r}")
    unknown = [k for k in raw if k not in LESSON_KEYS]
    if unknown:
        raise PlanError(f"{where}: unknown key {unknown[0]!r} (valid keys: {', '.join(LESSON_KEYS)})")
    given = [k for k in ("shape", "text", "shape_file") if k in raw]
    if len(given) != 1:
        raise PlanError(f"{where}: give exactly one of shape, text, shape_file (got {', '.join(given) or 'none'})")
    what = given[0]
    value = raw[what]
    if not isinstance(value, str) or not value.strip():
        raise PlanError(f"{where}: {what} must be a non-empty string, got {value!r}")
    seed = raw.get("seed", 0)
    if not _is_int(seed) or not 0 <= seed < 2**63:
        raise PlanError(f"{where}: seed must be an integer in [0, 2**63), got {seed!r}")
    scale, size = raw.get("scale"), raw.get("size")
    for name, v in (("scale", scale), ("size", size)):
        if v is not None and (isinstance(v, bool) or not isinstance(v, (int, float))):
            raise PlanError(f"{where}: {name} must be a number, got {v!r}")
    try:
        scale, size = check_scale_or_size(None if scale is None else float(scale),
                                          None if size is None else float(size))
    except UserError as exc:
        raise PlanError(f"{where}: {str(exc).replace('--', '')}") from None
    path = None
    if what == "shape_file":
        p = Path(value).expanduser()
        path = str((p if p.is_absolute() else base / p).resolve())
        if not Path(path).is_file():
            raise PlanError(f"{where}: shape_file {value!r}: no such file")
    return LessonSpec(wave=wave, index=index, shape=value if what == "shape" else None,
                      text=value if what == "text" else None, shape_file=path, seed=int(seed), scale=scale,
                      size_mm=size)


def parse_plan(doc: dict, *, where: str = "plan", base: Path | None = None, mental_only: bool = False) -> Plan:
    """A :class:`Plan` from a parsed TOML document (``base``: the folder shape files are relative to).

    Raises:
        PlanError: a key that is not valid, a wave without lessons, a bad lesson (one line).
    """
    base = Path(".") if base is None else base
    unknown = [k for k in doc if k not in PLAN_KEYS]
    if unknown:
        raise PlanError(f"{where}: unknown key {unknown[0]!r} (valid keys: {', '.join(PLAN_KEYS)})")
    mo = doc.get("mental_only", False)
    if not isinstance(mo, bool):
        raise PlanError(f"{where}: mental_only must be true or false, got {mo!r}")
    raw_waves = doc.get("wave")
    if not isinstance(raw_waves, list) or not raw_waves:
        raise PlanError(f"{where}: no [[wave]] table (a plan is waves of lessons: [[wave]] lessons = [...])")
    waves, names, index = [], [], 0
    for k, w in enumerate(raw_waves):
        wwhere = f"{where}: wave {k + 1}"
        if not isinstance(w, dict):
            raise PlanError(f"{wwhere}: a wave is a [[wave]] table")
        bad = [x for x in w if x not in WAVE_KEYS]
        if bad:
            raise PlanError(f"{wwhere}: unknown key {bad[0]!r} (valid keys: {', '.join(WAVE_KEYS)})")
        name = w.get("name", f"wave {k + 1}")
        if not isinstance(name, str):
            raise PlanError(f"{wwhere}: name must be a string, got {name!r}")
        lessons = w.get("lessons")
        if not isinstance(lessons, list) or not lessons:
            raise PlanError(f"{wwhere}: no lessons (lessons = [{{shape = \"S\"}}, ...])")
        specs = []
        for j, raw in enumerate(lessons):
            specs.append(_lesson(raw, f"{wwhere}, lesson {j + 1}", k, index, base))
            index += 1
            if index > MAX_LESSONS:
                raise PlanError(f"{where}: more than {MAX_LESSONS} lessons")
        waves.append(tuple(specs))
        names.append(name)
    return Plan(tuple(waves), mental_only=bool(mo or mental_only), names=tuple(names))


def _toml():
    if sys.version_info >= (3, 11):
        import tomllib
    else:  # pragma: no cover - Python 3.10
        import tomli as tomllib
    return tomllib


def load_plan(path, *, mental_only: bool = False) -> Plan:
    """The plan in TOML file ``path`` (see the module's docstring).

    Raises:
        PlanError: unreadable file, bad TOML, or a bad plan (one line naming the file).
    """
    from shapeshaper.atomic import read_text

    p = Path(path)
    text = read_text(p, "a TOML plan", PlanError)
    tomllib = _toml()
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise PlanError(f"{p}: not a TOML plan ({str(exc).splitlines()[0]})") from None
    return parse_plan(doc, where=str(p), base=p.resolve().parent, mental_only=mental_only)


def plan_from_shapes(shapes: str, *, seed: int = 0, mental_only: bool = False) -> Plan:
    """A one-wave plan of comma-separated shape names (``--shapes a,b,c``), all with ``seed``."""
    names = [s.strip() for s in shapes.split(",")]
    if not any(names) or not all(names):
        raise PlanError(f"--shapes: a comma-separated list of shape names, got {shapes!r}")
    return parse_plan({"wave": [{"lessons": [{"shape": n, "seed": seed} for n in names]}]}, where="--shapes",
                      mental_only=mental_only)


def check_shapes(plan: Plan) -> None:
    """Every lesson's shape resolved before any work (an unknown name, a missing extra, a bad file:
    :class:`PlanError` naming the lesson)."""
    from shapeshaper.lesson.teach import resolve_shape

    for s in plan.lessons:
        try:
            resolve_shape(s.shape, text=s.text, shape_file=s.shape_file)
        except UserError as exc:
            raise PlanError(f"wave {s.wave + 1}, lesson {s.label}: {exc}") from None
