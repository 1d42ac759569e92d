"""Unsupervised STDP training in the style of Diehl & Cook (2015), driven from Python: the loop
over images here, the simulation in neuroshard's C++ engine.

A network of Poisson inputs (one per pixel of a 28 x 28 image), adaptive-threshold excitatory
neurons with plastic input synapses and inhibitory neurons that inhibit every other excitatory
neuron learns the summer images of a stretch of Nordland places (a few hundred presentations).
Each excitatory neuron is then assigned the place it fired most for, and the winter images of the
same places are recognised by which place's neurons fire most. Prints the accuracy on both
traverses and the simulation speed.

Usage (Debian's python3, PYTHONPATH=build/release/python):
  train_diehl_cook.py [--data ../shared/data/nordland] [--places 50] [--epochs 4] [--neurons 100]
"""
import argparse
import pathlib
import time

import numpy as np

import neuroshard as ns
from neuroshard import ensemble

ROOT = pathlib.Path(__file__).resolve().parents[2]


def load_traverse(folder, names):
    """The places' images as the pipeline sees them: 28 x 28, grey, patch-normalised."""
    return np.stack([ensemble.preprocess_image(folder / name) for name in names])


def build_network(inputs, neurons, seed):
    net = ns.Partition(dt_ms=0.1, seed=seed)
    source = net.add_population(ns.PoissonSource, "input", inputs)
    exc = net.add_population(ns.LifCondAdaptive, "exc", neurons)
    inh = net.add_population(ns.LifCond, "inh", neurons)
    rng = np.random.default_rng(seed)
    weights = (0.3 * (rng.random((inputs, neurons)) + 0.01)).astype(np.float32)
    delays = (10.0 * rng.random((inputs, neurons))).astype(np.float32)  # [0, 10) ms
    plastic = net.connect(source, exc, "ge", ns.Dense(weights, delays), ns.TraceStdp())
    net.connect(exc, inh, "ge", ns.OneToOne(10.4))
    net.connect(inh, exc, "gi", ns.AllToAllButSelf(17.0))
    return net, source, exc, plastic, net.monitor_spike_counts(exc)


def present(net, source, counts, image, stimulus_ms=350, rest_ms=150):
    """One presentation: the image's rates for stimulus_ms, then silence; the spike counts."""
    counts.restart()
    source.set_rates(image.ravel().astype(np.float32) / np.float32(4))  # pixel / 4 Hz
    net.run(stimulus_ms)
    source.set_all(0.0)
    net.run(rest_ms)
    return counts.counts.copy()


def accuracy(net, source, counts, images, assignment):
    """Fraction of images whose place is the one whose assigned neurons fire most on average."""
    places = len(images)
    correct = 0
    for place, image in enumerate(images):
        fired = present(net, source, counts, image)
        scores = np.array([fired[assignment == p].mean() if (assignment == p).any() else 0.0 for p in range(places)])
        correct += int(fired.any() and np.argmax(scores) == place)
    return correct / places


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=pathlib.Path, default=ROOT.parent / "shared" / "data" / "nordland")
    parser.add_argument("--places", type=int, default=50, help="consecutive places, from the first")
    parser.add_argument("--every", type=int, default=10, help="take every n-th frame, so places are distinct")
    parser.add_argument("--epochs", type=int, default=4)
    parser.add_argument("--neurons", type=int, default=100)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()

    names = [p.name for p in sorted((args.data / "summer").glob("*.png"))][:: args.every][: args.places]
    summer, winter = load_traverse(args.data / "summer", names), load_traverse(args.data / "winter", names)
    net, source, exc, plastic, counts = build_network(summer[0].size, args.neurons, args.seed)

    net.set_learning(True)
    last_epoch = np.zeros((len(names), args.neurons))
    start = time.perf_counter()
    for epoch in range(args.epochs):
        for place, image in enumerate(summer):
            ns.normalise_incoming(plastic.matrix, 78.0)  # each neuron's inputs sum to 78, as the reference
            fired = present(net, source, counts, image)
            if epoch == args.epochs - 1:
                last_epoch[place] = fired
        print(f"epoch {epoch + 1}: {int(counts.total())} spikes on the last image, "
              f"theta {exc.theta.mean():.2f} mV on average")
    seconds = time.perf_counter() - start
    presentations = args.epochs * len(names)

    # Each neuron belongs to the place it fired most for in the last epoch (silent ones to none).
    assignment = np.where(last_epoch.sum(axis=0) > 0, np.argmax(last_epoch, axis=0), -1)
    net.set_learning(False)
    print(f"{presentations} training presentations in {seconds:.1f} s ({1e3 * seconds / presentations:.1f} ms each); "
          f"{(assignment >= 0).sum()} of {args.neurons} neurons assigned to {len(set(assignment) - {-1})} places")
    print(f"summer (the training images): {100 * accuracy(net, source, counts, summer, assignment):.1f} % recognised")
    print(f"winter (the same places): {100 * accuracy(net, source, counts, winter, assignment):.1f} % recognised "
          f"(chance {100 / len(names):.1f} %)")


if __name__ == "__main__":
    main()
