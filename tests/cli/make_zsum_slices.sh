#!/usr/bin/env bash
# make_zsum_slices.sh ZRAK SCENE OTHER_SCENE DIR: the .zsum slices the `zrak merge` refusal
# tests (tests/cli/farm.cmake) read: SCENE at 16x16 with 4 spp as 0:2, 2:4, 1:3, 3:4; the
# same slice 2:4 of OTHER_SCENE, at 16x8, with seed 9, and of an 8-sample render; a
# truncated copy and one with a flipped payload byte.
set -euo pipefail
zrak=$1; scene=$2; other=$3; dir=$4
rm -rf "$dir"
mkdir -p "$dir"
r() { "$zrak" render "$1" --spp "$2" --samples "$3" --sums "$dir/$4" "${@:5}" >/dev/null; }
r "$scene" 4 0:2 a0_2.zsum --size 16x16
r "$scene" 4 2:4 a2_4.zsum --size 16x16
r "$scene" 4 1:3 a1_3.zsum --size 16x16
r "$scene" 4 3:4 a3_4.zsum --size 16x16
r "$other" 4 2:4 other2_4.zsum --size 16x16
r "$scene" 4 2:4 size2_4.zsum --size 16x8
r "$scene" 4 2:4 seed2_4.zsum --size 16x16 --seed 9
r "$scene" 8 2:4 spp8_2_4.zsum --size 16x16
head -c 1000 "$dir/a2_4.zsum" >"$dir/truncated.zsum"
cp "$dir/a2_4.zsum" "$dir/corrupt.zsum"
byte=$(od -A n -t u1 -j 3000 -N 1 "$dir/corrupt.zsum" | tr -d ' ')
printf "\\x$(printf %02x $((255 - byte)))" | dd of="$dir/corrupt.zsum" bs=1 seek=3000 conv=notrunc status=none
echo "slices in $dir"
