"""Training presentations of the reference expert driven from Python against the same from C++,
side by side in one run: the loop over images in Python, the simulation in C++.

Both sides build examples/reference_expert.cpp's network (same weights, delays and seed) and show
it the same Nordland images as training presentations (normalise the input weights, 350 ms of
image, 150 ms of rest, STDP on); every presentation is timed on its own, excluding the network's
construction. The two alternate round by round, so that a change of the machine's load falls on
both, and their spike counts must agree presentation by presentation (the same work was done).

Usage (Debian's python3, PYTHONPATH=build/release/python):
  presentation_speed.py [--images N] [--first K] [--rounds R]
                        [--program build/release/python/bench/python_presentation_speed]
"""
import argparse
import pathlib
import statistics
import subprocess
import sys
import time

import neuroshard as ns

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "examples" / "python"))
from reference_expert import image_rates, reference_expert  # noqa: E402


def python_round(files):
    rates = [image_rates(f) for f in files]
    expert, source, plastic, counts = reference_expert()
    expert.set_learning(True)
    seconds, spikes = [], []
    for r in rates:
        start = time.perf_counter()
        counts.restart()
        ns.normalise_incoming(plastic.matrix, 78.0)
        source.set_rates(r)
        expert.run(350)
        source.set_all(0.0)
        expert.run(150)
        total = counts.total()
        seconds.append(time.perf_counter() - start)
        spikes.append(total)
    return seconds, spikes


def cpp_round(program, files):
    out = subprocess.run([str(program), *map(str, files)], check=True, capture_output=True, text=True).stdout
    seconds, spikes = [], []
    for line in out.splitlines():
        _, s, n = line.split()
        seconds.append(float(s))
        spikes.append(int(n))
    return seconds, spikes


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--images", type=int, default=20)
    parser.add_argument("--first", type=int, default=500,
                        help="the first image (the traverse starts with black frames)")
    parser.add_argument("--rounds", type=int, default=6)
    parser.add_argument("--data", type=pathlib.Path, default=ROOT.parent / "shared" / "data" / "nordland" / "summer")
    parser.add_argument("--program", type=pathlib.Path,
                        default=ROOT / "build" / "release" / "python" / "bench" / "python_presentation_speed")
    args = parser.parse_args()
    files = sorted(args.data.glob("*.png"))[args.first : args.first + args.images]
    if len(files) < args.images:
        sys.exit(f"{args.data} holds {len(files)} images, fewer than --images {args.images}")

    totals = {"C++": [], "Python": []}
    per_presentation = {"C++": [], "Python": []}
    for r in range(args.rounds):
        order = [("C++", lambda: cpp_round(args.program, files)), ("Python", lambda: python_round(files))]
        if r % 2:
            order.reverse()
        spikes = {}
        for name, run in order:
            seconds, spikes[name] = run()
            totals[name].append(sum(seconds))
            per_presentation[name].extend(seconds)
        if spikes["C++"] != spikes["Python"]:
            sys.exit(f"round {r}: the spike counts differ, C++ {spikes['C++']} and Python {spikes['Python']}")
        print(f"round {r}: C++ {totals['C++'][-1]:.3f} s, Python {totals['Python'][-1]:.3f} s "
              f"for {len(files)} presentations ({sum(spikes['C++'])} excitatory spikes on both)")
    ratios = [p / c for p, c in zip(totals["Python"], totals["C++"])]
    for name in ("C++", "Python"):
        print(f"{name}: median presentation {1e3 * statistics.median(per_presentation[name]):.1f} ms, "
              f"fastest round {min(totals[name]):.3f} s")
    print(f"Python / C++: median round ratio {statistics.median(ratios):.3f}, "
          f"fastest rounds {min(totals['Python']) / min(totals['C++']):.3f}, "
          f"all rounds {sum(totals['Python']) / sum(totals['C++']):.3f}")


if __name__ == "__main__":
    main()
