"""The engine from Python: populations with keyword parameters, connectivity from numpy, monitors,
state arrays that are views of the simulation, and errors that name the parameter."""
import gc

import numpy as np
import pytest

import neuroshard as ns


def small_network(seed=1, learning=True):
    net = ns.Partition(0.1, seed)
    source = net.add_population(ns.PoissonSource, "input", 40)
    exc = net.add_population(ns.LifCondAdaptive, "exc", 10)
    inh = net.add_population(ns.LifCond, "inh", 10)
    rng = np.random.default_rng(seed)
    w = rng.uniform(0.3, 0.6, (40, 10)).astype(np.float32)
    delays = rng.uniform(0, 5, (40, 10)).astype(np.float32)
    plastic = net.connect(source, exc, "ge", ns.Dense(w, delays), ns.TraceStdp())
    net.connect(exc, inh, "ge", ns.OneToOne(10.4))
    net.connect(inh, exc, "gi", ns.AllToAllButSelf(17.0))
    net.set_learning(learning)
    source.set_all(100.0)
    return net, source, exc, inh, plastic, w


def test_parameters_as_keywords():
    net = ns.Partition(dt_ms=0.05, seed=3)
    assert (net.dt_ms, net.seed) == (0.05, 3)
    curr = net.add_population(ns.LifCurr, "curr", 5, v_init_mv=-70, membrane="exponential")
    np.testing.assert_array_equal(curr.v, np.full(5, -70, np.float32))
    exc = net.add_population(ns.LifCondAdaptive, "exc", 4, theta_init_mv=12.5, conductances=ns.Integration.Exponential)
    np.testing.assert_allclose(exc.theta, 12.5)
    assert ns.LifCondAdaptive.parameters["tau_m_ms"] == 100
    assert ns.LifCond.ports == ("ge", "gi")
    assert ns.LifCurrPopulation.variables == ("v", "i_syn")
    assert isinstance(exc, ns.LifCondAdaptivePopulation) and exc.model_name == "lif_cond_adaptive"
    assert [p.name for p in net.populations] == ["curr", "exc"]
    assert net.population("exc") is exc


@pytest.mark.parametrize(
    "call, words",
    [
        (lambda net: net.add_population(ns.LifCond, "x", 3, tau_m_ms=-1), ["tau_m_ms", "-1"]),
        (lambda net: net.add_population(ns.LifCond, "x", 3, tau_mm=5), ["tau_mm", "tau_m_ms"]),
        (lambda net: net.add_population(ns.LifCond, "x", 3, tau_m_ms="fast"), ["tau_m_ms", "number"]),
        (lambda net: net.add_population(ns.LifCurr, "x", 3, membrane="rk4"), ["membrane", "euler"]),
        (lambda net: net.add_population(ns.LifCond, "x", 0), ["size"]),
        (lambda net: net.add_population(ns.PoissonSource, "x", 3, initial_rate_hz=-2), ["initial_rate_hz"]),
        (lambda net: net.add_population(ns.SpikeListSource, "x", 3, times_ms=[1.0], sources=[5]), ["sources[0]", "5"]),
        (lambda net: net.add_population(int, "x", 3), ["model"]),
        (lambda net: ns.TraceStdp(tau_pre_ms=0), ["tau_pre_ms"]),
        (lambda net: ns.TraceStdp(nu_pre=1e-4, w_min=2, w_max=1), ["w_min", "w_max"]),
        (lambda net: net.run(-5), ["duration_ms"]),
        (lambda net: ns.Partition(dt_ms=0), ["dt_ms"]),
    ],
)
def test_bad_arguments_raise_naming_the_parameter(call, words):
    net = ns.Partition(0.1, 1)
    with pytest.raises(ValueError) as raised:
        call(net)
    assert isinstance(raised.value, ns.ParameterError)
    for word in words:
        assert word in str(raised.value)


def test_bad_connections_raise_naming_what_is_wrong():
    net = ns.Partition(0.1, 1)
    a = net.add_population(ns.PoissonSource, "a", 4)
    b = net.add_population(ns.LifCond, "b", 3)
    with pytest.raises(ns.ParameterError, match=r"weights is 3x3, expected 4x3"):
        net.connect(a, b, "ge", ns.Dense(np.ones((3, 3), np.float32)))
    with pytest.raises(ns.ParameterError, match=r"no input port 'g_e'.*ge, gi"):
        net.connect(a, b, "g_e", ns.Dense(np.ones((4, 3), np.float32)))
    with pytest.raises(ns.ParameterError, match=r"takes no plasticity rule"):
        net.connect(b, b, "gi", ns.AllToAllButSelf(1.0), ns.TraceStdp())
    with pytest.raises(ns.ParameterError, match=r"row_offsets has 2 entries, expected 5"):
        net.connect(a, b, "ge", ns.Sparse([0, 1], [0], [1.0]))
    with pytest.raises(ns.ParameterError, match=r"rates has 3 values, expected 4"):
        a.set_rates([1.0, 2.0, 3.0])
    with pytest.raises(ns.ParameterError, match=r"rate must be a finite number >= 0"):
        a.set_rates([1.0, -2.0, 3.0, 4.0])


def test_views_see_updates_and_writes_reach_the_simulation():
    net, source, exc, inh, plastic, _ = small_network()
    counts = net.monitor_spike_counts(exc)
    v = exc.v
    before = v.copy()
    seen = counts.counts
    assert not seen.flags.writeable and v.flags.writeable
    net.run(100)
    assert not np.array_equal(v, before), "the view follows the membrane"
    assert v.base is not None and np.shares_memory(v, exc.v)
    assert seen.sum() == counts.total() > 0, "the counts view follows the monitor"
    counts.restart()
    assert seen.sum() == 0
    # A write into the view is the network's state: neurons set far below threshold integrate from
    # there and stay silent.
    exc.v[:] = -1000.0
    exc.refractory_left[:] = 0
    assert exc.read("v", 3) == -1000.0
    counts.restart()
    net.run(1)
    assert (exc.v < -500).all() and counts.total() == 0
    # The population keeps its partition alive: views stay valid without the Python partition.
    del net, source, inh, plastic
    gc.collect()
    assert np.isfinite(exc.v).all() and len(exc.v) == 10


def test_weights_are_sources_by_targets():
    net, _, exc, _, plastic, w = small_network(learning=False)
    assert isinstance(plastic, ns.TraceStdpProjection) and plastic.plastic
    # Per-synapse delays: each row is stored by delay, so the sources x targets form is a copy.
    assert not plastic.matrix.dense_rows
    dense = plastic.weights()
    np.testing.assert_array_equal(dense, w)
    assert not dense.flags.writeable
    storage = plastic.matrix.weights
    targets, sources = plastic.matrix.target_ids, plastic.matrix.source_ids()
    np.testing.assert_array_equal(storage, w[sources, targets])
    # set_weights scatters into the storage; normalise_incoming scales each target's column.
    plastic.set_weights(2 * w)
    np.testing.assert_array_equal(plastic.weights(), 2 * w)
    ns.normalise_incoming(plastic.matrix, 5.0)
    np.testing.assert_allclose(plastic.weights().sum(axis=0), 5.0, rtol=1e-5)
    assert ns.incoming_sum(plastic.matrix, 0) == pytest.approx(5.0, rel=1e-5)
    with pytest.raises(ns.ParameterError, match=r"40 x 10"):
        plastic.set_weights(np.ones((10, 40), np.float32))


def test_whole_row_weights_are_a_view():
    net = ns.Partition(0.1, 1)
    a = net.add_population(ns.PoissonSource, "a", 6)
    b = net.add_population(ns.LifCond, "b", 4)
    w = np.arange(24, dtype=np.float32).reshape(6, 4) / 24
    static = net.connect(a, b, "ge", ns.Dense(w, delay_ms=1.0))
    assert isinstance(static, ns.MatrixProjection) and not static.plastic
    assert static.matrix.dense_rows and static.delivers_whole_rows
    view = static.weights()
    np.testing.assert_array_equal(view, w)
    assert view.flags.writeable and np.shares_memory(view, static.matrix.weights)
    view[0, 0] = 0.75
    assert static.matrix.weights[0] == np.float32(0.75)


def test_learning_changes_weights_and_theta():
    net, source, exc, _, plastic, w = small_network(learning=True)
    theta0 = exc.theta.copy()
    net.run(200)
    assert not np.array_equal(plastic.weights(), w)
    assert (exc.theta >= theta0 - 1e-3).all() and (exc.theta > theta0).any()
    exc.theta = np.full(10, 30.0)
    np.testing.assert_allclose(exc.theta, 30.0, rtol=1e-6)
    with pytest.raises(ns.ParameterError, match=r"theta has 3 values, expected 10"):
        exc.theta = np.ones(3)
    # Learning off: weights and theta hold.
    net.set_learning(False)
    frozen_w, frozen_theta = plastic.weights(), exc.theta
    net.run(100)
    np.testing.assert_array_equal(plastic.weights(), frozen_w)
    np.testing.assert_array_equal(exc.theta, frozen_theta)


def test_monitors():
    net = ns.Partition(0.1, 1)
    src = net.add_population(ns.SpikeListSource, "src", 3, times_ms=[1.0, 2.0, 2.0, 5.0], sources=[0, 1, 2, 0])
    curr = net.add_population(ns.LifCurr, "curr", 3)
    net.connect(src, curr, "i_syn", ns.OneToOne(5.0))
    raster = net.monitor_spikes(src)
    first = net.monitor_first_spikes(src)
    first.restart(net.now)
    trace = net.monitor_state(curr, "i_syn", [0, 2])
    net.run(10)
    steps, neurons = raster.events()
    np.testing.assert_array_equal(steps, [10, 20, 20, 50])
    np.testing.assert_array_equal(neurons, [0, 1, 2, 0])
    np.testing.assert_array_equal(first.first_spikes, [10, 20, 20])
    samples = trace.samples()
    assert samples.shape == (100, 2) and trace.steps_recorded == 100
    # The spike at step 10 arrives in the same step and decays after it.
    assert samples[9, 0] == 0 and samples[10, 0] > 0 and samples[11, 0] < samples[10, 0]
    first.restart(net.now)
    assert (first.first_spikes == ns.FirstSpikeMonitor.NO_SPIKE).all()
    with pytest.raises(ns.ParameterError, match=r"no variable 'theta'"):
        net.monitor_state(curr, "theta", [0])
    with pytest.raises(ns.ParameterError, match=r"neuron 7 out of range"):
        net.monitor_state(curr, "v", [7])


def test_relaxed_rest_and_step_counter():
    net, source, *_ = small_network(learning=False)
    net.run(50)
    assert net.now == 500 and net.time_ms == pytest.approx(50.0)
    source.set_all(0.0)
    relaxed = net.run_relaxed(500)
    assert relaxed > 0 and net.now == 5500
