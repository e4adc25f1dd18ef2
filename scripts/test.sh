#!/usr/bin/env bash
# Sets up, builds and runs the whole test suite, as CI does (.ci/run), in three passes:
#   release   build/: Release, warnings as errors, every optional component required
#             (HALFCAR_REQUIRE_ALL: configuring fails naming a missing one, a skipped test
#             fails): every test, the memcheck tests under valgrind included.
#   sanitize  build-sanitize/: AddressSanitizer (with its leak check) and
#             UndefinedBehaviorSanitizer, Eigen's assertions on: every test that can run under
#             them (all but the memcheck tests: valgrind cannot run sanitized binaries),
#             the Python tests in an interpreter that preloads the sanitizer runtime, the MPI
#             tests under mpirun --oversubscribe, the fuzz corpus replays. Every process writes
#             its sanitizer reports into build-sanitize/sanitizer-reports/; one report there
#             fails the pass, whatever the exit code of the process that wrote it.
#   fuzz      build-fuzz/: clang with libFuzzer, AddressSanitizer and UBSan: each input reader
#             fuzzed for HALFCAR_FUZZ_SECONDS (default 60) from its committed corpus.
# Usage: scripts/test.sh [release] [sanitize] [fuzz]   (all three when none is named)
# Each step prints its wall time; the last lines are the breakdown.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="$(nproc)"
passes=("$@")
if [ ${#passes[@]} -eq 0 ]; then passes=(release sanitize fuzz); fi
for p in "${passes[@]}"; do
  case "$p" in release|sanitize|fuzz) ;; *) echo "test.sh: unknown pass '$p' (release, sanitize, fuzz)" >&2; exit 2;; esac
done

timings=()
times_file="$(mktemp)"
children_cpu() {  # CPU seconds (user + system) of this shell's finished children, into $cpu_now
  times >"$times_file"  # in this shell: a command substitution would count its own children
  cpu_now="$(awk 'NR == 2 { split($1, u, "m"); split($2, s, "m"); printf "%.0f", u[1] * 60 + u[2] + s[1] * 60 + s[2] }' "$times_file")"
}
step() {  # step NAME COMMAND...: runs the command, records its wall and CPU time
  local name="$1" start=$SECONDS cpu status=0
  children_cpu
  cpu=$cpu_now
  shift
  echo "test.sh: $name" >&2
  "$@" || status=$?
  children_cpu
  cpu=$((cpu_now - cpu))
  timings+=("$(printf '%-28s %5d s wall %6d s CPU' "$name" $((SECONDS - start)) "$cpu")")
  echo "test.sh: $name: $((SECONDS - start)) s wall, $cpu s CPU" >&2
  return $status
}
breakdown() {
  echo "test.sh: wall time by step" >&2
  for t in "${timings[@]}"; do echo "  $t" >&2; done
}
trap 'breakdown; rm -f "$times_file"' EXIT

# Disk each pass's build directory takes (measured, with a margin): a pass that cannot fit
# stops before its build rather than in the linker half an hour later.
declare -A disk_gb=([release]=2 [sanitize]=12 [fuzz]=2)
need=0
for p in "${passes[@]}"; do
  dir="$root/build-$p"
  [ "$p" = release ] && dir="$root/build"
  [ -d "$dir" ] || need=$((need + disk_gb[$p]))
done
free_gb=$(( $(df -Pk "$root" | awk 'NR == 2 { print $4 }') / 1048576 ))
if [ "$free_gb" -lt "$need" ]; then
  echo "test.sh: $free_gb GB free on $(df -P "$root" | awk 'NR == 2 { print $6 }'), the passes" \
       "${passes[*]} need about $need GB for their build directories" >&2
  exit 1
fi
disk_used() {  # disk_used DIR: records how much the build directory takes
  timings+=("$(printf '%-28s %5s' "$(basename "$1"): disk" "$(du -sh "$1" | cut -f1)")")
}

step setup "$root/scripts/setup.sh"

release() {
  local b="$root/build"
  step "release: configure" cmake -S "$root" -B "$b" -DCMAKE_BUILD_TYPE=Release -DHALFCAR_WERROR=ON \
       -DHALFCAR_REQUIRE_ALL=ON >/dev/null
  step "release: build" cmake --build "$b" --parallel "$jobs"
  disk_used "$b"
  step "release: tests" ctest --test-dir "$b" --output-on-failure --parallel "$jobs" --timeout 1200
}

sanitize() {
  local b="$root/build-sanitize"
  # -O1: a third of -O2's build time for these sources, and Eigen's kernels stay inlined
  # enough that the suite runs in about the same time as at -O2. -g1: line tables only, which
  # is all a sanitizer report's stack needs, at a fraction of -g's build time.
  step "sanitize: configure" cmake -S "$root" -B "$b" -DCMAKE_BUILD_TYPE=Debug \
       "-DCMAKE_CXX_FLAGS_DEBUG=-g1 -O1" -DHALFCAR_SANITIZE=ON -DHALFCAR_WERROR=OFF \
       -DHALFCAR_BUILD_BENCHMARKS=OFF -DHALFCAR_REQUIRE_ALL=ON >/dev/null
  step "sanitize: build" cmake --build "$b" --parallel "$jobs"
  disk_used "$b"
  local reports="$b/sanitizer-reports"
  rm -rf "$reports"
  mkdir -p "$reports"
  local status=0
  ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:check_initialization_order=1:log_path=$reports/asan" \
  LSAN_OPTIONS="suppressions=$root/tests/sanitizer/lsan.supp:print_suppressions=0" \
  UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$root/tests/sanitizer/ubsan.supp:log_path=$reports/ubsan" \
    step "sanitize: tests" ctest --test-dir "$b" --output-on-failure --parallel "$jobs" --timeout 1200 \
    || status=$?
  if [ -n "$(ls -A "$reports")" ]; then
    echo "test.sh: sanitizer reports:" >&2
    for f in "$reports"/*; do echo "== $f" >&2; cat "$f" >&2; done
    status=1
  fi
  return $status
}

fuzz() {
  local b="$root/build-fuzz" seconds="${HALFCAR_FUZZ_SECONDS:-60}"
  local readers=(design study fit loop_csv)
  step "fuzz: configure" env CC=clang CXX=clang++ cmake -S "$root" -B "$b" \
       -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
       -DHALFCAR_FUZZ=ON -DHALFCAR_SANITIZE=ON \
       -DHALFCAR_BUILD_TESTS=OFF -DHALFCAR_BUILD_BENCHMARKS=OFF -DHALFCAR_BUILD_PYTHON=OFF \
       -DHALFCAR_WITH_MPI=OFF -DHALFCAR_MEMCHECK=OFF >/dev/null
  step "fuzz: build" cmake --build "$b" --parallel "$jobs" \
       --target "${readers[@]/#/fuzz_}" halfcar_slicot halfcar_ceres_fit
  disk_used "$b"
  local work="$b/fuzz-work"
  rm -rf "$work"
  run_reader() {  # new inputs go to a scratch corpus; a crash input next to it
    local r="$1"
    mkdir -p "$work/$r"
    ASAN_OPTIONS="detect_leaks=0:abort_on_error=1" UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
      "$b/fuzz/fuzz_$r" "$work/$r" "$root/fuzz/corpus/$r" -max_total_time="$seconds" -seed=1 \
      -max_len=8192 -timeout=30 -rss_limit_mb=4096 -artifact_prefix="$work/$r-" -print_final_stats=1 \
      >"$work/$r.log" 2>&1
  }
  fuzz_all() {
    local pids=() status=0 i
    for ((i = 0; i < ${#readers[@]}; ++i)); do
      run_reader "${readers[$i]}" &
      pids+=($!)
      if [ ${#pids[@]} -ge "$jobs" ] || [ $i -eq $((${#readers[@]} - 1)) ]; then
        for pid in "${pids[@]}"; do wait "$pid" || status=1; done
        pids=()
      fi
    done
    for r in "${readers[@]}"; do
      if grep -q "^Done [0-9]* runs" "$work/$r.log"; then
        echo "fuzz_$r: $(grep -m1 '^Done' "$work/$r.log")" >&2
      else
        echo "fuzz_$r failed:" >&2
        tail -n 60 "$work/$r.log" >&2
        status=1
      fi
    done
    return $status
  }
  step "fuzz: ${seconds} s per reader" fuzz_all
}

for p in "${passes[@]}"; do "$p"; done
