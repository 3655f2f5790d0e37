#!/usr/bin/env bash
# Runs each reader's libFuzzer target (fuzz/fuzz_targets.h) for MINUTES minutes, with
# AddressSanitizer and UndefinedBehaviorSanitizer, on its corpus in fuzz/corpus/NAME.
#
#   tools/fuzz.sh MINUTES [TARGET...]     (targets: every one when none is named)
#
# New inputs that reach new code go to build-fuzz/corpus/NAME (the committed corpus is read,
# not written); a crash is written to build-fuzz/findings/NAME/ and stops that target. Add
# what a fix was for to fuzz/corpus/NAME/ (named bad_* if it must be refused), so that the
# corpus test replays it in every build. The summary (executions, coverage, findings per
# target) is build-fuzz/fuzz_summary.md.
set -euo pipefail
cd "$(dirname "$0")/.."
minutes=${1:?usage: tools/fuzz.sh MINUTES [TARGET...]}
shift
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=(semantic_map point_map frame_labels scenario bounds dataset detector_model)
fi

cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DSEMROAD_FUZZ=ON -DSEMROAD_BUILD_TESTS=OFF \
  -DSEMROAD_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build build-fuzz --target $(printf 'fuzz_%s ' "${targets[@]}")

summary=build-fuzz/fuzz_summary.md
{
  echo "| target | minutes | executions | coverage (edges) | corpus | findings |"
  echo "|---|---|---|---|---|---|"
} > "$summary.tmp"
for t in "${targets[@]}"; do
  mkdir -p "build-fuzz/corpus/$t" "build-fuzz/findings/$t"
  log="build-fuzz/fuzz_$t.log"
  echo "== fuzz_$t for $minutes min"
  # Exit status 1 is a finding; it is reported below, not fatal to the other targets.
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    "build-fuzz/bin/fuzz_$t" "build-fuzz/corpus/$t" "fuzz/corpus/$t" \
    -max_total_time=$((minutes * 60)) -print_final_stats=1 -max_len=131072 -timeout=20 \
    -artifact_prefix="build-fuzz/findings/$t/" > "$log" 2>&1 || true
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*' || echo "?")
  corpus=$(ls "build-fuzz/corpus/$t" | wc -l)
  findings=$(ls "build-fuzz/findings/$t" | wc -l)
  echo "| $t | $minutes | $runs | $cov | $corpus | $findings |" >> "$summary.tmp"
  echo "   $runs executions, coverage $cov, $findings findings (log: $log)"
done
mv "$summary.tmp" "$summary"
cat "$summary"
