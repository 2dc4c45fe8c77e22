#!/usr/bin/env bash
# oclgrind_planted_test.sh ZRAK ICD OUT: the Oclgrind tests can fail. A copy of the kernels
# whose clear_sums zeroes nothing (every pixel sum then starts uninitialised, as clEnqueueFillBuffer
# left them in Oclgrind's eyes) must make oclgrind_test.sh fail with Oclgrind's report, and the
# unchanged kernels must not.
set -uo pipefail
source "$(dirname "$0")/lib.sh"
zrak=$1 icd=$2 out=$3
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
rm -rf "$out" && mkdir -p "$out" || fail "cannot make $out"
cp -r "$root/kernels" "$out/kernels"
python3 - "$out/kernels/stages/accumulate.cl" <<'PY' || fail "cannot plant the defect"
import sys
p = sys.argv[1]; s = open(p).read()
old = "if (i < n) sums[i] = 0;"
assert old in s, "clear_sums changed: update this test"
open(p, 'w').write(s.replace(old, "/* planted: nothing zeroed */"))
PY
scene=$root/tests/data/oclgrind/features.json
log=$(ZRAK_KERNEL_DIR=$out/kernels bash "$here/oclgrind_test.sh" "$zrak" "$icd" "$out/planted" 1 image \
  render "$scene" --size 2x2 --depth 0 -o @OUT@ 2>&1)
rc=$?
[ "$rc" -ne 0 ] || { echo "$log"; fail "a planted uninitialised read passed the Oclgrind test"; }
grep -q "Oclgrind reported problems" <<<"$log" || { echo "$log"; fail "it failed, but not on Oclgrind's report"; }
grep -q "Uninitialized value" <<<"$log" || { echo "$log"; fail "the report does not show Oclgrind's finding"; }
echo "planted: failed as it must ($(grep -c '^Uninitialized value' <<<"$log") reports shown)"
bash "$here/oclgrind_test.sh" "$zrak" "$icd" "$out/clean" 1 image render "$scene" --size 2x2 --depth 0 -o @OUT@ \
  >"$out/clean.log" 2>&1 || { cat "$out/clean.log"; fail "the unchanged kernels fail the same check"; }
echo "PASS: a planted uninitialised read fails the Oclgrind test; the real kernels pass it"
