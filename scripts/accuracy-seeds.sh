#!/usr/bin/env bash
# The figures behind the accuracy bands of test/tools/accuracy_bands.cpp: the faithful and the
# recommended method on corridor, nordland-mini and nordland-3season, each run from scratch with
# seeds 0, 1 and 2. Prints one line per run: protocol, configuration, seed, SAD and the regularised
# ensemble's single-query P@100R (%).
#
#   scripts/accuracy-seeds.sh [OUT]   (default OUT: /tmp/neuroshard-accuracy-seeds; the program is
#                                      build/release/tools/neuroshard, the shared data ../shared/data)
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${1:-/tmp/neuroshard-accuracy-seeds}
program=${NEUROSHARD_PROGRAM:-${repo}/build/release/tools/neuroshard}
shared=${NEUROSHARD_SHARED_DATA:-$(dirname "${repo}")/shared/data}
mkdir -p "${out}"
for config in configs/corridor.toml configs/recommended/corridor.toml configs/default.toml \
              configs/recommended/nordland-mini.toml configs/nordland-3season.toml \
              configs/recommended/nordland-3season.toml; do
  for seed in 0 1 2; do
    name=$(echo "${config}" | tr '/' '-' | sed 's/\.toml$//')-seed-${seed}
    copy=$(dirname "${repo}/${config}")/.seed-${seed}-$(basename "${config}")
    sed "s/^seed = .*/seed = ${seed}/" "${repo}/${config}" > "${copy}"
    data=()
    [[ ${config} == *default.toml || ${config} == *nordland-mini.toml ]] || data=(--data-root "${shared}")
    # A finished run is kept (run the script again to complete an interrupted one).
    [[ -f ${out}/${name}/results.json ]] ||
      "${program}" vpr run --config "${copy}" --out "${out}/${name}" --threads 2 --no-progress "${data[@]}" > "${out}/${name}.log" 2>&1
    rm -f "${copy}"
    python3 - "${out}/${name}/results.json" "${config}" "${seed}" <<'PY'
import json, sys
results = json.load(open(sys.argv[1]))["results"]
def p(kind, regularised):
    for e in results:
        name = e["method"]
        if (e["kind"] == kind and e["regularised"] == regularised and e["sequence_length"] == 1
                and (kind != "sad" or e["input"] == "plain") and "[tolerance" not in name and "[reference" not in name):
            return 100 * e["p_at_100r"]
print(results[0]["protocol"], sys.argv[2], "seed", sys.argv[3], "SAD %.1f" % p("sad", False), "ensemble %.1f" % p("ensemble", True))
PY
  done
done
