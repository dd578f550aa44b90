"""The installed entry point ends the process itself (``shapeshaper.cli.exit_process``): what a
command printed still arrives whole, its exit code is the process's, ``atexit`` handlers still run,
and under a profiler the normal exit (and the profiler's report) is kept."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import textwrap

import pytest

from shapeshaper.cli import main


def _run(code: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True, timeout=300)


def test_a_commands_whole_output_arrives_through_a_pipe(capsys):
    assert main(["shapes", "--json"]) == 0
    expected = capsys.readouterr().out
    r = subprocess.run([sys.executable, "-m", "shapeshaper", "shapes", "--json"], capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0 and r.stdout == expected
    assert json.loads(r.stdout)["shapes"]


def test_the_exit_code_and_the_one_error_line_are_the_processs():
    r = subprocess.run([sys.executable, "-m", "shapeshaper", "shapes", "--shape", "bumpup"], capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr.count("\n") == 1 and "bump-up" in r.stderr


def test_atexit_handlers_run_before_the_process_ends():
    r = _run("""
        import atexit, sys
        atexit.register(lambda: print("atexit ran", flush=True))
        from shapeshaper.cli import entry
        sys.argv = ["shapeshaper", "shapes"]
        entry()
        print("entry returned")
    """)
    assert r.returncode == 0
    assert r.stdout.rstrip().endswith("atexit ran") and "entry returned" not in r.stdout


def test_under_a_profiler_entry_returns_for_the_normal_exit():
    r = _run("""
        import cProfile, sys
        from shapeshaper.cli import entry
        sys.argv = ["shapeshaper", "shapes"]
        prof = cProfile.Profile()
        rv = prof.runcall(entry)
        print("entry returned", rv)
    """)
    assert r.returncode == 0 and "entry returned 0" in r.stdout


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("rerun") is None, reason="the rerun CLI is not installed")
def test_a_recording_written_by_the_installed_command_is_whole(tmp_path):
    """rerun streams a recording from its own thread: the process's own exit comes after the
    recording is flushed and closed, and the file verifies."""
    rrd = tmp_path / "demo.rrd"
    r = subprocess.run([sys.executable, "-m", "shapeshaper", "demo", "--shape", "dot", "--out", str(tmp_path / "out"),
                        "--rrd", str(rrd), "--home", str(tmp_path / "home")], capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stderr
    v = subprocess.run([shutil.which("rerun"), "rrd", "verify", str(rrd)], capture_output=True, text=True, timeout=120)
    assert v.returncode == 0, v.stdout + v.stderr
