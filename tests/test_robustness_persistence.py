"""Nothing lost: a ``teach`` killed (SIGKILL) at random moments leaves the previous memory and
calibration intact and loadable; Ctrl-C (SIGINT) stops with exit 130 and one line saying what was
kept; two ``teach`` runs sharing one home folder both keep what they learned (the lock); a full or
read-only home or output folder is a clear error before any work."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from shapeshaper.home import CALIBRATION_FILE
from shapeshaper.learning.memory import LongTermMemory
from shapeshaper.lesson.calibrate import BabbleConfig, calibration_fingerprint
from shapeshaper.vision.calib_io import load_cached_calibration
from sigint_child import MARKER

ENV = {**os.environ, "MUJOCO_GL": "egl", "PYTHONUNBUFFERED": "1"}


def _teach(home, *args) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "shapeshaper", "teach", "--home", str(home), *args],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=ENV)


def _keys(memory: LongTermMemory) -> dict:
    return {(e.kind, e.types, e.orientations, np.round(e.geometry, 3).tobytes()): e.score for e in memory.entries}


def _assert_kept(home, before: dict) -> LongTermMemory:
    """The memory loads and still holds every earlier association (at least as good)."""
    m = LongTermMemory.open(home)
    now = _keys(m)
    for k, score in before.items():
        assert k in now and now[k] >= score
    assert load_cached_calibration(home / CALIBRATION_FILE, calibration_fingerprint(BabbleConfig())) is not None
    return m


@pytest.fixture(scope="module")
def taught_home(tmp_path_factory):
    """A home folder that learned ``bump-up`` and ``line`` (calibration cached)."""
    from shapeshaper.cli import main

    home = tmp_path_factory.mktemp("taught")
    for shape in ("bump-up", "line"):
        assert main(["teach", "--shape", shape, "--mental-only", "--home", str(home)]) == 0
    return home


@pytest.mark.slow
def test_sigkill_at_random_moments_keeps_memory_and_calibration(taught_home, tmp_path):
    rng = np.random.default_rng(9)
    home = tmp_path / "home"
    shutil.copytree(taught_home, home)
    before = _keys(LongTermMemory.open(home))
    for delay in sorted(rng.uniform(0.5, 4.5, size=4)):  # imports, demonstration, learning, memory writes
        p = _teach(home, "--shape", "S", "--mental-only", "--seed", str(int(delay * 1000)))
        time.sleep(delay)
        p.send_signal(signal.SIGKILL)
        p.communicate(timeout=60)
        before = _keys(_assert_kept(home, before))  # what the killed run wrote is kept too
    # a lesson after the kills runs normally on what was kept
    p = _teach(home, "--shape", "S", "--mental-only")
    out, err = p.communicate(timeout=120)
    assert p.returncode == 0, err
    _assert_kept(home, before)


@pytest.mark.slow
def test_two_teach_runs_share_one_home(tmp_path):
    home = tmp_path / "shared"
    runs = [_teach(home, "--shape", s, "--mental-only", "--json") for s in ("bump-up", "line")]
    outs = [p.communicate(timeout=300) for p in runs]
    assert [p.returncode for p in runs] == [0, 0], [e for _, e in outs]
    m = _assert_kept(home, {})
    shapes = {e.shape for e in m.entries}
    assert {"bump-up", "line"} <= shapes  # neither overwrote the other's associations
    assert not [f for f in os.listdir(home) if f.endswith(".tmp")]


CHILD = os.path.join(os.path.dirname(__file__), "sigint_child.py")


def _teach_until(state: str, home, *args) -> subprocess.Popen:
    """``shapeshaper teach`` that stops at ``state`` and waits there for the signal
    (``tests/sigint_child.py``)."""
    return subprocess.Popen([sys.executable, CHILD, state, "teach", "--home", str(home), *args],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=ENV)


def _wait_for(p: subprocess.Popen, needle: str, timeout: float) -> list[str]:
    """Read the child's stderr until a line holds ``needle`` (its state marker)."""
    lines, t0 = [], time.time()
    while time.time() - t0 < timeout:
        line = p.stderr.readline()
        if not line:
            break
        lines.append(line)
        if needle in line:
            return lines
    p.kill()
    raise AssertionError(f"{needle!r} not seen: {''.join(lines)}")


def _interrupt_at(p: subprocess.Popen, state: str) -> tuple[list[str], str]:
    """Wait for the child to report ``state``, send SIGINT; (stderr lines before, stderr after)."""
    before = _wait_for(p, MARKER + state, 300)
    p.send_signal(signal.SIGINT)
    try:
        out, err = p.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        p.kill()
        out, err = p.communicate()
        raise AssertionError(f"no exit within 60 s of the SIGINT at {state}; the child said:\n{err}") from None
    assert p.returncode == 130, "".join(before) + err
    assert "Traceback" not in err
    return before, err


@pytest.mark.slow
def test_ctrl_c_stops_cleanly_and_says_what_was_kept(taught_home, tmp_path):
    """Ctrl-C during the real drawing (the memory written): exit 130, one line saying what was kept."""
    home = tmp_path / "home"
    shutil.copytree(taught_home, home)
    before = _keys(LongTermMemory.open(home))
    p = _teach_until("drawing", home, "--shape", "line")  # learns (memory written), then draws for real
    lines, err = _interrupt_at(p, "drawing")
    assert any(line.startswith("learned:") or "learned:" in line for line in lines)
    last = err.strip().splitlines()[-1]
    assert last.startswith("shapeshaper: interrupted: long-term memory "), last
    m = _assert_kept(home, before)
    assert f"kept with {len(m)} associations" in last and "calibration cached" in last


@pytest.mark.slow
def test_ctrl_c_during_calibration(tmp_path):
    """Ctrl-C while babbling, nothing cached yet: exit 130, one line; the memory still loads."""
    home = tmp_path / "fresh"
    p = _teach_until("babbling", home, "--shape", "line", "--mental-only")
    _, err = _interrupt_at(p, "babbling")
    last = err.strip().splitlines()[-1]
    assert last.startswith("shapeshaper: interrupted: long-term memory ") and "no calibration cached yet" in last
    assert len(LongTermMemory.open(home)) == 0  # loads: nothing was learned, nothing half-written
    assert not [f for f in os.listdir(home) if f.endswith(".tmp")]
    assert not (home / CALIBRATION_FILE).exists()


def _in_private_mount(script: str) -> subprocess.CompletedProcess | None:
    """Run ``script`` in a private mount namespace (its tmpfs mounts vanish with it); None if the
    machine does not allow one."""
    if shutil.which("unshare") is None:
        return None
    probe = subprocess.run(["unshare", "-Urm", "true"], capture_output=True)
    if probe.returncode != 0:
        return None
    return subprocess.run(["unshare", "-Urm", "sh", "-c", script], capture_output=True, text=True, env=ENV,
                          timeout=120)


@pytest.mark.parametrize("case,needle", [
    ("full_home", "home folder"),
    ("full_out", "output folder"),
    ("readonly_home", "home folder"),
])
def test_full_or_read_only_folders_are_refused_before_any_work(tmp_path, case, needle):
    mnt = tmp_path / "mnt"
    mnt.mkdir()
    home = tmp_path / "home"
    opts = "ro" if case.startswith("readonly") else "size=192k"
    fill = "" if case.startswith("readonly") else f"dd if=/dev/zero of={mnt}/fill bs=1k count=180 2>/dev/null; "
    target = ["--home", f"{mnt}/home"] if case.endswith("home") else ["--home", str(home), "--out", f"{mnt}/out"]
    cmd = " ".join([sys.executable, "-m", "shapeshaper", "teach", "--shape", "line", *target])
    r = _in_private_mount(f"mount -t tmpfs -o {opts} tmpfs {mnt} && {fill}{cmd}")
    if r is None:
        pytest.skip("no private mount namespace on this machine")
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("shapeshaper: error: ") and needle in lines[0], r.stderr
    assert "No space left" in lines[0] or "Read-only" in lines[0]
    assert not (home / CALIBRATION_FILE).exists()  # refused before calibrating


def test_a_failed_memory_write_is_a_user_error_and_keeps_the_old(tmp_path, monkeypatch):
    """A disk that fills up during the lesson: the write fails with one line, the old memory stays."""
    from shapeshaper import atomic
    from shapeshaper.errors import UserError
    from shapeshaper.lesson.teach import teach

    teach("line", home=tmp_path, mental_only=True)
    before = (tmp_path / "memory.json").read_bytes()

    def full(fd):
        raise OSError(28, "No space left on device")

    import types

    fake_os = types.SimpleNamespace(**{k: getattr(os, k) for k in dir(os) if not k.startswith("__")})
    fake_os.fsync = full  # only the atomic writer's disk is full (the up-front probe passed)
    monkeypatch.setattr(atomic, "os", fake_os)
    with pytest.raises(UserError, match="No space left"):
        teach("bump-up", home=tmp_path, mental_only=True)
    monkeypatch.undo()
    assert (tmp_path / "memory.json").read_bytes() == before
    assert len(LongTermMemory.open(tmp_path)) > 0
    assert not [f for f in os.listdir(tmp_path) if f.endswith(".tmp")]
