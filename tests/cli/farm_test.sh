#!/usr/bin/env bash
# farm_test.sh MODE PYTHON FARM ZRAK SCENE REF DIR: tools/zrak_farm.py on a local Dask
# cluster of 2 worker processes on 127.0.0.1 (tests/cli/farm.cmake registers one test per MODE).
# - frames: BART's Kitchen, frames 0:11 at 64x64 in tasks of 3 frames, into DIR: every
#   frame_NNNN.png has the bytes of `zrak bart --frames 0:11 --size 64x64 --out REF`'s, the
#   manifest lists the 12 frames with their SHA-256, nothing else is left in DIR, and the
#   table has a row per worker and the speed-up;
# - kill: the same with ZRAK_FARM_TEST_KILL_ONCE: the first task kills zrak and its own
#   worker process mid-frame; every frame still arrives, once (12 manifest entries, 12 files,
#   each task in farm-tasks.csv once), identical to REF's, and the driver reports the retry;
# - rerun: the frames test's DIR again: "nothing to do", no cluster started, no file touched;
# - still: SCENE (REF unused) at 32x24, 8 spp, seed 5 in 4 slices merged into DIR/still.pfm:
#   the bytes of `zrak render` of the same in one process.
set -uo pipefail
source "$(dirname "$0")/lib.sh"
mode=$1; python=$2; farm=$3; zrak=$4; scene=$5; ref=$6; dir=$7
"$python" -c "import importlib.util, sys; sys.exit(importlib.util.find_spec('distributed') is None)" ||
  fail "$python cannot import Dask's distributed: install python3-distributed (tools/install-deps.sh)"

check_frames() {  # DIR: frames 0..11 equal to REF's, the manifest has exactly them
  local d=$1 f n
  for f in $(seq 0 11); do
    n=$(printf 'frame_%04d.png' "$f")
    [ -f "$d/$n" ] || fail "$d/$n is missing"
    cmp -s "$d/$n" "$ref/$n" || fail "$d/$n differs from zrak bart's $ref/$n"
    grep -q "\"$n\"" "$d/farm-manifest.json" || fail "the manifest does not list $n"
  done
  n=$(grep -c '"frame_[0-9]*\.png"' "$d/farm-manifest.json")
  [ "$n" -eq 12 ] || fail "the manifest lists $n frames, expected 12"
  n=$(ls "$d" | grep -vc -e '^frame_00\(0[0-9]\|1[01]\)\.png$' -e '^farm-manifest\.json$' -e '^farm-tasks\.csv$')
  [ "$n" -eq 0 ] || fail "DIR holds more than the frames, the manifest and the CSV: $(ls -a "$d")"
  [ ! -e "$d/.zrak-farm" ] || fail "the work directory $d/.zrak-farm was left behind"
}

case $mode in
frames|kill)
  rm -rf "$dir"
  [ "$mode" = kill ] && export ZRAK_FARM_TEST_KILL_ONCE=$dir.kill-marker && rm -f "$ZRAK_FARM_TEST_KILL_ONCE"
  out=$("$python" "$farm" render "$scene" --frames 0:11 --size 64x64 --chunk 3 --local 2 --zrak "$zrak" \
        --out "$dir" 2>&1) || fail "zrak_farm.py render exited $?: $out"
  echo "$out"
  grep -q "4 tasks (12 frames) on 2 workers" <<<"$out" || fail "it does not say '4 tasks (12 frames) on 2 workers'"
  check_frames "$dir"
  grep -Eq "speed-up over one worker [0-9.]+×" <<<"$out" || fail "no speed-up line"
  rows=$(awk 'NR > 1' "$dir/farm-tasks.csv" | wc -l)
  [ "$rows" -eq 4 ] || fail "farm-tasks.csv has $rows tasks, expected 4"
  dup=$(awk -F, 'NR > 1 { print $1 }' "$dir/farm-tasks.csv" | sort | uniq -d)
  [ -z "$dup" ] || fail "tasks finished twice: $dup"
  if [ "$mode" = kill ]; then
    [ -e "$ZRAK_FARM_TEST_KILL_ONCE" ] || fail "the kill hook never fired"
    grep -Eq "retried \(a worker died or zrak failed\): frames-[0-9]{4}-[0-9]{4} ×2" <<<"$out" ||
      fail "the driver does not report the task whose worker died as retried"
    rm -f "$ZRAK_FARM_TEST_KILL_ONCE"
  fi
  ;;
rerun)
  [ -f "$dir/farm-manifest.json" ] || fail "no earlier run in $dir (the frames test makes it)"
  before=$(cd "$dir" && stat -c '%n %Y %s' * | sort)
  out=$("$python" "$farm" render "$scene" --frames 0:11 --size 64x64 --chunk 3 --local 2 --zrak "$zrak" \
        --out "$dir" 2>&1) || fail "the rerun exited $?: $out"
  echo "$out"
  grep -q "all 12 frames (0:11) are complete" <<<"$out" || fail "the rerun does not say all 12 frames are complete"
  grep -q "tasks\? (" <<<"$out" && fail "the rerun submitted tasks"
  after=$(cd "$dir" && stat -c '%n %Y %s' * | sort)
  [ "$before" = "$after" ] || fail "the rerun changed files: $before // $after"
  ;;
still)
  rm -rf "$dir"
  mkdir -p "$dir"
  "$zrak" render "$scene" --size 32x24 --spp 8 --seed 5 -o "$dir/one.pfm" >/dev/null || fail "the one-process render failed"
  out=$("$python" "$farm" still "$scene" --spp 8 --slices 4 --size 32x24 --seed 5 --local 2 --zrak "$zrak" \
        -o "$dir/still.pfm" 2>&1) || fail "zrak_farm.py still exited $?: $out"
  echo "$out"
  grep -q "4 tasks (4 slices) on 2 workers" <<<"$out" || fail "it does not say '4 tasks (4 slices) on 2 workers'"
  grep -q "zrak merge: 4 slices, 32x24, 8 samples per pixel, seed 5" <<<"$out" || fail "no merge of 4 slices"
  cmp "$dir/still.pfm" "$dir/one.pfm" || fail "the farm's still differs from the one-process render"
  ls "$dir/still.pfm.farm"/*.zsum >/dev/null 2>&1 && fail "the slices were kept without --keep-slices"
  out=$("$python" "$farm" still "$scene" --spp 8 --slices 4 --size 32x24 --seed 5 --local 2 --zrak "$zrak" \
        -o "$dir/still.pfm" 2>&1) || fail "the still's rerun exited $?: $out"
  grep -q "is complete .*nothing to do" <<<"$out" || fail "the still's rerun does not say nothing to do: $out"
  ;;
*) fail "unknown mode $mode" ;;
esac
echo "ok: $mode"
