#!/usr/bin/env bash
# compare_test.sh ZRAK SCENE DIR: `zrak compare A B` on renders of SCENE. An image against
# itself differs nowhere; against a render with another seed it names its largest difference,
# the pixel where it is and how many pixels differ, and exits 0; images of different sizes and
# a file that is no image are one error and exit 1. The renders are PFM (float, exact), which
# zrak writes and reads without OpenImageIO: neither the render nor the compare loads it.
set -uo pipefail
source "$(dirname "$0")/lib.sh"
zrak=$1
scene=$2
dir=$3
rm -rf "$dir"
mkdir -p "$dir"

render() {  # render OUT SIZE ARGS…
  local out=$1 size=$2
  shift 2
  LD_DEBUG=files "$zrak" render "$scene" -o "$dir/$out" --size "$size" "$@" >"$dir/$out.log" 2>&1 ||
    fail "render to $out exited $?: $(tail -5 "$dir/$out.log")"
  if grep -q 'file=libOpenImageIO' "$dir/$out.log"; then fail "a PFM render loaded OpenImageIO"; fi
}
render a.pfm 16x16 --spp 2
render b.pfm 16x16 --spp 2 --seed 7
render small.pfm 8x8

# The file's own header: PFM, colour, 16 × 16, little-endian.
[ "$(head -c 14 "$dir/a.pfm" | tr '\n' '|')" = "PF|16 16|-1.0|" ] ||
  fail "a.pfm does not start with a PFM header: $(head -c 14 "$dir/a.pfm" | od -c)"
[ "$(stat -c %s "$dir/a.pfm")" = $((14 + 16 * 16 * 12)) ] || fail "a.pfm is $(stat -c %s "$dir/a.pfm") bytes, not 14 + 16·16·12"

out=$(LD_DEBUG=files "$zrak" compare "$dir/a.pfm" "$dir/a.pfm" 2>"$dir/same.ld") || fail "compare a a exited $?: $out"
echo "$out"
if grep -q 'file=libOpenImageIO' "$dir/same.ld"; then fail "comparing PFMs loaded OpenImageIO"; fi
grep -q '^  largest difference: 0 (R 0, G 0, B 0)$' <<<"$out" || fail "an image differs from itself: $out"
grep -q '^  pixels differing: 0 of 256 (0.000 %)' <<<"$out" || fail "pixels of an image differ from itself: $out"

out=$("$zrak" compare "$dir/a.pfm" "$dir/b.pfm" 2>&1) || fail "compare a b exited $?: $out"
echo "$out"
largest=$(sed -n 's/^  largest difference: \([^ ]*\) (R .* at pixel ([0-9]*, [0-9]*): .* vs .*$/\1/p' <<<"$out")
is_positive "$largest" || fail "no positive largest difference with its pixel for another seed: $out"
differing=$(sed -n 's/^  pixels differing: \([0-9]*\) of 256 .*/\1/p' <<<"$out")
[ -n "$differing" ] && [ "$differing" -gt 0 ] && [ "$differing" -le 256 ] || fail "pixels differing not in 1..256: $out"
grep -Eq '^  mean difference: [0-9.e+-]+ per channel value$' <<<"$out" || fail "no mean difference: $out"

out=$("$zrak" compare "$dir/a.pfm" "$dir/small.pfm" 2>&1) && fail "images of different sizes compared: $out"
grep -q 'a.pfm is 16x16, .*small.pfm is 8x8: images of different sizes do not compare' <<<"$out" ||
  fail "the size error does not name both sizes: $out"
echo "not an image" >"$dir/text.pfm"
out=$("$zrak" compare "$dir/a.pfm" "$dir/text.pfm" 2>&1) && fail "a text file compared: $out"
grep -q 'text.pfm: cannot read image: not a PFM file' <<<"$out" || fail "the unreadable file is not named: $out"
[ "$(wc -l <<<"$out")" = 1 ] || fail "more than one line of error: $out"
echo "PASS: zrak compare: 0 against itself, the largest difference and the pixels for another seed, errors named"
