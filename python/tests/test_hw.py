"""The hardware layer from Python: profiles and compiled experts, their reports as dicts."""
import numpy as np
import pytest

import neuroshard as ns
from neuroshard import ensemble, hw


@pytest.fixture(scope="module")
def experts():
    config = ensemble.ExpertConfig()
    config.excitatory = 20
    return config, [ensemble.initial_expert(config, 3, block, 3 * block, 3) for block in range(2)]


def test_builtin_profiles():
    loihi = hw.builtin_profile("loihi1")
    assert loihi.name == "loihi1"
    d = loihi.to_dict()
    assert d["core"]["compartments"] > 0
    with pytest.raises(ns.Error, match=r"loihi9"):
        hw.builtin_profile("loihi9")


def test_compile_report_as_dict(experts):
    config, models = experts
    report = hw.compile(models, config, profile="loihi1")
    assert isinstance(report, hw.HardwareReport) and report.experts == 2
    d = report.to_dict()
    assert d["profile"]["name"] == "loihi1"
    assert isinstance(d, dict) and len(d["experts"]) == 2
    assert "cores" in report.to_table().lower()
    cost = hw.measure_queries(report, [np.full(784, 20.0, np.float32)], image_ms=50, rest_ms=20, initial_rest_ms=10)
    assert cost["queries"] == 1 and cost["profile"] == "loihi1"


def test_compile_from_a_folder(experts, tmp_path):
    config, models = experts
    for m in models:
        ensemble.save_expert(tmp_path / f"expert-{m.block:04d}.nsx", m)
    report = hw.compile(tmp_path, config, profile="loihi2", weight_bits=6)
    assert report.to_dict()["profile"]["name"] == "loihi2"


def test_compile_errors_name_the_option(experts, tmp_path):
    config, models = experts
    with pytest.raises(ns.ParameterError, match=r"thresholds must be 'cluster' or 'split-cores', got 'median'"):
        hw.compile(models, config, thresholds="median")
    with pytest.raises(ns.DataError, match=r"holds no trained expert"):
        hw.compile(tmp_path, config)
    with pytest.raises(ns.ParameterError, match=r"experts is empty"):
        hw.compile([], config)
