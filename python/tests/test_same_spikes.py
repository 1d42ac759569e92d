"""The same network and seed give the same spikes and weights from Python as from C++.

spike_reference.cpp builds a network with every shipped population model and every kind of
connectivity, static and plastic, and prints every spike and the learned weights; the network
below is the same, built and run through the Python module.
"""
import subprocess

import numpy as np
import pytest

import neuroshard as ns
from conftest import SPIKE_REFERENCE, require


def python_run(seed):
    net = ns.Partition(0.1, seed, key=3)
    poisson = net.add_population(ns.PoissonSource, "poisson", 48)
    k = np.arange(60)
    listed = net.add_population(ns.SpikeListSource, "list", 10, times_ms=1.0 + 0.5 * k, sources=k % 10)
    exc = net.add_population(ns.LifCondAdaptive, "exc", 32, theta_plus_mv=0.25, v_init_mv=-65)
    inh = net.add_population(ns.LifCond, "inh", 32)
    curr = net.add_population(ns.LifCurr, "curr", 16, v_thresh_mv=-60)

    i, j = np.meshgrid(np.arange(48), np.arange(32), indexing="ij")
    w = ((i * 31 + j * 17) % 101).astype(np.float32) * np.float32(0.0078125)
    delays = ((i * 7 + j * 3) % 40).astype(np.float32) * np.float32(0.25)
    plastic = net.connect(poisson, exc, "ge", ns.Dense(w, delays), ns.TraceStdp(nu_pre=0.0078125, nu_post=0.0625))

    s, t = np.meshgrid(np.arange(10), np.arange(4), indexing="ij")
    sparse = ns.Sparse(
        row_offsets=np.arange(11) * 4,
        targets=((s * 3 + t * 5) % 32).ravel(),
        weights=(0.5 + 0.125 * t).ravel(),
        delays_ms=(0.5 * t).ravel(),
    )
    net.connect(listed, exc, "ge", sparse)
    net.connect(exc, inh, "ge", ns.OneToOne(10.5))
    net.connect(inh, exc, "gi", ns.AllToAllButSelf(17.0, delay_ms=0.5))
    net.connect(poisson, curr, "i_syn", ns.Dense(np.full((48, 16), 0.25, np.float32), delay_ms=1.0))

    rasters = {p.name: net.monitor_spikes(p) for p in (poisson, listed, exc, inh, curr)}
    rates = 10.0 + 5.0 * (np.arange(48) % 8)
    net.set_learning(True)
    ns.normalise_incoming(plastic.matrix, 12.0)
    poisson.set_rates(rates)
    net.run(200)
    poisson.set_all(0.0)
    net.run(50)
    net.set_learning(False)
    poisson.set_rates(rates)
    net.run(100)
    return rasters, plastic, net.synaptic_events()


def cpp_run(seed):
    program = require(SPIKE_REFERENCE, "the C++ reference program")
    out = subprocess.run([str(program), str(seed)], check=True, capture_output=True, text=True).stdout
    rasters, weights, events = {}, {}, None
    for line in out.splitlines():
        fields = line.split()
        if fields[0] == "raster":
            rasters.setdefault(fields[1], []).append((int(fields[2]), int(fields[3])))
        elif fields[0] == "weight":
            weights[(int(fields[1]), int(fields[2]))] = float(fields[3])
        elif fields[0] == "events":
            events = int(fields[1])
    return rasters, weights, events


@pytest.mark.parametrize("seed", [1, 7])
def test_same_spikes_and_weights_as_cpp(seed):
    cpp_rasters, cpp_weights, cpp_events = cpp_run(seed)
    rasters, plastic, events = python_run(seed)
    for name, monitor in rasters.items():
        steps, neurons = monitor.events()
        expected = np.array(cpp_rasters.get(name, []), dtype=np.int64).reshape(-1, 2)
        assert len(steps) == len(expected), name
        np.testing.assert_array_equal(steps, expected[:, 0], err_msg=name)
        np.testing.assert_array_equal(neurons, expected[:, 1], err_msg=name)
    # The network does something worth comparing: every spiking population fired, STDP moved weights.
    for name in ("poisson", "list", "exc", "inh", "curr"):
        assert len(rasters[name]) > 0, name
    dense = plastic.weights()
    assert dense.shape == (48, 32)
    learned = np.array([[cpp_weights[(s, t)] for t in range(32)] for s in range(48)], dtype=np.float32)
    np.testing.assert_array_equal(dense, learned)
    i, j = np.meshgrid(np.arange(48), np.arange(32), indexing="ij")
    initial = ((i * 31 + j * 17) % 101).astype(np.float32) * np.float32(0.0078125)
    assert not np.allclose(dense / dense.sum(axis=0), initial / initial.sum(axis=0))
    assert events == cpp_events


def test_other_seed_other_spikes():
    a, _, _ = python_run(1)
    b, _, _ = python_run(2)
    assert not np.array_equal(a["poisson"].events()[0], b["poisson"].events()[0])
