#!/usr/bin/env bash
# bench_demos_test.sh ZRAK DIR DEMO SIZES: `zrak bench --demos --demo DEMO --sizes SIZES
# --frames 1 --runs 1 --out DIR` (tools/zrak/bench_demos.cpp), then its files opened:
# - DIR/demos_fps.csv: the header demo,mode,size,tile,fps_median,fps_min,fps_max; one row per
#   measured case, in order: each size × every tile 8 … 1024 no larger than it (point
#   light), then 512² × tiles 8 … 512 with the area light and with 4x AA; each FPS a
#   positive finite number with min ≤ median ≤ max (one run: all three equal);
# - DIR/demos_fps.png: a PNG of 420 × 320 pixels per demo, a real picture (not one colour);
# - the printed table: one row per tile size, its cells those of the CSV.
# Slow (28 frames at 512² whatever SIZES is): not in the default suite (ZRAK_SLOW_CLI_TESTS).
set -uo pipefail
source "$(dirname "$0")/lib.sh"
zrak=$1; dir=$2; demo=$3; sizes=$4
rm -rf "$dir"

out=$("$zrak" bench --demos --demo "$demo" --sizes "$sizes" --frames 1 --runs 1 --out "$dir" 2>&1) ||
  fail "zrak bench --demos exited $?: $out"
echo "$out"
csv=$dir/demos_fps.csv
png=$dir/demos_fps.png
grep -q "^written: $csv, $png$" <<<"$out" || fail "no 'written: $csv, $png' line"

expect_csv_header "$csv" "demo,mode,size,tile,fps_median,fps_min,fps_max"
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
awk -F, 'NR > 1 {
  if (NF != 7) { print "FAIL: " NF " columns: " $0; exit 1 }
  for (i = 5; i <= 7; i++)
    if ($i !~ /^[0-9]+\.[0-9][0-9][0-9]$/ || !($i + 0 > 0)) { print "FAIL: FPS \"" $i "\" is not positive: " $0; exit 1 }
  if (!($6 + 0 <= $5 + 0 && $5 + 0 <= $7 + 0)) { print "FAIL: not min <= median <= max: " $0; exit 1 }
  if ($5 != $6 || $5 != $7) { print "FAIL: one run, yet min, median and max differ: " $0; exit 1 }
}' "$csv" || fail "$csv: a bad row"
rows=$(($(wc -l <"$csv") - 1))

expect_png "$png" 420 320
expect_picture "$png"

# The printed table's cells are the CSV's figures ("382 ±0.0%": three significant digits).
printf '%s\n' "$out" >"$dir/stdout.txt"
awk -F, -v demo="$demo" -v sizes="$sizes" '
  function near(a, b) { d = a - b; if (d < 0) d = -d; return d <= 0.006 * b + 0.006 }
  BEGIN { n = split(sizes, s, ",") }
  FNR == NR {
    if ($0 ~ /^  tile /) { in_table = 1; next }
    if (!in_table || $0 !~ /^  [0-9]+ /) next
    k = split($0, f, " ")
    tile = f[1]; col = 0
    for (i = 2; i <= k; i++) {
      col++
      if (f[i] == "-") cell[tile, col] = "-"
      else { cell[tile, col] = f[i]; i++ }
    }
    if (col != n + 2) { print "FAIL: " col " cells in table row " $0 ", expected " n + 2; bad = 1; exit 1 }
    rows++
    next
  }
  FNR == 1 { if (rows != 8) { print "FAIL: " rows " table rows, expected 8 (tiles 8 … 1024)"; bad = 1; exit 1 } }
  FNR > 1 {
    col = 0
    if ($2 == "point light") { for (i = 1; i <= n; i++) if (s[i] + 0 == $3 + 0) col = i }
    else col = n + ($2 == "area light" ? 1 : 2)
    if (!(($4, col) in cell) || cell[$4, col] == "-" || !near(cell[$4, col], $5)) {
      print "FAIL: the table shows " cell[$4, col] " for " $0; bad = 1; exit 1
    }
  }
  END { exit bad }' "$dir/stdout.txt" "$csv" || fail "the printed table and $csv differ"
echo "PASS: $csv ($rows rows) matches the table; $png is a 420x320 chart"
