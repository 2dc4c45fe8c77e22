#!/usr/bin/env bash
# make_bad_rays.sh DIR: RAYS.bin files that `zrak trace` must refuse, one ray each.
set -euo pipefail
dir=$1; mkdir -p "$dir"
f0='\x00\x00\x00\x00'; f1='\x00\x00\x80\x3f'; fm1='\x00\x00\x80\xbf'; finf='\x00\x00\x80\x7f'
fninf='\x00\x00\x80\xff'; fnan='\x00\x00\xc0\x7f'; fm100='\x00\x00\xc8\xc2'
printf "$f0$f0$f1$f0$f0$f0$fnan$finf" > "$dir/nan_direction.bin"
printf "$f0$f0$f1$fm100$f0$f0$fm1$finf" > "$dir/negative_tmin.bin"
printf "$f0$f0$f1$f0$f0$f0$fm1$fninf" > "$dir/minus_inf_tmax.bin"
