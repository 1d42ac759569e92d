#!/usr/bin/python3
"""Recomputes every results.json entry's P@100R, R@1, R@5, R@10 and ties from its similarity and
ground-truth .npy files, as a place-recognition tool reads them (numpy only), and compares them
with the entry's own figures (docs/results.md, "How the figures are made").

    check_similarity.py OUT [OUT ...]   the folders of finished evaluations (results.json,
                                        results_fixed.json)
    check_similarity.py --self-test     the rules on a small hand-made example

S[p, q] is the score of reference place p for query q, higher = more similar; G[p, q] is true when
p is a correct place of q. Places rank by score, high to low, equal scores by the lower place index
(a stable sort). A query whose scores are all -inf is silent: a miss for every figure, never a tie.
A query with no correct place is a miss. P@100R: the fraction of queries whose best-ranked place
(np.argmax: the first of equal maxima) is correct. R@N: the fraction with a correct place among the
N best-ranked. Ties: answered queries whose best score is shared by another place.
"""
import json
import sys
from pathlib import Path

import numpy as np


def figures(S, G):
    places, queries = S.shape
    silent = np.all(np.isneginf(S), axis=0)
    columns = np.arange(queries)
    best = np.argmax(S, axis=0)
    p_at_100r = np.count_nonzero(G[best, columns] & ~silent)
    order = np.argsort(-S, axis=0, kind="stable")
    ranked_truth = np.take_along_axis(G, order, axis=0)
    never = np.iinfo(np.int64).max  # the rank of a correct place that is not there
    first_correct = np.where(ranked_truth.any(axis=0), ranked_truth.argmax(axis=0), never)
    first_correct[silent] = never
    recall = {n: np.count_nonzero(first_correct < n) for n in (1, 5, 10)}
    ties = 0
    if places > 1:
        ranked_scores = np.take_along_axis(S, order[:2], axis=0)
        ties = np.count_nonzero((ranked_scores[0] == ranked_scores[1]) & ~silent)
    return {"p_at_100r": p_at_100r, "recall": recall, "ties": ties, "silent": int(np.count_nonzero(silent))}


def check_entry(folder, entry):
    """Problems found with one entry (an empty list when its files give its figures)."""
    name = f"{entry['protocol']} / {entry['method']}"
    if "similarity_file" not in entry:
        return [f"{name}: names no similarity_file"]
    S = np.load(folder / entry["similarity_file"])
    G = np.load(folder / entry["ground_truth_file"])
    queries, places = entry["queries"], entry["places"]
    problems = []
    if S.dtype != np.float32 or S.shape != (places, queries):
        problems.append(f"{name}: similarity is {S.dtype} {S.shape}, expected float32 ({places}, {queries})")
    if G.dtype != np.bool_ or G.shape != (places, queries):
        problems.append(f"{name}: ground truth is {G.dtype} {G.shape}, expected bool ({places}, {queries})")
    if problems:
        return problems
    got = figures(S, G)
    expected = {"P@100R": round(entry["p_at_100r"] * queries), "ties": entry["ties"], "silent": entry["silent_queries"]}
    computed = {"P@100R": got["p_at_100r"], "ties": got["ties"], "silent": got["silent"]}
    for n in (1, 5, 10):
        expected[f"R@{n}"] = round(entry["recall_at"][str(n)] * queries)
        computed[f"R@{n}"] = got["recall"][n]
    for key in expected:
        if expected[key] != computed[key]:
            problems.append(f"{name}: {key} from the files is {computed[key]} of {queries}, results say {expected[key]}")
    if not entry["similarity_reproduces"]:
        problems.append(f"{name}: results say its float32 scores do not reproduce its answers")
    return problems


def check_folder(folder):
    entries, problems = 0, []
    for results in ("results.json", "results_fixed.json"):
        if not (folder / results).exists():
            continue
        for entry in json.loads((folder / results).read_text())["results"]:
            entries += 1
            problems += check_entry(folder, entry)
    if entries == 0:
        problems.append(f"{folder}: no results.json with entries")
    return entries, problems


def self_test():
    inf = np.inf
    # 4 places x 5 queries. Query 0: best place 1 (correct). Query 1: places 0 and 2 tie at the top,
    # the tie goes to place 0, which is wrong; place 2 (correct) is second. Query 2: silent although
    # place 0 is correct. Query 3: no correct place. Query 4: correct place ranked fourth.
    S = np.array([[0.1, 0.9, -inf, 0.5, 0.4],
                  [0.8, 0.2, -inf, 0.1, 0.3],
                  [0.3, 0.9, -inf, 0.2, 0.2],
                  [0.0, 0.1, -inf, 0.0, 0.1]], dtype=np.float32)
    G = np.zeros_like(S, dtype=bool)
    G[1, 0] = G[2, 1] = G[0, 2] = G[3, 4] = True
    got = figures(S, G)
    expected = {"p_at_100r": 1, "recall": {1: 1, 5: 3, 10: 3}, "ties": 1, "silent": 1}
    if got != expected:
        print(f"self-test: figures {got}, expected {expected}")
        return 1
    print("self-test: figures of the hand-made example as expected")
    return 0


def main(arguments):
    if arguments == ["--self-test"]:
        return self_test()
    if not arguments:
        print(__doc__)
        return 2
    failed = 0
    for argument in arguments:
        entries, problems = check_folder(Path(argument))
        for problem in problems:
            print(problem)
        print(f"{argument}: {entries} entries, {len(problems)} problems")
        failed += len(problems)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
