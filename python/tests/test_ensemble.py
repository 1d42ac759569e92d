"""The place-recognition pipeline from Python: configurations, stages with progress, results,
trained experts loaded into a Partition that answers as the pipeline's own network does."""
import json
import os
import signal
import subprocess
import sys
import threading

import numpy as np
import pytest

import neuroshard as ns
from neuroshard import ensemble
from conftest import SOURCE_DIR

# Calibration places 0..3 (experts 0: 0..2, 1: 3), test places 4..9 (experts 2: 4..6, 3: 7..9).
TINY = """protocol = "corridor-tiny"
seed = 5
threads = 2
[data]
root = "{root}"
reference = {{ folder = "corridor/ref", pattern = "*.jpg" }}
query = {{ folder = "corridor/query", pattern = "*.jpg" }}
[places]
calibration = [0, 4]
test = [4, 10]
block_size = 3
[ground_truth]
tolerance = 1
[network]
excitatory = 12
[training]
epochs = 2
assignment_epochs = 1
initial_rest_ms = 50
[regularisation]
theta_h_grid = [0, 2, 4]
[evaluation]
sequence_lengths = [2]
"""


@pytest.fixture(scope="module")
def tiny_config():
    return ensemble.parse_protocol_config(TINY.format(root=SOURCE_DIR / "data"), "toml", "tiny.toml", "/")


@pytest.fixture(scope="module")
def finished_run(tiny_config, tmp_path_factory):
    out = tmp_path_factory.mktemp("tiny-run")
    reports = []
    pipeline = ensemble.VprPipeline(tiny_config, out, progress=lambda *report: reports.append(report))
    pipeline.run()
    return pipeline, out, reports


def test_configuration_fields(tiny_config):
    assert tiny_config.protocol == "corridor-tiny"
    assert tiny_config.calibration == (0, 4) and tiny_config.test == (4, 10)
    expert = tiny_config.expert
    assert expert.excitatory == 12 and expert.epochs == 2
    assert expert.exc["theta_plus_mv"] == ns.LifCondAdaptive.parameters["theta_plus_mv"]
    assert expert.stdp["nu_post"] == ns.TraceStdp.defaults["nu_post"]
    changed = ensemble.ExpertConfig()
    changed.exc = {"theta_plus_mv": 0.1}
    assert changed.exc["theta_plus_mv"] == 0.1 and changed.exc["tau_m_ms"] == 100
    assert changed.training_hash() != ensemble.ExpertConfig().training_hash()


def test_configuration_errors_name_the_field(tmp_path):
    text = TINY.format(root=SOURCE_DIR / "data").replace("block_size = 3", "block_size = 0")
    with pytest.raises(ns.ConfigError, match=r"tiny\.toml.*block_size"):
        ensemble.parse_protocol_config(text, "toml", "tiny.toml", "/")
    with pytest.raises(ns.DataError, match=r"missing\.toml"):
        ensemble.load_protocol_config(tmp_path / "missing.toml")
    with pytest.raises(ns.ParameterError, match=r"lif_cond has no parameter 'tau'"):
        ensemble.ExpertConfig().inh = {"tau": 1}


def test_pipeline_stages_progress_and_results(finished_run):
    pipeline, out, reports = finished_run
    stages = {stage for stage, _, _ in reports}
    assert "train" in stages
    train = [(done, total) for stage, done, total in reports if stage == "train"]
    assert train[-1][0] == train[-1][1] > 0, "the last report of a stage says it is done"
    results = pipeline.results()
    methods = {r["method"] for r in results}
    assert "sad" in methods and any(m.startswith("ensemble-snn") for m in methods)
    on_disk = json.loads((out / "results.json").read_text())
    assert [r["method"] for r in on_disk["results"]] == [r["method"] for r in results]
    for r in results:
        assert 0.0 <= r["p_at_100r"] <= 1.0 and r["protocol"] == "corridor-tiny"
    assert "P@100R" in pipeline.results_table()
    assert (out / "experts" / "expert-0002.nsx").exists()


def test_a_stage_out_of_order_raises_with_the_cpp_message(tiny_config, tmp_path):
    pipeline = ensemble.VprPipeline(tiny_config, tmp_path)
    with pytest.raises(ns.DataError, match=r"run the train stage first"):
        pipeline.record()


def test_progress_exception_stops_the_stage(tiny_config, tmp_path):
    def stop(stage, done, total):
        if done == 3:
            raise RuntimeError("stopped by the test")

    pipeline = ensemble.VprPipeline(tiny_config, tmp_path, progress=stop)
    with pytest.raises(RuntimeError, match="stopped by the test"):
        pipeline.train()


INTERRUPTED = """
import signal, sys
signal.signal(signal.SIGINT, signal.default_int_handler)
from neuroshard import ensemble
config = ensemble.parse_protocol_config(sys.argv[1], "toml", "tiny.toml", "/")
config.expert.epochs = 1000  # far longer than the test waits
def progress(stage, done, total):
    if done == 1:
        print("started", flush=True)
try:
    ensemble.VprPipeline(config, sys.argv[2], progress=progress).train()
    print("finished")
except KeyboardInterrupt:
    print("interrupted")
"""


def test_ctrl_c_stops_a_stage_with_keyboard_interrupt(tmp_path):
    text = TINY.format(root=SOURCE_DIR / "data")
    child = subprocess.Popen([sys.executable, "-c", INTERRUPTED, text, str(tmp_path)], stdout=subprocess.PIPE,
                             stderr=subprocess.DEVNULL, text=True, env=os.environ)
    def next_word():  # the pipeline's log lines go to the same output
        for line in child.stdout:
            if not line.startswith("["):
                return line.strip()
        return None

    watchdog = threading.Timer(120, child.kill)  # a stop that does not come fails the test, not hangs it
    watchdog.start()
    try:
        assert next_word() == "started"
        child.send_signal(signal.SIGINT)
        assert next_word() == "interrupted"
        assert child.wait(timeout=60) == 0
    finally:
        watchdog.cancel()
        child.kill()


def test_expert_file_into_a_partition_answers_as_the_pipeline(finished_run, tiny_config):
    _, out, _ = finished_run
    config = tiny_config.expert
    model = ensemble.load_expert(out / "experts" / "expert-0002.nsx", config.training_hash())
    assert model.weights.shape == (784, 12) and model.weights.dtype == np.float32
    assert (model.block, model.first_place, model.places) == (2, 4, 3)
    images = np.stack([ensemble.preprocess_image(SOURCE_DIR / "data" / "corridor" / "query" / f"{i:07d}.jpg")
                       for i in range(4, 7)])
    counts, first = ensemble.respond(config, model, images, ensemble.Pass.Query)
    assert counts.shape == (3, 12) and counts.sum() > 0

    net = ensemble.expert_partition(config, model, ensemble.Pass.Query)
    source, exc = net.population("input"), net.population("exc")
    spikes, first_spikes = net.monitor_spike_counts(exc), net.monitor_first_spikes(exc)
    net.set_learning(False)
    source.set_all(0.0)
    net.run(config.initial_rest_ms)
    for q, image in enumerate(images):
        spikes.restart()
        first_spikes.restart(net.now)
        source.set_rates(ensemble.input_rates(image, config))
        net.run(config.stimulus_ms)
        source.set_all(0.0)
        net.run(config.rest_ms)
        np.testing.assert_array_equal(spikes.counts, counts[q])
        expected_first = np.where(first[q] == ensemble.NO_FIRST_SPIKE, -1, first[q].astype(np.int64))
        np.testing.assert_array_equal(first_spikes.first_spikes, expected_first)


def test_expert_files_round_trip(tmp_path, tiny_config):
    config = tiny_config.expert
    model = ensemble.initial_expert(config, 5, 0, 0, 3)
    ensemble.save_expert(tmp_path / "expert-0000.nsx", model)
    loaded = ensemble.load_expert(tmp_path / "expert-0000.nsx")
    np.testing.assert_array_equal(loaded.weights, model.weights)
    np.testing.assert_array_equal(loaded.delays_ms, model.delays_ms)
    (tmp_path / "broken.nsx").write_bytes(b"NSHARD01 not an expert")
    with pytest.raises(ns.ModelFileError, match=r"broken\.nsx"):
        ensemble.load_expert(tmp_path / "broken.nsx")


def test_train_expert_from_python(tiny_config):
    config = tiny_config.expert
    images = np.stack([ensemble.preprocess_image(SOURCE_DIR / "data" / "corridor" / "ref" / f"{i:07d}.jpg")
                       for i in range(3)])
    done = []
    model = ensemble.train_expert(config, ensemble.initial_expert(config, 5, 0, 0, 3), [images],
                                  progress=lambda stage, d, total: done.append((d, total)))
    assert done[-1] == (6, 6)  # 2 epochs x 3 places
    assert model.assignment.shape == (12,) and (model.assignment != ensemble.UNASSIGNED).any()
    with pytest.raises(ns.ParameterError, match=r"references\[0\] must hold 28 x 28 images"):
        ensemble.train_expert(config, ensemble.initial_expert(config, 5, 0, 0, 3), [np.zeros((3, 10), np.uint8)])
