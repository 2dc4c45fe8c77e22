#!/usr/bin/env bash
# multi_device_test.sh ZRAK TERRAIN SCENE CHARACTER DIR: one frame on two devices (CTest runs
# it under POCL_DEVICES="pthread pthread": two PoCL CPU devices, 0 and 1), against one.
# - zrak render SCENE --device 0,1, --device all and --device 0: the PNGs are equal byte for
#   byte and the EXRs' float pixels bit for bit (oiiotool --hash: an EXR's bytes also hold
#   the time it was written); the two-device run prints a line
#     tiles: device 0 (NAME) P% in N batches, T ms; device 1 (NAME) P% in N batches, T ms
#   whose shares add up to 100 % and whose batches add up to the frame's;
# - zrak render CHARACTER --frames 0:2 on 0,1 and on 0: every frame's PNG equal byte for byte;
# - the demo TERRAIN headless, 4 frames, on 0,1 and on 0: every frame's PNG equal byte for
#   byte, and its "tiles:" line names both devices.
set -uo pipefail
source "$(dirname "$0")/lib.sh"
zrak=$1; terrain=$2; scene=$3; character=$4; dir=$5
rm -rf "$dir"; mkdir -p "$dir"

devices=$("$zrak" devices) || fail "zrak devices: $devices"
[ "$(grep -c '^  [0-9]*: ' <<<"$devices")" -ge 2 ] || fail "fewer than two devices (is POCL_DEVICES set?): $devices"

render() {  # render DEVICE NAME: SCENE at 96² into DIR/NAME.png and DIR/NAME.exr
  local out
  out=$("$zrak" render "$scene" -o "$dir/$2.png" --size 96 --spp 1 --area-samples 2 --device "$1" 2>&1) ||
    fail "zrak render --device $1 exited $?: $out"
  "$zrak" render "$scene" -o "$dir/$2.exr" --size 96 --spp 1 --area-samples 2 --device "$1" >/dev/null 2>&1 ||
    fail "zrak render --device $1 to EXR failed"
  printf '%s\n' "$out"
}
hash_of() { oiiotool --hash "$1" | awk '/SHA-1:/ { print $2 }'; }

two=$(render 0,1 two) || exit 1
echo "$two"
render 0 one >/dev/null || exit 1
render all every >/dev/null || exit 1
cmp "$dir/one.png" "$dir/two.png" || fail "--device 0,1 and --device 0 wrote different PNGs"
cmp "$dir/one.png" "$dir/every.png" || fail "--device all and --device 0 wrote different PNGs"
one_hash=$(hash_of "$dir/one.exr")
[ -n "$one_hash" ] || fail "oiiotool --hash gave nothing for $dir/one.exr"
[ "$(hash_of "$dir/two.exr")" = "$one_hash" ] || fail "--device 0,1 and --device 0: the EXRs' pixels differ"
[ "$(hash_of "$dir/every.exr")" = "$one_hash" ] || fail "--device all and --device 0: the EXRs' pixels differ"

grep -q "^zrak render: .* on 0: .*, 1: " <<<"$two" || fail "the devices are not named: $two"
tiles=$(grep "^  tiles: " <<<"$two") || fail "no 'tiles:' line"
batches=$(sed -n 's/.* in \([0-9]*\) batch\(es\)\?, [0-9]* shading chunk.*/\1/p' <<<"$two")
awk -v batches="$batches" '{
  n = split($0, part, "; ")
  if (n != 2) { print "FAIL: " n " devices in: " $0; exit 1 }
  for (i = 1; i <= n; i++) {
    if (!match(part[i], /device [0-9]+ \([^)]*\) [0-9.]+% in [0-9]+ batch(es)?, [0-9.]+ ms$/)) {
      print "FAIL: a share is not DEVICE (NAME) P% in N batches, T ms: " part[i]; exit 1
    }
    s = part[i]; sub(/.*\) /, "", s); share += s + 0
    b = s; sub(/.*% in /, "", b); got += b + 0
  }
  if (share < 99.8 || share > 100.2) { print "FAIL: the shares add up to " share "%: " $0; exit 1 }
  if (got != batches + 0) { print "FAIL: the devices took " got " batches, the frame had " batches; exit 1 }
}' <<<"$tiles" || fail "the tiles line: $tiles"

for d in 0,1 0; do
  out=$("$zrak" render "$character" --frames 0:2 -o "$dir/frames-$d/f_%02d.png" --size 48 --device "$d" 2>&1) ||
    fail "zrak render --frames on $d exited $?: $out"
done
for f in 00 01 02; do
  cmp "$dir/frames-0/f_$f.png" "$dir/frames-0,1/f_$f.png" || fail "frame $f differs between --device 0,1 and 0"
done

for d in 0,1 0; do
  out=$("$terrain" --headless --frames 4 --size 64x48 --out "$dir/terrain-$d" --device "$d" 2>&1) ||
    fail "the terrain demo on $d exited $?: $out"
  [ "$d" = 0,1 ] && { grep -q "^  tiles: device 0 [0-9.]*%, device 1 [0-9.]*% of the camera rays$" <<<"$out" ||
    fail "the demo's tiles line: $out"; }
done
for f in 0000 0001 0002 0003; do
  cmp "$dir/terrain-0/frame_$f.png" "$dir/terrain-0,1/frame_$f.png" || fail "terrain frame $f differs between 0,1 and 0"
done
echo "PASS: one frame on two devices is the one-device frame (render, --frames, the terrain demo)"
