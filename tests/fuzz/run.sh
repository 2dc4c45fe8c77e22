#!/usr/bin/env bash
# `make fuzz`: runs each fuzz target for SECONDS from its seeds, then prints per target the
# executions, the coverage (libFuzzer's cov = edges, ft = features) and the findings.
#   tests/fuzz/run.sh BUILD_DIR SECONDS TARGET…
# Seeds: tests/fuzz/make_seeds.py writes BUILD_DIR/fuzz-seeds/<name>/ (regenerated each run).
# Inputs libFuzzer finds interesting are kept in BUILD_DIR/fuzz-corpus/<name>/ (the next run
# starts from them); crashes, leaks, timeouts and out-of-memory inputs go to
# BUILD_DIR/fuzz-findings/<name>/ with libFuzzer's log beside them (BUILD_DIR/fuzz-logs/).
# Exits 1 when any target found something. FUZZ_KEEP_GOING=1 (make fuzz FUZZ_KEEP_GOING=1):
# libFuzzer's fork mode, which goes on after a crash, timeout or out-of-memory input and keeps
# each one, instead of stopping at the first.
set -uo pipefail
build=$1 seconds=$2
shift 2
root=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "$build" && pwd)
python3 "$root/tests/fuzz/make_seeds.py" "$root" "$build/fuzz-seeds"
mkdir -p "$build/fuzz-logs"
# Stacks with function names and lines: clang-15's runtime finds no llvm-symbolizer of its own
# version on Debian 12 unless llvm-15 is installed; any recent one reads its DWARF.
if [ -z "${ASAN_SYMBOLIZER_PATH:-}" ]; then
  ASAN_SYMBOLIZER_PATH=$(command -v llvm-symbolizer-15 || command -v llvm-symbolizer || true)
  export ASAN_SYMBOLIZER_PATH
fi
keep_going=()
[ "${FUZZ_KEEP_GOING:-0}" = 1 ] && keep_going=(-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1)
summary=()
status=0
for target in "$@"; do
  name=${target#fuzz_}
  bin=$build/tests/fuzz/$target
  corpus=$build/fuzz-corpus/$name findings=$build/fuzz-findings/$name log=$build/fuzz-logs/$name.log
  mkdir -p "$corpus" "$findings" "$build/fuzz-seeds/$name"
  before=$(find "$findings" -type f ! -name '*.log' | wc -l)
  echo "== $target: ${seconds}s (log: $log)"
  # -close_fd_mask=2: zrak's warnings about bad input would flood the log (libFuzzer and the
  # sanitizers keep writing theirs). -timeout 10 s (30 s) per input is a hang; -rss_limit 2 GB and
  # -malloc_limit 1 GB a huge allocation. ZRAK_LOG=quiet: no info lines either.
  # Leaks are findings too, except the third-party ones tests/fuzz/lsan.supp names. fuzz_image:
  # none, and a longer timeout. OpenImageIO leaks on every corrupt PNG (lsan.supp says where),
  # which LSan recognises only on a full stack (fast_unwind_on_malloc=0, so slow that its
  # inputs then time out), and reading bytes that are no image takes it ~2 s, every format
  # plugin in turn. Its leak check: tests/host/fuzz/ under make test-sanitize.
  asan=detect_leaks=1 timeout=10
  [ "$target" = fuzz_image ] && asan=detect_leaks=0 timeout=30
  fork=("${keep_going[@]}")  # fuzz_image never forks: each job would load OpenImageIO again
  [ "$target" = fuzz_image ] && fork=()
  ZRAK_LOG=quiet ASAN_OPTIONS=${ASAN_OPTIONS:-$asan} UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1} \
    LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/tests/fuzz/lsan.supp} \
    "$bin" -max_total_time="$seconds" -timeout="$timeout" -rss_limit_mb=2048 -malloc_limit_mb=1024 \
    -close_fd_mask=2 -print_final_stats=1 -artifact_prefix="$findings/" "${fork[@]}" \
    "$corpus" "$build/fuzz-seeds/$name" \
    >"$log" 2>&1
  rc=$?
  # The last status line: "#1234 DONE cov: 567 ft: 890 corp: 12/3Kb …" (or REDUCE/NEW/pulse;
  # fork mode: "#1234: cov: 567 ft: 890 corp: 12 …").
  last=$(grep -E '^#[0-9]+' "$log" | tail -1)
  execs=$(grep -oE 'stat::number_of_executed_units: [0-9]+' "$log" | grep -oE '[0-9]+$')
  [ -n "$execs" ] || execs=$(echo "$last" | grep -oE '^#[0-9]+' | tr -d '#')
  cov=$(echo "$last" | grep -oE 'cov: [0-9]+' | grep -oE '[0-9]+')
  ft=$(echo "$last" | grep -oE 'ft: [0-9]+' | grep -oE '[0-9]+')
  corp=$(echo "$last" | grep -oE 'corp: [0-9]+(/[0-9A-Za-z]+)?' | cut -d' ' -f2)
  after=$(find "$findings" -type f ! -name '*.log' | wc -l)
  found=$((after - before))
  what=$(grep -m1 -oE 'ERROR: (AddressSanitizer|LeakSanitizer|UndefinedBehaviorSanitizer|libFuzzer): [a-zA-Z-]+|runtime error: .*|terminate called after throwing.*|uncaught exception.*' "$log" | head -1)
  if [ "$rc" -ne 0 ] || [ "$found" -gt 0 ]; then
    status=1
    cp "$log" "$findings/$(date +%Y%m%d-%H%M%S).log"
  fi
  line=$(printf '%-22s execs %-10s cov %-6s ft %-6s corpus %-10s findings %s%s' "$target" "${execs:-?}" "${cov:-?}" \
    "${ft:-?}" "${corp:-?}" "$found" "${what:+ ($what)}")
  echo "$line"
  summary+=("$line")
done
echo
echo "== fuzz summary (${seconds}s per target; findings in $build/fuzz-findings/)"
printf '%s\n' "${summary[@]}"
exit $status
