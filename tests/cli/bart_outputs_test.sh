#!/usr/bin/env bash
# bart_outputs_test.sh ZRAK AFF DIR: `zrak bart AFF --frames 0:2 --size 20x12 --rebuild --csv
# DIR/times.csv --out DIR/frames` (tools/zrak/animate.cpp), then its files opened:
# - times.csv: the header frame,seconds,animate_ms,tlas_ms,upload_ms,render_ms,rebuild_ms,rays,deform_ms;
#   one row per frame 0, 1, 2 in order; seconds from 0 in equal positive steps; every time
#   a finite number ≥ 0, render and (with --rebuild) rebuild > 0; at least one camera ray
#   per pixel (rays ≥ 240);
# - DIR/frames/frame_0000.png … frame_0002.png and nothing else: PNGs of 20 × 12 (width
#   first), real pictures, and not all the same (the camera moves).
set -uo pipefail
source "$(dirname "$0")/lib.sh"
zrak=$1; aff=$2; dir=$3
w=20; h=12
rm -rf "$dir"
mkdir -p "$dir"

out=$("$zrak" bart "$aff" --frames 0:2 --size ${w}x$h --rebuild --csv "$dir/times.csv" --out "$dir/frames" 2>&1) ||
  fail "zrak bart exited $?: $out"
echo "$out"
grep -q "frames 0:2 of [0-9]*, ${w}x$h," <<<"$out" || fail "the summary does not say frames 0:2 at ${w}x$h"

csv=$dir/times.csv
expect_csv_header "$csv" "frame,seconds,animate_ms,tlas_ms,upload_ms,render_ms,rebuild_ms,rays,deform_ms"
awk -F, -v pixels=$((w * h)) '
  function bad(msg) { print "FAIL: row " NR - 1 ": " msg ": " $0; failed = 1; exit 1 }
  function num(x) { return x ~ /^[0-9]*\.?[0-9]+$/ }
  NR == 1 { next }
  {
    if (NF != 9) bad(NF " columns, expected 9")
    if ($1 != NR - 2) bad("frame " $1 ", expected " NR - 2)
    for (i = 2; i <= 9; i++) if (!num($i)) bad("column " i " is not a number >= 0")
    if ($1 == 0 && $2 + 0 != 0) bad("frame 0 is not at 0 s")
    if (NR > 2) {
      step = $2 - last
      if (!(step > 0)) bad("time does not advance")
      if (NR > 3 && (step - first_step > 1e-5 || first_step - step > 1e-5)) bad("uneven time step " step " after " first_step)
      if (NR == 3) first_step = step
    }
    last = $2
    if (!($6 + 0 > 0)) bad("render_ms is not positive")
    if (!($7 + 0 > 0)) bad("rebuild_ms is not positive (--rebuild)")
    if (!($8 + 0 >= pixels)) bad($8 " rays for " pixels " pixels")
    rows++
  }
  END { if (failed) exit 1; if (rows != 3) { print "FAIL: " rows " rows, expected 3 (frames 0:2)"; exit 1 } }' "$csv" ||
  fail "$csv"

files=$(cd "$dir/frames" && ls)
[ "$files" = "$(printf 'frame_0000.png\nframe_0001.png\nframe_0002.png')" ] || fail "$dir/frames holds: $files"
for f in 0 1 2; do
  expect_png "$dir/frames/frame_000$f.png" $w $h
  expect_picture "$dir/frames/frame_000$f.png"
done
distinct=$(md5sum "$dir"/frames/*.png | cut -d' ' -f1 | sort -u | wc -l)
[ "$distinct" -ge 2 ] || fail "all three frames are the same image"
echo "PASS: $csv has 3 consistent rows; 3 frames of ${w}x$h, $distinct distinct"
