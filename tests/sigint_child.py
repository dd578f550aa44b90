"""The child process of the Ctrl-C tests: a ``shapeshaper`` command that stops at a known state.

    python tests/sigint_child.py STATE shapeshaper-args...

runs ``shapeshaper`` (:func:`shapeshaper.cli.entry`, as the installed command does) with a hook
that, once the lesson reaches ``STATE``, writes the line ``MARKER + STATE`` to stderr and waits
there for the parent's SIGINT (the Ctrl-C then arrives in that state, whatever the machine's load).
States:

* ``babbling``: calibration by arm babbling is under way (3 babbling poses seen), nothing cached;
* ``drawing``: the real drawing is under way (200 physics steps of it), the memory written.

No signal within ``WAIT_S``: the child fails loudly (a traceback the test sees).
"""

from __future__ import annotations

import sys
import time

MARKER = "sigint-child: at "
WAIT_S = 120.0


def _wait_for_the_signal(state: str) -> None:
    print(MARKER + state, file=sys.stderr, flush=True)
    t0 = time.monotonic()
    while time.monotonic() - t0 < WAIT_S:
        time.sleep(0.01)  # a SIGINT raises KeyboardInterrupt here, inside the lesson
    raise RuntimeError(f"sigint_child: no SIGINT within {WAIT_S} s at {state}")


def _hook_babbling() -> None:
    from shapeshaper.lesson import calibrate

    real = calibrate.babble

    def babble(room, *args, **kwargs):
        cls = type(room)
        render = cls.render_pair
        seen = [0]

        def render_pair(self, *a, **k):
            out = render(self, *a, **k)
            seen[0] += 1
            if seen[0] == 3:
                _wait_for_the_signal("babbling")
            return out

        cls.render_pair = render_pair
        try:
            return real(room, *args, **kwargs)
        finally:
            cls.render_pair = render

    calibrate.babble = babble


def _hook_drawing() -> None:
    from shapeshaper.lesson import draw as draw_module

    real = draw_module.draw

    def draw(*args, on_step=None, **kwargs):
        steps = [0]

        def step(room):
            if on_step is not None:
                on_step(room)
            steps[0] += 1
            if steps[0] == 200:
                _wait_for_the_signal("drawing")

        return real(*args, on_step=step, **kwargs)

    draw_module.draw = draw


HOOKS = {"babbling": _hook_babbling, "drawing": _hook_drawing}


def main() -> int:
    import signal

    # a Ctrl-C must reach this process whatever its parent left behind: a SIGINT ignored or
    # blocked there would be inherited, and Python raises KeyboardInterrupt only under its own
    # handler
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})
    signal.signal(signal.SIGINT, signal.default_int_handler)
    state, args = sys.argv[1], sys.argv[2:]
    HOOKS[state]()
    from shapeshaper.cli import entry

    sys.argv = ["shapeshaper", *args]
    return entry()


if __name__ == "__main__":
    sys.exit(main())
