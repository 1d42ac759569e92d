"""One reference expert (784 Poisson inputs -> 400 excitatory <-> 400 inhibitory) shown one real
Nordland image for 350 ms + 150 ms rest with STDP on: examples/reference_expert.cpp from Python.
For the same image it prints the same spike counts as the C++ program.

Usage: reference_expert.py [IMAGE.png]   (run with Debian's python3, PYTHONPATH=build/release/python)
"""
import ctypes
import pathlib
import sys

import cv2
import numpy as np

import neuroshard as ns

DEFAULT_IMAGE = "../shared/data/nordland/summer/images-05000.png"


def eigen_random(rows, cols):
    """The C++ example's Eigen::MatrixXf::Random(rows, cols): the C library's rand() (seed 1, as no
    srand() was called), each draw r mapped to -1 + 2 r / RAND_MAX in float, drawn column by column."""
    libc = ctypes.CDLL(None)
    libc.srand(1)
    draws = np.fromiter((libc.rand() for _ in range(rows * cols)), dtype=np.int64, count=rows * cols)
    unit = draws.astype(np.float32) * np.float32(2.0**-30)  # 2 r / 2^31 (float(RAND_MAX) is 2^31), exact
    return (np.float32(-1) + unit).reshape(cols, rows).T


def image_rates(image_file):
    """The example's input: the image in grey, resized to 28 x 28, rate = pixel / 4 Hz."""
    image = cv2.imread(str(image_file), cv2.IMREAD_GRAYSCALE)
    if image is None:
        sys.exit(f"cannot read the image {image_file}")
    image = cv2.resize(image, (28, 28), interpolation=cv2.INTER_LINEAR)
    return image.ravel().astype(np.float32) / np.float32(4)


def reference_expert():
    """The expert of the C++ example: (partition, input, plastic projection, excitatory counts)."""
    expert = ns.Partition(dt_ms=0.1, seed=1)
    source = expert.add_population(ns.PoissonSource, "input", 784)
    exc = expert.add_population(ns.LifCondAdaptive, "exc", 400)
    inh = expert.add_population(ns.LifCond, "inh", 400)
    draws = eigen_random(784, 400 * 2)  # the weights' draws, then the delays'
    w = np.float32(0.3) * (draws[:, :400] * np.float32(0.5) + np.float32(0.51))
    delays = np.float32(5) * (draws[:, 400:] + np.float32(1))  # [0, 10) ms
    plastic = expert.connect(source, exc, "ge", ns.Dense(w, delays), ns.TraceStdp())
    expert.connect(exc, inh, "ge", ns.OneToOne(10.4))
    expert.connect(inh, exc, "gi", ns.AllToAllButSelf(17.0))
    counts = expert.monitor_spike_counts(exc)
    return expert, source, plastic, counts


def main(image_file):
    rates = image_rates(image_file)
    expert, source, plastic, counts = reference_expert()
    expert.set_learning(True)
    ns.normalise_incoming(plastic.matrix, 78.0)
    source.set_rates(rates)
    expert.run(350)
    source.set_all(0.0)
    expert.run(150)
    print(f"excitatory spikes: {counts.total()}, synaptic events: {expert.synaptic_events()}")
    for i in np.flatnonzero(counts.counts):
        print(f"neuron {i}: {counts.counts[i]}")


if __name__ == "__main__":
    main(pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else DEFAULT_IMAGE))
