#!/usr/bin/env python3
"""Prints the Markdown tables of docs/results.md from one or more output folders of
`neuroshard vpr run` (results.json, stages.json, calibration.json, diagnostics.json).

    scripts/results_table.py OUT [OUT ...]
"""
import json
import os
import sys


def load(folder, name):
    path = os.path.join(folder, name)
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def main(folders):
    print("| method | queries | P@100R % | R@5 % | R@10 % | AUC % | R@100P % | ties |")
    print("|---|---|---|---|---|---|---|---|")
    for folder in folders:
        results = load(folder, "results.json")
        if not results:
            continue
        for r in results["results"]:
            rec = r["recall_at"]
            print(f"| {r['method']} | {r['queries']} | {100 * r['p_at_100r']:.1f} | {100 * rec['5']:.1f} | "
                  f"{100 * rec['10']:.1f} | {100 * r['pr_auc']:.1f} | {100 * r['recall_at_100p']:.1f} | {r['ties']} |")
    for folder in folders:
        stages = load(folder, "stages.json") or {}
        calibration = load(folder, "calibration.json") or {}
        print(f"\n{folder}: theta_h = {calibration.get('theta_h')} ({calibration.get('chosen_on', '')}); "
              "wall seconds: " + ", ".join(f"{k} {v:.0f}" for k, v in stages.items()))
        if calibration.get("curve"):
            print("theta_h curve (calibration): " +
                  ", ".join(f"{c['theta_h']}: {100 * c['p_at_100r']:.1f}" for c in calibration["curve"]))
        experts = calibration.get("experts", [])
        if experts:
            r1 = [e["own_places_r1_kept"] for e in experts]
            print(f"calibration experts, own-place R@1: mean {sum(r1) / len(r1):.3f}; block 0: {r1[0]:.2f}")
        diagnostics = load(folder, "diagnostics.json")
        if diagnostics:
            r1 = [e["own_places_r1_kept"] for e in diagnostics["experts"]]
            spikes = [e["mean_spikes_per_query"] for e in diagnostics["experts"]]
            print(f"test experts, own-place R@1: mean {sum(r1) / len(r1):.3f}; "
                  f"mean spikes per query and expert {sum(spikes) / len(spikes):.1f}")
            print("theta_h curve on the test block (analysis only): " +
                  ", ".join(f"{c['theta_h']}: {100 * c['p_at_100r']:.1f}"
                            for c in diagnostics["theta_h_curve_test_for_analysis_only"]))


if __name__ == "__main__":
    main(sys.argv[1:])
