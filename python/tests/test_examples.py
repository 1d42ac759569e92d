"""The Python examples run, and the reference expert gives the C++ example's spike counts."""
import os
import subprocess
import sys

import pytest

from conftest import PRESENTATION_SPEED, REFERENCE_EXPERT, SOURCE_DIR, require

sys.path.insert(0, str(SOURCE_DIR / "python" / "bench"))
import presentation_speed  # noqa: E402

EXAMPLES = SOURCE_DIR / "examples" / "python"
IMAGE = SOURCE_DIR / "data" / "nordland-mini" / "summer" / "images-07460.png"


def run_python(script, *args):
    return subprocess.run([sys.executable, str(EXAMPLES / script), *map(str, args)], check=True,
                          capture_output=True, text=True, env=os.environ).stdout


@pytest.mark.parametrize("image", [IMAGE, SOURCE_DIR / "data" / "nordland-mini" / "winter" / "images-07460.png"])
def test_reference_expert_same_counts_as_cpp(image):
    program = require(REFERENCE_EXPERT, "the C++ example reference_expert")
    cpp = subprocess.run([str(program), str(image)], check=True, capture_output=True, text=True).stdout
    python = run_python("reference_expert.py", image)
    cpp = cpp[cpp.index("excitatory spikes"):]  # the C++ program prints its network's spec first
    assert python == cpp
    assert "neuron " in python, "the expert fired"


def test_training_presentations_same_counts_as_cpp():
    """Presentation after presentation the counts depend on what STDP and theta learned before."""
    program = require(PRESENTATION_SPEED, "the C++ presentation program")
    files = sorted((SOURCE_DIR / "data" / "nordland-mini" / "summer").glob("*.png"))[:8]
    _, cpp = presentation_speed.cpp_round(program, files)
    _, python = presentation_speed.python_round(files)
    assert python == cpp
    assert len(set(cpp)) > 1, "the presentations differ, so the comparison sees learning"


def test_training_example_runs():
    out = run_python("train_diehl_cook.py", "--data", SOURCE_DIR / "data" / "nordland-mini", "--places", 6,
                     "--every", 1, "--epochs", 1, "--neurons", 12)
    assert "6 training presentations" in out
    assert "winter (the same places)" in out
