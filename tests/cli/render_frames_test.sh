#!/usr/bin/env bash
# render_frames_test.sh ZRAK SCENE DIR: `zrak render SCENE --frames 0:3 -o DIR/frame_%04d.png
# --size 20x12` on an animated scene (tools/zrak/animate.cpp), then its files opened: exactly
# DIR/frame_0000.png … frame_0003.png, PNGs of 20 × 12 (width first), real pictures, and
# consecutive frames different images (the scene moves).
set -uo pipefail
source "$(dirname "$0")/lib.sh"
zrak=$1; scene=$2; dir=$3
w=20; h=12
rm -rf "$dir"

out=$("$zrak" render "$scene" --frames 0:3 -o "$dir/frame_%04d.png" --size ${w}x$h 2>&1) ||
  fail "zrak render --frames exited $?: $out"
echo "$out"
grep -q "frames 0:3 of [0-9]* .*, ${w}x$h on " <<<"$out" || fail "the summary does not say frames 0:3 at ${w}x$h"
grep -q "^  4 frames in " <<<"$out" || fail "the summary does not count 4 frames"

files=$(cd "$dir" && ls)
[ "$files" = "$(printf 'frame_%04d.png\n' 0 1 2 3)" ] || fail "$dir holds: $files"
prev=
for f in 0 1 2 3; do
  png=$(printf '%s/frame_%04d.png' "$dir" $f)
  expect_png "$png" $w $h
  expect_picture "$png"
  sum=$(md5sum <"$png")
  [ "$sum" != "$prev" ] || fail "frame $f is the same image as frame $((f - 1))"
  prev=$sum
done
echo "PASS: 4 frames of ${w}x$h, each a picture, each different from the one before"
