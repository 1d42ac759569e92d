#!/usr/bin/python3
"""`neuroshard vpr run --vpr-bench DIR` on the corridor data turned into VPR-Bench's layout here:
ref/ and query/ of the same integer-named images, ground_truth_new.npy as VPR-Bench saves it (an
object array of rows [query index, list of correct references], within 2 places).

    vpr_bench_corridor.py errors PROGRAM CORRIDOR WORK   bad folders: named errors, nothing trained
    vpr_bench_corridor.py run PROGRAM CORRIDOR WORK      the whole run, its figures and its files

The run is the corridor protocol of configs/recommended/corridor.toml (calibration places 0..24,
test places 25..110, tolerance 2), so SAD must answer exactly 31 of the 86 test queries (the
accuracy tests' figure) and the recommended ensemble must fall in that protocol's band.
"""
import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import check_similarity  # noqa: E402

TOLERANCE = 2
ENSEMBLE_BAND = (0.276, 0.469)  # docs/results.md, "Accuracy under test": corridor, recommended


def vpr_bench_truth(places, tolerance=TOLERANCE):
    truth = np.empty((places, 2), dtype=object)
    for query in range(places):
        truth[query, 0] = query
        truth[query, 1] = list(range(max(0, query - tolerance), min(places, query + tolerance + 1)))
    return truth


def make_folder(corridor, folder, truth=True):
    """The corridor images linked into folder/ref and folder/query; returns the number of places."""
    for part in ("ref", "query"):
        (folder / part).mkdir(parents=True, exist_ok=True)
        for image in sorted((corridor / part).glob("*.jpg")):
            link = folder / part / image.name
            if not link.exists():
                link.symlink_to(image.resolve())
    places = len(list((folder / "ref").glob("*.jpg")))
    (folder / "ReadMe.txt").write_text("corridor, as VPR-Bench lays it out\n")
    if truth:
        np.save(folder / "ground_truth_new.npy", vpr_bench_truth(places), allow_pickle=True)
    return places


def run(program, folder, out, check=True):
    command = [program, "vpr", "run", "--vpr-bench", str(folder), "--out", str(out), "--threads", "2", "--no-progress"]
    done = subprocess.run(command, capture_output=True, text=True)
    if check and done.returncode != 0:
        raise SystemExit(f"{' '.join(command)} failed ({done.returncode}):\n{done.stderr}")
    return done


def errors(program, corridor, work):
    failures = []
    places = make_folder(corridor, work / "corridor", truth=False)
    cases = {
        "missing": (None, "ground_truth_new.npy is missing"),
        "not-npy": (b"0,1,2\n", "is not a .npy file"),
        "rows": (vpr_bench_truth(places - 1), f"shape ({places - 1}, 2), expected ({places}, 2)"),
        "place": (np.array([[q, [q, places]] for q in range(places)], dtype=object), f"lists place {places}"),
        "float": (np.zeros((places, places), dtype=np.float32), "dtype '<f4'"),
    }
    for name, (content, expected) in cases.items():
        folder = work / name
        make_folder(corridor, folder, truth=False)
        truth_file = folder / "ground_truth_new.npy"
        if truth_file.exists():
            truth_file.unlink()
        if isinstance(content, bytes):
            truth_file.write_bytes(content)
        elif content is not None:
            np.save(truth_file, content, allow_pickle=True)
        out = work / f"out-{name}"
        done = run(program, folder, out, check=False)
        message = done.stderr.strip().splitlines()[-1] if done.stderr.strip() else ""
        if done.returncode != 1 or expected not in message or str(folder) not in message:
            failures.append(f"{name}: status {done.returncode}, last line {message!r}; expected status 1 naming "
                            f"{folder} and saying {expected!r}")
        if out.exists():
            failures.append(f"{name}: {out} was written although the folder was refused")
    return failures


def whole_run(program, corridor, work):
    folder = work / "corridor"
    places = make_folder(corridor, folder)
    out = work / "out"
    shutil.rmtree(out, ignore_errors=True)  # from scratch: every stage runs
    run(program, folder, out)
    failures = []
    results = json.loads((out / "results.json").read_text())["results"]
    calibration = json.loads((out / "calibration.json").read_text())
    if "calibration places 0..24" not in calibration["chosen_on"]:
        failures.append(f"calibration block: {calibration['chosen_on']!r}, expected places 0..24")
    test_queries = places - 25
    for entry in results:
        if entry["queries"] != test_queries or entry["places"] != test_queries:
            failures.append(f"{entry['method']}: {entry['queries']} queries x {entry['places']} places, "
                            f"expected {test_queries} x {test_queries}")
        if "ground_truth_new.npy" not in entry["ground_truth"]:
            failures.append(f"{entry['method']}: ground truth {entry['ground_truth']!r}, expected the folder's file")
    sad = [e for e in results if e["method"] == "sad"]
    if not sad or round(sad[0]["p_at_100r"] * test_queries) != 31:
        failures.append(f"SAD: {sad[0]['p_at_100r'] * test_queries if sad else 'no entry'} of {test_queries}, "
                        "expected exactly 31 (the corridor protocol's)")
    ensemble = [e for e in results
                if e["kind"] == "ensemble" and e["regularised"] and e["sequence_length"] == 1 and e["recommended"]]
    if not ensemble or not ENSEMBLE_BAND[0] <= ensemble[0]["p_at_100r"] <= ENSEMBLE_BAND[1]:
        failures.append(f"recommended ensemble: P@100R {ensemble[0]['p_at_100r'] if ensemble else 'no entry'}, "
                        f"expected within {ENSEMBLE_BAND}")
    entries, problems = check_similarity.check_folder(out)
    failures += problems
    for e in sad + ensemble:
        print(f"{e['method']}: P@100R {100 * e['p_at_100r']:.1f} %, R@5 {100 * e['recall_at']['5']:.1f} %, "
              f"R@10 {100 * e['recall_at']['10']:.1f} %")
    print(f"{entries} entries checked against their .npy files")
    return failures


def main(arguments):
    if len(arguments) != 4 or arguments[0] not in ("errors", "run"):
        print(__doc__)
        return 2
    mode, program, corridor, work = arguments[0], arguments[1], Path(arguments[2]), Path(arguments[3])
    work.mkdir(parents=True, exist_ok=True)
    failures = (errors if mode == "errors" else whole_run)(program, corridor, work)
    for failure in failures:
        print(failure)
    print(f"{mode}: {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
