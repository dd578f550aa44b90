"""Shared fixtures. MUJOCO_GL must be set before mujoco is imported anywhere."""

import os

os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("PYOPENGL_PLATFORM", "egl")

import pytest  # noqa: E402


@pytest.fixture(scope="session")
def model():
    """The compiled drawing room (shared; tests must not modify it)."""
    from shapeshaper import load_model

    return load_model()


@pytest.fixture
def room():
    """A fresh DrawingRoom at the home pose; its renderer is closed afterwards."""
    from shapeshaper.world.room import DrawingRoom

    r = DrawingRoom()
    yield r
    r.close()
