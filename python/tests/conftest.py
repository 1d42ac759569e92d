"""Paths the tests read from the environment ctest gives them (python/tests/CMakeLists.txt)."""
import os
import pathlib

import pytest


def _path(variable):
    value = os.environ.get(variable)
    return pathlib.Path(value) if value else None


SOURCE_DIR = _path("NEUROSHARD_SOURCE_DIR") or pathlib.Path(__file__).resolve().parents[2]
BUILD_DIR = _path("NEUROSHARD_BUILD_DIR")
SHARED_DATA = _path("NEUROSHARD_SHARED_DATA")
SPIKE_REFERENCE = _path("NEUROSHARD_SPIKE_REFERENCE")
REFERENCE_EXPERT = _path("NEUROSHARD_REFERENCE_EXPERT")
PRESENTATION_SPEED = _path("NEUROSHARD_PRESENTATION_SPEED")


def require(path, what):
    """The path, or the test skipped when it is not there."""
    if path is None or not path.exists():
        pytest.skip(f"{what} not available ({path})")
    return path
