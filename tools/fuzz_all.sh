#!/usr/bin/env bash
# Run every cargo-fuzz target of fuzz/ for a fixed budget each and print the table of
# fuzz/README.md (target, budget, executions, executions/s, corpus size, crashes).
#
#   tools/fuzz_all.sh [SECONDS_PER_TARGET (default 60)] [TARGET...]
#
# Needs the nightly toolchain and cargo-fuzz (`cargo install cargo-fuzz`). Seeds the corpus
# (fuzz/corpus/<target>, gitignored) from ../shared/data with
# `cargo run -p tactile-eval --example fuzz_seeds` when it is missing. One fuzzing process
# at a time (one job, one worker). Crashes are written to fuzz/artifacts/<target>/; the
# script goes on with the next target and exits 1 at the end if any target crashed.
#
# Environment:
#   FUZZ_TARGET_DIR   cargo target directory for the fuzz build (default: cargo-fuzz's)
#   FUZZ_SANITIZER    none (default: the workspace forbids unsafe code) or address
#   FUZZ_PAUSE_FILE   while this file exists, the running fuzzer is stopped (SIGSTOP) and
#                     no new target starts; libFuzzer's budget is wall time, so a pause
#                     eats into it (the table reports the executions actually made)
#   FUZZ_MAX_LEN      libFuzzer -max_len (default 65536)
#   FUZZ_NO_BUILD     set: run the targets already built (after `cargo fuzz build`)
#   FUZZ_TMPDIR       where the targets write their temporary files (default /dev/shm when
#                     it is writable: the file-based targets run 7x faster on tmpfs, the
#                     writers' fsync costs nothing there)
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-60}
shift || true
san=${FUZZ_SANITIZER:-none}
max_len=${FUZZ_MAX_LEN:-65536}
tdir=()
if [[ -n "${FUZZ_TARGET_DIR:-}" ]]; then tdir=(--target-dir "$FUZZ_TARGET_DIR"); fi
pause_file=${FUZZ_PAUSE_FILE:-}
if [[ -n "${FUZZ_TMPDIR:-}" ]]; then
  export TMPDIR=$FUZZ_TMPDIR
elif [[ -d /dev/shm && -w /dev/shm ]]; then
  export TMPDIR=/dev/shm
fi

# send a signal to a process and all its descendants
tree_signal() {
  local sig=$1 p=$2 c
  for c in $(ps -o pid= --ppid "$p" 2>/dev/null); do tree_signal "$sig" "$c"; done
  kill "-$sig" "$p" 2>/dev/null || true
}

wait_unpaused() {
  [[ -z "$pause_file" ]] && return
  while [[ -e "$pause_file" ]]; do sleep 30; done
}

targets=("$@")
if [[ ${#targets[@]} -eq 0 ]]; then
  mapfile -t targets < <(cd fuzz && cargo +nightly fuzz list)
fi
if [[ ! -d fuzz/corpus ]]; then
  cargo run -q -p tactile-eval --example fuzz_seeds -- fuzz/corpus ../shared/data
fi
wait_unpaused
if [[ -z "${FUZZ_NO_BUILD:-}" ]]; then
  (cd fuzz && cargo +nightly fuzz build -s "$san" "${tdir[@]}")
fi
triple=$(rustc +nightly -vV | sed -n 's/^host: //p')
bin_dir="${FUZZ_TARGET_DIR:-fuzz/target}/$triple/release"

cpu=$(lscpu 2>/dev/null | sed -n 's/^Model name: *//p' | head -1)
load=$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo unknown)
echo "budget ${secs} s per target, sanitizer ${san}, one job; CPU: ${cpu:-unknown}; load average at start: ${load}"
echo
echo "| target | budget (s) | executions | exec/s | corpus (files) | crashes |"
echo "|---|---|---|---|---|---|"
failed=0
for t in "${targets[@]}"; do
  wait_unpaused
  mkdir -p "fuzz/corpus/$t" "fuzz/artifacts/$t"
  log=$(mktemp)
  set +e
  "$bin_dir/$t" "fuzz/corpus/$t" -artifact_prefix="fuzz/artifacts/$t/" \
      -max_total_time="$secs" -max_len="$max_len" -print_final_stats=1 \
      -rss_limit_mb=2048 -timeout=10 >"$log" 2>&1 &
  pid=$!
  if [[ -n "$pause_file" ]]; then
    (
      while kill -0 "$pid" 2>/dev/null; do
        if [[ -e "$pause_file" ]]; then
          tree_signal STOP "$pid"
          while [[ -e "$pause_file" ]]; do sleep 5; done
          tree_signal CONT "$pid"
        fi
        sleep 5
      done
    ) &
    watcher=$!
  fi
  wait "$pid"
  rc=$?
  [[ -n "$pause_file" ]] && kill "$watcher" 2>/dev/null
  set -e
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  per_s=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  files=$(find "fuzz/corpus/$t" -type f | wc -l)
  crashes=$(find "fuzz/artifacts/$t" -type f \( -name 'crash-*' -o -name 'oom-*' -o -name 'timeout-*' \) | wc -l)
  if [[ $rc -ne 0 ]]; then
    failed=1
    cp "$log" "fuzz/artifacts/$t/last_run.log"
  fi
  echo "| \`$t\` | $secs | ${execs:-?} | ${per_s:-?} | $files | $crashes |"
  rm -f "$log"
done
exit $failed
