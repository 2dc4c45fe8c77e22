#!/usr/bin/env bash
# bench_demos_test.sh ZRAK DIR DEMO SIZES: `zrak bench --demos --demo DEMO --sizes SIZES
# --frames 1 --runs 1 --out DIR` (tools/zrak/bench_demos.cpp), then its files opened:
# - DIR/demos_fps.csv: the header demo,mode,size,tile,fps_median,fps_min,fps_max,thesis_fps,ratio,device_shares;
#   one row per measured case, in order: each size × every tile 8 … 1024 no larger than it
#   (point light), then 512² × tiles 8 … 512 with the area light and with 4x AA; each FPS a
#   positive finite number with min ≤ median ≤ max (one run: all three equal); thesis_fps
#   the figure of tools/zrak/thesis-fps.csv for that cell (its "anti-aliasing" is zrak's
#   "point light + 4x AA"), ratio fps_median / thesis_fps, both empty where the thesis has none;
#   device_shares the device's part of the camera rays: 100.0 (one device);
# - DIR/demos_fps.png: a PNG of 420 × 320 pixels per demo, a real picture (not one colour);
# - the printed table: one row per CSV row, in its order, with its figures ('-' for empty);
#   the thesis's machine (i7-920) said once.
# Slow (28 frames at 512² whatever SIZES is): not in the default suite (ZRAK_SLOW_CLI_TESTS).
set -uo pipefail
source "$(dirname "$0")/lib.sh"
zrak=$1; dir=$2; demo=$3; sizes=$4
thesis=$(dirname "$0")/../../tools/zrak/thesis-fps.csv
[ -s "$thesis" ] || fail "$thesis: missing"
rm -rf "$dir"

out=$("$zrak" bench --demos --demo "$demo" --sizes "$sizes" --frames 1 --runs 1 --out "$dir" 2>&1) ||
  fail "zrak bench --demos exited $?: $out"
echo "$out"
csv=$dir/demos_fps.csv
png=$dir/demos_fps.png
grep -q "^written: $csv, $png$" <<<"$out" || fail "no 'written: $csv, $png' line"
[ "$(grep -c "i7-920, 4 cores / 8 threads" <<<"$out")" = 1 ] || fail "the thesis's machine is not said once"
grep -q "^zrak FPS: zrak on " <<<"$out" || fail "no 'zrak FPS: zrak on DEVICE' line"

expect_csv_header "$csv" "demo,mode,size,tile,fps_median,fps_min,fps_max,thesis_fps,ratio,device_shares"
# The rows the code promises, in its order.
expected=$(awk -v sizes="$sizes" -v demo="$demo" 'BEGIN {
  n = split(sizes, s, ",")
  for (i = 1; i <= n; i++) for (t = 8; t <= 1024; t *= 2) if (t <= s[i] + 0) print demo ",point light," s[i] + 0 "," t
  for (t = 8; t <= 512; t *= 2) print demo ",area light,512," t
  for (t = 8; t <= 512; t *= 2) print demo ",point light + 4x AA,512," t
}')
got=$(tail -n +2 "$csv" | cut -d, -f1-4)
[ "$got" = "$expected" ] || fail "$csv: rows (demo,mode,size,tile) are
$got
expected
$expected"
awk -F, '
  FNR == NR { if ($0 !~ /^#/ && $1 != "demo") fig[$1, $2, $3, $4] = $5; next }
  FNR > 1 {
  if (NF != 10) { print "FAIL: " NF " columns: " $0; exit 1 }
  if ($10 != "100.0") { print "FAIL: one device, yet its share is \"" $10 "\": " $0; exit 1 }
  for (i = 5; i <= 7; i++)
    if ($i !~ /^[0-9]+\.[0-9][0-9][0-9]$/ || !($i + 0 > 0)) { print "FAIL: FPS \"" $i "\" is not positive: " $0; exit 1 }
  if (!($6 + 0 <= $5 + 0 && $5 + 0 <= $7 + 0)) { print "FAIL: not min <= median <= max: " $0; exit 1 }
  if ($5 != $6 || $5 != $7) { print "FAIL: one run, yet min, median and max differ: " $0; exit 1 }
  mode = $2 == "point light + 4x AA" ? "anti-aliasing" : $2
  if (!(($1, mode, $3, $4) in fig)) {
    if ($8 != "" || $9 != "") { print "FAIL: the thesis has no figure here, yet thesis_fps,ratio are " $8 "," $9 ": " $0; exit 1 }
    next
  }
  want = fig[$1, mode, $3, $4]
  if ($8 + 0 != want + 0 || $8 !~ /^[0-9.]+$/) { print "FAIL: thesis_fps \"" $8 "\", the thesis says " want ": " $0; exit 1 }
  # The ratio is of the unrounded median: allow the median'"'"'s rounding (0.0005) over the figure.
  d = $9 - $5 / want; if (d < 0) d = -d
  if ($9 !~ /^[0-9]+\.[0-9][0-9][0-9]$/ || d > 0.0006 / want + 0.0006) { print "FAIL: ratio \"" $9 "\" is not " $5 " / " want ": " $0; exit 1 }
  with_thesis++
}
  END { printf "%d rows with a thesis figure\n", with_thesis }' "$thesis" "$csv" || fail "$csv: a bad row"
rows=$(($(wc -l <"$csv") - 1))

expect_png "$png" 420 320
expect_picture "$png"

# The printed table's rows are the CSV's, in order ("382 ±0.0%": three significant digits):
# mode words, size, tile, zrak's figure and spread, the thesis's figure, the ratio.
printf '%s\n' "$out" >"$dir/stdout.txt"
awk -F, '
  function near(a, b) { d = a - b; if (d < 0) d = -d; return d <= 0.006 * b + 0.006 }
  function same(cell, value) { return value == "" ? cell == "-" : cell != "-" && near(cell, value) }
  FNR == NR {
    if ($0 ~ /^  mode +size +tile +zrak FPS +thesis FPS +zrak\/thesis$/) { in_table = 1; next }
    if (!in_table || $0 !~ /^  [a-z]/) { in_table = in_table && $0 != ""; next }
    k = split($0, f, " ")
    if (k < 7 || f[k - 2] !~ /^±/) { print "FAIL: table row " $0 " is not MODE SIZE TILE FPS ±N% THESIS RATIO"; bad = 1; exit 1 }
    mode = f[1]; for (i = 2; i <= k - 6; i++) mode = mode " " f[i]
    rows++
    row[rows] = mode "," f[k - 5] "," f[k - 4]; fps[rows] = f[k - 3]; th[rows] = f[k - 1]; ratio[rows] = f[k]
    next
  }
  FNR > 1 {
    n++
    if (row[n] != $2 "," $3 "," $4 || !near(fps[n], $5) || !same(th[n], $8) || !same(ratio[n], $9)) {
      print "FAIL: table row " n " is " row[n] " " fps[n] " " th[n] " " ratio[n] " for " $0; bad = 1; exit 1
    }
  }
  END { if (!bad && n != rows) { print "FAIL: " rows " table rows for " n " CSV rows"; exit 1 } exit bad }' \
  "$dir/stdout.txt" "$csv" || fail "the printed table and $csv differ"
echo "PASS: $csv ($rows rows) matches the table; $png is a 420x320 chart"
