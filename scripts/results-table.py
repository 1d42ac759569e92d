#!/usr/bin/env python3
"""The across-protocols table of docs/results.md from the results.json files of vpr runs.

    scripts/results-table.py PROTOCOL=FAITHFUL_RUN,RECOMMENDED_RUN [...]

Each run folder holds a results.json. For each protocol it prints one Markdown row: single-query
P@100R (%) of SAD, SAD on the gained input, the faithful and the recommended regularised ensemble,
the recommended ensemble over the stronger SAD, the same four with sequence matching L = 10, and
each run's wall time (the sum of its stage times)."""
import json
import sys


def entries(run):
    return json.load(open(f"{run}/results.json"))["results"]


def pick(results, kind, sequence, gained=None, regularised=None):
    for e in results:
        name = e["method"]
        if e["kind"] != kind or e["sequence_length"] != sequence or "[tolerance" in name or "[reference" in name:
            continue
        if gained is not None and (e["input"] != "plain") != gained:
            continue
        if regularised is not None and e["regularised"] != regularised:
            continue
        return e
    return None


def percent(e):
    return "-" if e is None else f"{100 * e['p_at_100r']:.1f}"


def wall(results):
    seconds = results[0]["stage_seconds"]
    return f"{sum(seconds.values()) / 60:.1f} min"


print("| protocol | queries | SAD | SAD, gained input | faithful | recommended | recommended / stronger SAD "
      "| SAD + L=10 | SAD, gained + L=10 | faithful + L=10 | recommended + L=10 | wall time faithful / recommended |")
print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|")
for argument in sys.argv[1:]:
    protocol, runs = argument.split("=", 1)
    faithful_run, recommended_run = runs.split(",")
    faithful, recommended = entries(faithful_run), entries(recommended_run)
    cells = []
    for sequence in (1, 10):
        sad = pick(recommended, "sad", sequence, gained=False)
        gained = pick(recommended, "sad", sequence, gained=True)
        ours = pick(recommended, "ensemble", sequence, regularised=True)
        cells += [percent(sad), percent(gained), percent(pick(faithful, "ensemble", sequence, regularised=True)),
                  percent(ours)]
        if sequence == 1:
            stronger = max(sad["p_at_100r"], gained["p_at_100r"] if gained else 0)
            cells.append(f"{ours['p_at_100r'] / stronger:.2f}" if stronger > 0 else "-")
    print(f"| {protocol} | {recommended[0]['queries']} | " + " | ".join(cells) +
          f" | {wall(faithful)} / {wall(recommended)} |")
