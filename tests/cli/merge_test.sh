#!/usr/bin/env bash
# merge_test.sh ZRAK SCENE DIR: a still's samples in slices (`zrak render --samples A:B --sums`)
# merged by `zrak merge` are the one-process render bit for bit:
# - SCENE at 32x24, 8 spp (jittered pixels, 16 area-light samples each), seed 5, as one PFM;
# - the same as slices 0:1 (one sample, jittered as the 8-sample render jitters it), 1:4 and
#   4:8, merged in the order 4:8, 0:1, 1:4: the PFM's bytes are the one-process render's;
#   an EXR through OpenImageIO too (zrak compare: 0 pixels differing);
# - one slice 0:8 merges to the same; a slice's own image (-o beside --sums) is not the
#   whole render's (the slices really hold different samples).
set -uo pipefail
source "$(dirname "$0")/lib.sh"
zrak=$1; scene=$2; dir=$3
rm -rf "$dir"
mkdir -p "$dir"
common=(--size 32x24 --spp 8 --seed 5)

"$zrak" render "$scene" "${common[@]}" -o "$dir/full.pfm" >/dev/null || fail "the one-process render failed"
"$zrak" render "$scene" "${common[@]}" -o "$dir/full.exr" >/dev/null || fail "the one-process EXR failed"
for s in 0:1 1:4 4:8 0:8; do
  out=$("$zrak" render "$scene" "${common[@]}" --samples $s --sums "$dir/s${s/:/_}.zsum" 2>&1) ||
    fail "render --samples $s failed: $out"
  grep -q "samples $s of 8" <<<"$out" || fail "render --samples $s does not say 'samples $s of 8': $out"
done
"$zrak" render "$scene" "${common[@]}" --samples 1:4 --sums "$dir/again.zsum" -o "$dir/slice1_4.pfm" >/dev/null ||
  fail "render --samples 1:4 --sums -o failed"
cmp -s "$dir/again.zsum" "$dir/s1_4.zsum" || fail "two renders of samples 1:4 wrote different .zsum files"
if cmp -s "$dir/slice1_4.pfm" "$dir/full.pfm"; then fail "samples 1:4 alone give the whole render's image"; fi

out=$("$zrak" merge "$dir/s4_8.zsum" "$dir/s0_1.zsum" "$dir/s1_4.zsum" -o "$dir/merged.pfm" 2>&1) ||
  fail "zrak merge failed: $out"
echo "$out"
grep -q "3 slices, 32x24, 8 samples per pixel, seed 5" <<<"$out" || fail "merge's summary is not '3 slices, 32x24, 8 samples per pixel, seed 5'"
cmp "$dir/merged.pfm" "$dir/full.pfm" || fail "the merged PFM differs from the one-process render"
"$zrak" merge "$dir/s0_8.zsum" -o "$dir/one.pfm" >/dev/null || fail "merge of the one slice 0:8 failed"
cmp "$dir/one.pfm" "$dir/full.pfm" || fail "the slice 0:8 merged differs from the one-process render"
"$zrak" merge "$dir/s0_1.zsum" "$dir/s1_4.zsum" "$dir/s4_8.zsum" -o "$dir/merged.exr" >/dev/null || fail "merge to EXR failed"
out=$("$zrak" compare "$dir/merged.exr" "$dir/full.exr") || fail "zrak compare failed: $out"
grep -q "pixels differing: 0 of 768" <<<"$out" || fail "the merged EXR differs from the one-process EXR: $out"
echo "ok: 3 slices merged = the one-process render, bit for bit (PFM bytes, EXR values)"
