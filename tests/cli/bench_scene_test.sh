#!/usr/bin/env bash
# bench_scene_test.sh ZRAK SCENE SIZES DEPTH [DEVICES]: `zrak bench --scene SCENE --sizes SIZES
# --depth DEPTH --runs 1 [--device DEVICES]` (tools/zrak/bench_scene.cpp) on a scene with an area light, its blocks
# parsed: per configuration (point light; area light, 16 samples; point light, 4x
# anti-aliasing) and size, in that order, one block
#   S×S, CONFIG, depth D: frame F ms (R FPS), M Mrays/s over the frame (N rays)
#   stage  device ms  rays  Mrays/s  share      (six stages in pipeline order)
# with R = 1000 / F and M = N / F / 1000 (within the printed rounding); camera rays = S²·spp,
# resolve = S² pixels, shade = closest (every path ray is shaded), accumulate = any (every
# shadow ray is accumulated), N = closest + any, closest ≥ camera rays, every stage's
# Mrays/s positive (so its device time is), shares adding up to 100 %; the area light casts
# more shadow rays than the point light at the same size. With DEVICES (a list, e.g. 0,1) the
# frames are shared: each block ends with one line
#   tiles: device 0 (NAME) P% in N batches, T ms; device 1 (NAME) …
# naming as many devices as the list, whose shares add up to 100 %.
set -uo pipefail
source "$(dirname "$0")/lib.sh"
zrak=$1; scene=$2; sizes=$3; depth=$4; devices=${5:-}
device_args=()
expect_devices=1
if [ -n "$devices" ]; then
  device_args=(--device "$devices")
  expect_devices=$(awk -F, '{ print NF }' <<<"$devices")
fi

out=$("$zrak" bench --scene "$scene" --sizes "$sizes" --depth "$depth" --runs 1 "${device_args[@]}" 2>&1) ||
  fail "zrak bench --scene exited $?: $out"
echo "$out"

awk -v sizes="$sizes" -v depth="$depth" -v devices="$expect_devices" '
  function bad(msg) { print "FAIL: " msg; failed = 1; exit 1 }
  function num(x) { return x ~ /^[0-9]*\.?[0-9]+([eE][-+]?[0-9]+)?$/ }
  function near(a, b, rel, abs_) { d = a - b; if (d < 0) d = -d; return d <= abs_ + rel * (b < 0 ? -b : b) }
  function end_block() {
    if (!open_block) return
    if (stages != 6) bad(block ": " stages " stage rows, expected 6")
    if (rays["generate_camera_rays"] != size * size * spp) bad(block ": " rays["generate_camera_rays"] " camera rays, expected " size * size * spp)
    if (rays["resolve"] != size * size) bad(block ": resolve of " rays["resolve"] " pixels, expected " size * size)
    if (rays["shade_surface"] != rays["intersect_closest"]) bad(block ": shade_surface and intersect_closest see different rays")
    if (rays["accumulate"] != rays["intersect_any"]) bad(block ": accumulate and intersect_any see different rays")
    if (rays["intersect_closest"] < rays["generate_camera_rays"]) bad(block ": fewer closest-hit rays than camera rays")
    if (rays["intersect_closest"] + rays["intersect_any"] != total_rays) bad(block ": " total_rays " rays in all, the stages add up to " rays["intersect_closest"] + rays["intersect_any"])
    if (!near(share, 100, 0, 0.5)) bad(block ": the shares add up to " share "%")
    if (devices > 1 && tiles != 1) bad(block ": " tiles " tiles lines, expected one")
    shadow[config, size] = rays["intersect_any"]
    blocks++; open_block = 0
  }
  NR == 1 { if ($0 !~ /^zrak bench --scene .* median of 1 runs after a warm-up$/) bad("first line: " $0); next }
  /^[0-9]+×[0-9]+, / {
    end_block()
    block = $0
    if (!match($0, /^[0-9]+×[0-9]+, [^:]+, depth [0-9]+: frame [0-9.]+ ±[0-9.]+% ms \([0-9.]+ FPS\), [0-9.]+ Mrays\/s over the frame \([0-9]+ rays\)$/))
      bad("block header: " $0)
    split($1, s, "×"); size = s[1] + 0; if (s[2] + 0 != size || $1 != s[1] "×" s[1] ",") bad("not square: " $0)
    config = substr($0, index($0, ", ") + 2); config = substr(config, 1, index(config, ", depth ") - 1)
    d = substr($0, index($0, ", depth ") + 8) + 0
    if (d != depth) bad("depth " d ", expected " depth ": " $0)
    rest = substr($0, index($0, ": frame ") + 8); frame_ms = rest + 0
    rest = substr(rest, index(rest, "(") + 1); fps = rest + 0
    rest = substr(rest, index(rest, "), ") + 3); mrays = rest + 0
    rest = substr(rest, index(rest, "(") + 1); total_rays = rest + 0
    if (!(frame_ms > 0) || !(fps > 0)) bad("frame time and FPS must be positive: " $0)
    if (!near(fps, 1000 / frame_ms, 0.03, 0.01)) bad(fps " FPS is not 1000 / " frame_ms " ms: " $0)
    if (!near(mrays, total_rays / frame_ms / 1000, 0.03, 0.011)) bad(mrays " Mrays/s is not " total_rays " rays / " frame_ms " ms: " $0)
    spp = config ~ /4x anti-aliasing/ ? 4 : 1
    order[++headers] = config "@" size
    stages = 0; share = 0; tiles = 0; delete rays; open_block = 1; expect_table_head = 1
    next
  }
  open_block && expect_table_head {
    got = $1; for (i = 2; i <= NF; i++) got = got " " $i
    if (got != "stage device ms rays Mrays/s share") bad(block ": stage table header \"" got "\"")
    expect_table_head = 0; next
  }
  open_block && /^  [a-z_]+ / {
    split("generate_camera_rays intersect_closest shade_surface intersect_any accumulate resolve", names, " ")
    stages++
    if ($1 != names[stages]) bad(block ": stage " stages " is " $1 ", expected " names[stages])
    if (NF != 6 || !num($2) || $3 !~ /^±[0-9.]+%$/ || $4 !~ /^[0-9]+$/ || !num($5) || $6 !~ /^[0-9.]+%$/) bad("stage row: " $0)
    if (!($5 > 0)) bad(block ": " $1 " has no device time (Mrays/s " $5 ")")
    rays[$1] = $4 + 0; share += substr($6, 1, length($6) - 1)
    next
  }
  open_block && devices > 1 && /^  tiles: / {
    n = split(substr($0, 10), part, "; ")
    if (n != devices) bad(block ": " n " devices in the tiles line, expected " devices ": " $0)
    percent = 0
    for (i = 1; i <= n; i++) {
      if (part[i] !~ /^device [0-9]+ \([^)]*\) [0-9.]+% in [0-9]+ batch(es)?, [0-9.]+ ms$/) bad("a share: " part[i])
      p = part[i]; sub(/.*\) /, "", p); percent += p + 0
    }
    if (!near(percent, 100, 0, 0.2)) bad(block ": the shares of the devices add up to " percent "%")
    tiles++
    next
  }
  /^\(/ { bad("a configuration skipped: " $0) }
  /^$/ { next }
  { bad("an unexpected line: " $0) }
  END {
    if (failed) exit 1
    end_block()
    if (failed) exit 1
    n = split(sizes, want_sizes, ",")
    split("point light|area light, 16 samples|point light, 4x anti-aliasing", configs, "|")
    k = 0
    for (c = 1; c <= 3; c++) for (j = 1; j <= n; j++) {
      k++
      if (order[k] != configs[c] "@" want_sizes[j]) { print "FAIL: block " k " is " order[k] ", expected " configs[c] "@" want_sizes[j]; exit 1 }
    }
    if (headers != 3 * n) { print "FAIL: " headers " blocks, expected " 3 * n; exit 1 }
    for (j = 1; j <= n; j++)
      if (!(shadow["area light, 16 samples", want_sizes[j] + 0] > shadow["point light", want_sizes[j] + 0])) {
        print "FAIL: at " want_sizes[j] "², the area light casts no more shadow rays than the point light"; exit 1
      }
    print "PASS: " blocks " blocks (3 configurations × " n " sizes) parsed and consistent"
  }' <<<"$out"
