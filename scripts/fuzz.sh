#!/usr/bin/env bash
# Builds the libFuzzer targets in fuzz/ with clang (build-fuzz/) and runs each for a bounded time on a
# copy of its seed corpus: fuzz_scene and fuzz_plan on fuzz/corpus/scene/, fuzz_path on
# fuzz/corpus/path/, fuzz_cli on fuzz/corpus/cli/ (one argument a line).  Exits non-zero on a finding
# (crash, sanitizer report, an exception the target does not accept, timeout, out of memory); the
# reproducer is written to build-fuzz/findings/ and can be replayed with build-fuzz/<target> <file>.
#   FUZZ_TIME=15 (seconds per target: four targets, one minute in all)
#   FUZZ_SEED=1 (0: random; CI keeps 1 so a run can be replayed)
#   CXX=clang++-14  FUZZ_JOBS=2 (build jobs)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

fuzz_time=${FUZZ_TIME:-15}
cxx=${CXX:-}
if [[ -z "$cxx" || "$cxx" != *clang* ]]; then
  if command -v clang++-14 >/dev/null 2>&1; then cxx=clang++-14; else cxx=clang++; fi
fi
build=build-fuzz

cmake -S fuzz -B "$build" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j "${FUZZ_JOBS:-2}"

mkdir -p "$build/findings"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:halt_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
status=0
root=$PWD  # absolute paths: fuzz_cli works in a temporary folder of its own
for target in fuzz_scene fuzz_plan fuzz_path fuzz_cli; do
  case "$target" in
    fuzz_path) seeds=path dict=scene.dict ;;
    fuzz_cli) seeds=cli dict=cli.dict ;;
    *) seeds=scene dict=scene.dict ;;
  esac
  work="$root/$build/corpus-$target"  # new inputs go here; the checked-in seeds stay as they are
  mkdir -p "$work"
  echo "fuzz: $target for ${fuzz_time}s"
  if ! "$root/$build/$target" "$work" "$root/fuzz/corpus/$seeds" \
      -max_total_time="$fuzz_time" -seed="${FUZZ_SEED:-1}" -rss_limit_mb=2048 -max_len=4096 -timeout=20 \
      -dict="$root/fuzz/$dict" -print_final_stats=1 -artifact_prefix="$root/$build/findings/$target-" \
      >"$build/$target.log" 2>&1; then
    echo "fuzz: FINDING in $target (log: $build/$target.log, reproducer in $build/findings/):" >&2
    tail -n 60 "$build/$target.log" >&2
    status=1
  else
    grep -E '^(stat::number_of_executed_units|stat::peak_rss_mb)|^Done' "$build/$target.log" || true
  fi
done
exit "$status"
