#!/usr/bin/python3
"""Checks neuroshard's NIR files and runs with NIR's own code (the peer folder's check_nir.py and
simulate_nir.py, run with Debian's python3, numpy and h5py).

    nir_peer_check.py PEERS compare PROGRAM GRAPH INPUT WORK [simulate_nir options]
        `neuroshard nir run` and simulate_nir.py on the same graph and input: same Output counts and
        spike steps, same spike steps of every spiking node.
    nir_peer_check.py PEERS compare-run GRAPH INPUT RUN [simulate_nir options]
        the same with a run neuroshard has written already (RUN, a `nir run` output JSON).
    nir_peer_check.py PEERS export-check PROGRAM GRAPH WORK
        `neuroshard nir export --spec GRAPH` writes a file that check_nir.py accepts.
Exit status 0 when the check passes, 1 otherwise (with what differs on stderr).
"""
import json
import os
import subprocess
import sys

PYTHON = "/usr/bin/python3"


def simulate(peers, graph, input_file, options):
    out = subprocess.run([PYTHON, os.path.join(peers, "simulate_nir.py"), graph, input_file, *options],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def differences(ours, reference):
    found = []
    for name, output in reference["outputs"].items():
        mine = ours["outputs"].get(name)
        if mine is None:
            found.append(f"output {name}: missing")
        elif mine["counts"] != output["counts"] or mine["spike_steps"] != output["spike_steps"]:
            found.append(f"output {name}: counts {mine['counts']} != simulate_nir's {output['counts']}")
    for name, node in reference["nodes"].items():
        mine = ours["nodes"].get(name)
        if mine is None or mine["spike_steps"] != node["spike_steps"]:
            found.append(f"node {name}: spike steps differ from simulate_nir's")
    return found


def report(graph, ours, reference):
    found = differences(ours, reference)
    for line in found:
        print(f"{graph}: {line}", file=sys.stderr)
    counts = {n: sum(o["counts"]) for n, o in reference["outputs"].items()}
    print(f"{os.path.basename(graph)}: {'same' if not found else 'DIFFERENT'} spikes; output spike totals {counts}")
    return 1 if found else 0


def main():
    if len(sys.argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    peers, command, args = sys.argv[1], sys.argv[2], sys.argv[3:]
    if command == "compare":
        program, graph, input_file, work, *options = args
        os.makedirs(work, exist_ok=True)
        ours_file = os.path.join(work, os.path.basename(graph) + ".run.json")
        subprocess.run([program, "nir", "run", graph, "--input", input_file, "--out", ours_file], check=True,
                       stdout=subprocess.DEVNULL)
        with open(ours_file) as f:
            ours = json.load(f)
        return report(graph, ours, simulate(peers, graph, input_file, options))
    if command == "compare-run":
        graph, input_file, run, *options = args
        with open(run) as f:
            ours = json.load(f)
        return report(graph, ours, simulate(peers, graph, input_file, options))
    if command == "export-check":
        program, graph, work = args
        os.makedirs(work, exist_ok=True)
        written = os.path.join(work, "exported-" + os.path.basename(graph))
        subprocess.run([program, "nir", "export", "--spec", graph, "--out", written], check=True,
                       stdout=subprocess.DEVNULL)
        return subprocess.run([PYTHON, os.path.join(peers, "check_nir.py"), written],
                              stdout=subprocess.DEVNULL).returncode
    print(f"unknown command {command}", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())
