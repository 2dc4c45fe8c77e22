#!/usr/bin/env bash
# bench_mesh_test.sh ZRAK MESH SIZE embree|no-embree: `zrak bench --mesh MESH --size SIZE
# --runs 1 [--embree]`, its table and agreement lines parsed (tools/zrak/bench.cpp):
# - the rays line: SIZE² primary rays, as many shadow as incoherent rays (one of each per
#   primary hit), some hits;
# - the table: the columns zrak [embree-1 embree-16 zrak/embree-1]; rows build ms, build
#   Mtris/s, primary, shadow, incoh. Mrays/s, each figure a positive finite number (embree-16
#   has no build), build Mtris/s = triangles / build ms / 1000 and zrak/embree-1 = the
#   ratio of the two figures (within the table's rounding);
# - with --sort (always given here): rows "shadow sorted" and "incoh. sorted" as the others;
# - the packet lanes lines (packet widths above 1): "P% busy over V visits per packet; N lanes
#   went on alone", 0 < P <= 100, V > 0, one per ray set;
# - with Embree, the agreement lines: "P% (D of N differ)" for zrak and for Embree's 16-ray
#   packets against Embree's 1-ray queries, N the set's ray count, P = 100 (N − D) / N,
#   P ≥ 99.9.
set -uo pipefail
source "$(dirname "$0")/lib.sh"
zrak=$1; mesh=$2; size=$3; mode=$4

args=(bench --mesh "$mesh" --size "$size" --runs 1 --sort)
[ "$mode" = embree ] && args+=(--embree)
out=$("$zrak" "${args[@]}" 2>&1) || fail "zrak ${args[*]} exited $?: $out"
echo "$out"

awk -v size="$size" -v mode="$mode" '
  function bad(msg) { print "FAIL: " msg; failed = 1; exit 1 }
  function num(x) { return x ~ /^[0-9]*\.?[0-9]+([eE][-+]?[0-9]+)?$/ }
  function near(a, b, rel, abs_) { d = a - b; if (d < 0) d = -d; return d <= abs_ + rel * (b < 0 ? -b : b) }
  # Splits a table row after its two-word label into cells: a figure ("45.1 ±3%" → 45.1),
  # "-" for none, and a last "N.NNx" ratio.
  function cells(   i, n) {
    n = 0; ratio = ""
    for (i = 3; i <= NF; i++) {
      if ($i == "-") { cell[++n] = "-"; continue }
      if ($i ~ /^[0-9.]+x$/) { ratio = substr($i, 1, length($i) - 1); continue }
      if (!num($i)) bad("not a figure: \"" $i "\" in: " $0)
      if (i == NF || $(i + 1) !~ /^±[0-9.]+%$/) bad("a figure without its ±N%: " $0)
      cell[++n] = $i; i++
    }
    return n
  }
  /^zrak bench: / {
    if (!match($0, /, [0-9]+ triangles/)) bad("no triangle count: " $0)
    triangles = substr($0, RSTART + 2, RLENGTH - 12) + 0
    degenerate = 0
    if (match($0, /\([0-9]+ degenerate\)/)) degenerate = substr($0, RSTART + 1) + 0
    if (index($0, ", " size "x" size ", device ") == 0) bad("not " size "x" size ": " $0)
    next
  }
  /^kd-tree: / { if ($2 + 0 != triangles) bad("kd-tree of " $2 " primitives, mesh of " triangles); next }
  /^embree: +not available/ { if (mode == "embree") bad("built without Embree: " $0); next }
  /^rays: / {
    if (!match($0, /^rays: +primary [0-9]+ \(closest hit, every pixel\), shadow [0-9]+ \(occlusion\), incoh\. [0-9]+ \(closest hit\)$/))
      bad("rays line: " $0)
    rays["primary"] = $3; rays["shadow"] = $9; rays["incoh."] = $12
    if (rays["primary"] != size * size) bad(rays["primary"] " primary rays for " size "x" size)
    if (rays["shadow"] + 0 == 0 || rays["shadow"] + 0 > rays["primary"] + 0) bad("shadow rays: " $0)
    if (rays["incoh."] != rays["shadow"]) bad("one shadow and one incoherent ray per hit: " $0)
    next
  }
  !in_agreement && /^ +zrak/ {
    want = mode == "embree" ? "zrak embree-1 embree-16 zrak/embree-1" : "zrak"
    got = $1; for (i = 2; i <= NF; i++) got = got " " $i
    if (got != want) bad("table columns \"" got "\", expected \"" want "\"")
    in_table = 1; next
  }
  /^packet lanes \([0-9]+ per packet\)/ { in_table = 0; in_lanes = 1; next }
  in_lanes && /^(primary|shadow|incoh\.) / {
    if (!match($0, /^[a-z.]+ +[0-9.]+% busy over [0-9.]+ visits per packet; [0-9]+ lanes went on alone$/))
      bad("packet lanes line: " $0)
    busy = $2 + 0; if (!(busy > 0 && busy <= 100)) bad("busy " $2 ": " $0)
    if (!($5 + 0 > 0)) bad("no visits: " $0)
    if (lanes_seen[$1]++) bad("packet lanes for " $1 " twice")
    next
  }
  in_table && /^(build|primary|shadow|incoh\.) / {
    label = $1 " " $2
    if (seen[label]++) bad("row " label " twice")
    table_rows++
    n = cells()
    want_cells = mode == "embree" ? 3 : 1
    if (n != want_cells) bad(n " cells, expected " want_cells ": " $0)
    if (mode == "embree" && ratio == "") bad("no zrak/embree-1 ratio: " $0)
    if (mode != "embree" && ratio != "") bad("a ratio without Embree: " $0)
    for (i = 1; i <= n; i++) {
      if (label ~ /^build/ && i == 3) { if (cell[i] != "-") bad("embree-16 has no build figure: " $0); continue }
      if (cell[i] == "-" || cell[i] + 0 <= 0) bad("cell " i " is not a positive figure: " $0)
    }
    zrak[label] = cell[1]
    if (mode == "embree") {
      embree[label] = cell[2]
      if (!(ratio + 0 > 0)) bad("ratio " ratio ": " $0)
      expect = label == "build ms" ? cell[2] / cell[1] : cell[1] / cell[2]
      if (!near(ratio, expect, 0.03, 0.011)) bad("ratio " ratio "x, the cells give " expect ": " $0)
    }
    next
  }
  /^agreement on the same rays/ { in_table = 0; in_lanes = 0; in_agreement = 1; next }
  in_agreement && /^ +zrak vs embree-1 +embree-16 vs embree-1$/ { agreement_header = 1; next }
  in_agreement && /^(primary|shadow|incoh\.) / {
    set = $1
    if (seen_agreement[set]++) bad("agreement for " set " twice")
    agreement_lines++
    # primary  100.0000% (0 of 4096 differ)  100.0000% (0 of 4096 differ)
    if (NF != 11) bad("agreement line: " $0)
    for (k = 0; k < 2; k++) {
      p = $(2 + 5 * k); d = $(3 + 5 * k); of = $(4 + 5 * k); nn = $(5 + 5 * k); w = $(6 + 5 * k)
      if (p !~ /^[0-9]+\.[0-9][0-9][0-9][0-9]%$/ || d !~ /^\([0-9]+$/ || of != "of" || nn !~ /^[0-9]+$/ || w != "differ)")
        bad("not \"P% (D of N differ)\": " $0)
      p = substr(p, 1, length(p) - 1) + 0; d = substr(d, 2) + 0
      if (nn != rays[set]) bad(set ": agreement over " nn " rays, the set has " rays[set])
      if (d > nn) bad(set ": more rays differ than there are: " $0)
      if (!near(p, 100 * (nn - d) / nn, 0, 0.00006)) bad(set ": " p "% is not 100 (N - D) / N: " $0)
      if (p < 99.9) bad(set ": engines agree on only " p "% of the rays: " $0)
    }
    next
  }
  END {
    if (failed) exit 1
    if (!("primary" in rays)) { print "FAIL: no rays line"; exit 1 }
    split("build ms|build Mtris/s|primary Mrays/s|shadow Mrays/s|shadow sorted|incoh. Mrays/s|incoh. sorted", rows, "|")
    for (r = 1; r <= 7; r++) if (!(rows[r] in seen)) { print "FAIL: no table row " rows[r]; exit 1 }
    if (length(lanes_seen) != 3 && length(lanes_seen) != 0) { print "FAIL: packet lanes for " length(lanes_seen) " sets"; exit 1 }
    # The rate row is the time row inverted: triangles / ms / 1000 (3 significant digits).
    rate = (triangles - degenerate) / zrak["build ms"] / 1000
    if (!near(zrak["build Mtris/s"], rate, 0.03, 0.006)) {
      print "FAIL: build " zrak["build Mtris/s"] " Mtris/s, " triangles " triangles in " zrak["build ms"] " ms give " rate
      exit 1
    }
    if (mode == "embree") {
      if (!agreement_header) { print "FAIL: no agreement header"; exit 1 }
      split("primary shadow incoh.", sets, " ")
      for (s = 1; s <= 3; s++) if (!(sets[s] in seen_agreement)) { print "FAIL: no agreement line for " sets[s]; exit 1 }
    } else if (agreement_header || agreement_lines > 0) { print "FAIL: agreement lines without Embree"; exit 1 }
    print "PASS: " table_rows " table rows" (mode == "embree" ? ", 3 agreement lines" : "") " parsed and consistent"
  }' <<<"$out"
