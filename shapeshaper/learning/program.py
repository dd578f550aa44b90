"""The motor command set of a whole drawing: strokes and pen-up / pen-down reaches as one joint
trajectory with its predicted tip path and pen state, ready for execution."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shapeshaper import config

__all__ = ["MotorProgram", "assemble_program"]


@dataclass(frozen=True, eq=False)
class MotorProgram:
    """The motor command set of a whole drawing, ready for execution.

    Attributes:
        t: (N,) mental time of each sample (increasing; the spacing differs between segments).
        q: (N, n) joint trajectory of the drawing body (the left arm's: J0-J2 trunk, J3-J9 arm), rad.
        p_tip_world: (N, 3) brush tip predicted by the forward model, m.
        pen_down: (N,) bool, the brush is meant to be on the paper (a stroke being drawn).
        segments: ``(kind, stroke, start, stop)`` sample ranges; kind ``"reach"`` (pen up/down)
            or ``"stroke"``.
        joint_names: the ``q`` columns.
    """

    t: np.ndarray
    q: np.ndarray
    p_tip_world: np.ndarray
    pen_down: np.ndarray
    segments: tuple[tuple[str, int, int, int], ...]
    joint_names: tuple[str, ...] = config.DRIVEN_JOINTS

    @property
    def n_samples(self) -> int:
        return len(self.t)

    @property
    def n_pen_up_down(self) -> int:
        """PUPD movements between strokes (reaches that are neither the first approach nor the final lift)."""
        return max(0, sum(1 for s in self.segments if s[0] == "reach") - 2)

    def to_json(self) -> dict:
        return {"n_samples": self.n_samples, "duration": float(self.t[-1] - self.t[0]) if len(self.t) else 0.0,
                "segments": [list(s) for s in self.segments], "joint_names": list(self.joint_names)}


def assemble_program(pieces: list[tuple[str, int, np.ndarray, np.ndarray, np.ndarray]],
                     joint_names: tuple[str, ...] = config.DRIVEN_JOINTS) -> MotorProgram:
    """Concatenate ``(kind, stroke, t, q, p_tip)`` pieces (reaches and strokes) into one program
    of the body whose driven joints are ``joint_names`` (the ``q`` columns).
    Each piece's first sample repeats the previous piece's last and is dropped."""
    ts, qs, ps, pens, segs = [], [], [], [], []
    t_off = 0.0
    n = 0
    for i, (kind, stroke, t, q, p) in enumerate(pieces):
        a = 0 if i == 0 else 1
        tt = np.asarray(t)[a:] - t[0] + t_off
        ts.append(tt)
        qs.append(np.asarray(q)[a:])
        ps.append(np.asarray(p)[a:])
        pens.append(np.full(len(tt), kind == "stroke"))
        segs.append((kind, int(stroke), n, n + len(tt)))
        n += len(tt)
        t_off = float(tt[-1]) if len(tt) else t_off
    return MotorProgram(np.concatenate(ts), np.concatenate(qs), np.concatenate(ps), np.concatenate(pens), tuple(segs),
                        joint_names=tuple(joint_names))
