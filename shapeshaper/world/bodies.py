"""The bodies that can draw in the room: which chain draws, and the model it draws in.

A *body* is the chain the lesson drives: the iCub's left arm (the paper's), its right arm, both
arms at once, a 3-DoF planar arm (the paper's own simulations, Fig. 17G) or an arm a user gives
as an MJCF file. :class:`BodyChoice` is the choice (``--arm``, ``--body``, ``--tip``);
:func:`body_spec` builds its scene (:class:`mujoco.MjSpec` edits of the room's files:
:mod:`~shapeshaper.world.bimanual`, :mod:`~shapeshaper.world.foreign`) and
:func:`load_body_model` compiles it. The compiled model says by itself which body draws in it
(:mod:`~shapeshaper.world.body_info`).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path

import mujoco

from shapeshaper.errors import ModelError, UnknownNameError, UserError
from shapeshaper.world.body_info import BodyInfo, body_info, mark_body
from shapeshaper.world.scene import BoardPose

__all__ = [
    "ARMS",
    "BODIES",
    "BodyChoice",
    "BodyInfo",
    "body_info",
    "body_spec",
    "load_body_model",
    "mark_body",
]

ARMS = ("left", "right", "both")
"""The iCub's arms that can draw (``--arm``): one, or both at once (a symmetric drawing)."""
BODIES = ("icub", "planar3")
"""Named bodies (``--body``); any other value is an MJCF file."""


@dataclass(frozen=True)
class BodyChoice:
    """Which body draws: ``--arm`` and ``--body`` / ``--tip`` of the command line.

    Attributes:
        arm: ``left``, ``right`` or ``both`` (the iCub's arms; only with ``body="icub"``).
        body: ``icub``, ``planar3``, or the path of an MJCF file holding an arm.
        tip: with an MJCF file, the name of its site at the drawing tip.
    """

    arm: str = "left"
    body: str = "icub"
    tip: str | None = None

    def __post_init__(self) -> None:
        if self.arm not in ARMS:
            raise UnknownNameError("arm", self.arm, ARMS)
        if self.body in BODIES:
            if self.tip is not None:
                raise UserError(f"--tip names a site of an MJCF body; body {self.body!r} has its own tip")
            if self.body != "icub" and self.arm != "left":
                raise UserError(f"--arm chooses an iCub arm; body {self.body!r} is not the iCub")
            return
        path = Path(self.body)
        if path.suffix.lower() != ".xml":
            raise UnknownNameError("body", self.body, BODIES + ("FILE.xml",))
        if not path.is_file():
            raise UserError(f"body file {self.body} not found")
        if not self.tip:
            raise UserError(f"body file {self.body}: say which of its sites is the drawing tip (--tip SITE)")
        if self.arm != "left":
            raise UserError(f"--arm chooses an iCub arm; body {self.body} is not the iCub")

    @property
    def name(self) -> str:
        """``left``, ``right``, ``planar3`` or ``file:<stem>``."""
        if self.body == "icub":
            return self.arm
        if self.body in BODIES:
            return self.body
        return f"file:{Path(self.body).stem}"

    @property
    def is_file(self) -> bool:
        return self.body not in BODIES

    @property
    def scene(self) -> str:
        """The scene file the body draws in (the eyes are this scene's)."""
        from shapeshaper.world.model import SCENE

        return "drawing_room_bimanual" if self.name in ("right", "both") else SCENE

    @property
    def calibration_choice(self) -> BodyChoice:
        """The body that calibrates the eyes of this body's scene: an iCub arm (it holds the marked
        brush); the eyes are the scene's, whichever body then draws."""
        if self.name == "both":
            return BodyChoice(arm="right")
        return self if self.body == "icub" else BodyChoice()

    def key(self) -> tuple:
        """A hashable identity, with a user file's modification time and size (a changed file is
        built again)."""
        if not self.is_file:
            return (self.name,)
        st = Path(self.body).stat()
        return (self.name, str(Path(self.body).resolve()), st.st_mtime_ns, st.st_size, self.tip)


def body_spec(choice: BodyChoice = BodyChoice(), board: BoardPose = BoardPose()) -> mujoco.MjSpec:
    """The scene with ``choice`` as the drawing body, as an editable spec (see the module doc)."""
    from shapeshaper.world.model import load_spec

    if choice.name == "left":
        return load_spec(board=board)
    if choice.name in ("right", "both"):
        from shapeshaper.world.bimanual import both_arms_spec, right_arm_spec

        return right_arm_spec(board) if choice.name == "right" else both_arms_spec(board)
    from shapeshaper.world.foreign import file_body_spec, planar3_spec

    if choice.body == "planar3":
        return planar3_spec(board)
    assert choice.tip is not None
    return file_body_spec(Path(choice.body), choice.tip, board)


@functools.lru_cache(maxsize=8)
def _compiled(key: tuple, choice: BodyChoice, board: BoardPose) -> mujoco.MjModel:
    spec = body_spec(choice, board)
    try:
        return spec.compile()
    except ValueError as exc:
        what = f"body file {choice.body}" if choice.is_file else f"the scene of body {choice.name!r}"
        raise (UserError if choice.is_file else ModelError)(f"could not compile {what}: {exc}") from exc


def load_body_model(choice: BodyChoice = BodyChoice(), board: BoardPose = BoardPose()) -> mujoco.MjModel:
    """The compiled room with ``choice`` drawing (a fresh copy on every call)."""
    import copy

    if choice.name == "left":
        from shapeshaper.world.model import load_model

        return load_model(board=board)
    return copy.copy(_compiled(choice.key(), choice, board))
