#!/usr/bin/env bash
# Builds the fuzz targets (clang, libFuzzer, AddressSanitizer, UndefinedBehaviorSanitizer) and
# runs each one on its corpus for a bounded time; fails on the first crash, leak, sanitizer report
# or unexpected exception. The corpus in test/fuzz/corpus/<target>/ is read, not changed: inputs
# found during the run go to a scratch folder (pass --merge to add the interesting ones to the
# corpus).
#
# Usage: test/fuzz/run.sh [--merge] [seconds per target, default 30]
# Environment:
#   NEUROSHARD_FUZZ_BUILD  build folder (default: build-fuzz in the repository)
#   NEUROSHARD_JOBS        parallel build jobs (default: the number of cores)
#   CXX                    the clang++ to use (default: clang++)
# Needs clang and its libFuzzer run-time (Debian: clang, libclang-rt-14-dev).
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
merge=0
if [[ ${1:-} == --merge ]]; then
  merge=1
  shift
fi
seconds=${1:-30}
build=${NEUROSHARD_FUZZ_BUILD:-${repo}/build-fuzz}
jobs=${NEUROSHARD_JOBS:-$(nproc)}

cmake -S "${repo}/test/fuzz" -B "${build}" -G Ninja -DCMAKE_CXX_COMPILER="${CXX:-clang++}" > /dev/null
cmake --build "${build}" -j "${jobs}"

mkdir -p "${build}/artifacts"
for target in fuzz_model_file fuzz_protocol_config fuzz_image_list; do
  corpus=${repo}/test/fuzz/corpus/${target}
  scratch=${build}/found/${target}
  mkdir -p "${scratch}"
  echo "== ${target}: ${seconds} s"
  "${build}/${target}" -max_total_time="${seconds}" -max_len=65536 -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix="${build}/artifacts/${target}-" -print_final_stats=1 "${scratch}" "${corpus}"
  if [[ ${merge} -eq 1 ]]; then
    "${build}/${target}" -merge=1 "${corpus}" "${scratch}"
  fi
done
echo "== fuzzing: no failure"
