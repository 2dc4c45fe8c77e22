#!/usr/bin/env bash
# trace_roundtrip.sh ZRAK DIR: `zrak trace` on one triangle, byte for byte against hits worked
# out by hand. Triangle (0,0,0) (1,0,0) (0,1,0); ray 0 comes down z through (0.25, 0.25):
# t = 1, u = v = 0.25; ray 1 passes beside it: a miss (t = tmax = inf, id 0xFFFFFFFF).
set -euo pipefail
zrak=$1; dir=$2
mkdir -p "$dir"
f0='\x00\x00\x00\x00'; f025='\x00\x00\x80\x3e'; f1='\x00\x00\x80\x3f'; fm1='\x00\x00\x80\xbf'
f2='\x00\x00\x00\x40'; finf='\x00\x00\x80\x7f'; miss='\xff\xff\xff\xff'
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n' > "$dir/tri.obj"
printf "$f025$f025$f1$f0$f0$f0$fm1$finf" > "$dir/rays.bin"
printf "$f2$f2$f1$f0$f0$f0$fm1$finf" >> "$dir/rays.bin"
printf "$f1$f0$f025$f025$finf$miss$f0$f0" > "$dir/expected_hits.bin"
printf '\x01\x00\x00\x00\x00\x00\x00\x00' > "$dir/expected_any.bin"
"$zrak" trace --mesh "$dir/tri.obj" --rays "$dir/rays.bin" --out "$dir/hits.bin"
"$zrak" trace --mesh "$dir/tri.obj" --rays "$dir/rays.bin" --out "$dir/any.bin" --any
cmp "$dir/hits.bin" "$dir/expected_hits.bin"
cmp "$dir/any.bin" "$dir/expected_any.bin"
echo "trace round trip: hits and occlusion as worked out by hand"
