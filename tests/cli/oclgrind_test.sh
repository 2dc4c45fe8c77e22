#!/usr/bin/env bash
# oclgrind_test.sh ZRAK ICD OUT WIDTH KIND ARGS…: zrak on Oclgrind, the strict simulated OpenCL
# device (docs/architecture.md, "Any OpenCL device"), with its checks for out-of-bounds
# accesses, data races and uninitialised values on. Runs `zrak ARGS --device Oclgrind` at
# packet width WIDTH (1: the GPU path, 16: the CPU packets) with its output at @OUT@, and fails
# when Oclgrind reports anything (the report is printed), when zrak fails, or when the output
# differs from the same command's on PoCL: KIND "image" (a PFM) allows 1e-4 per channel (Oclgrind's
# exp2, log2, sin, cos and sqrt come from the host's maths library, PoCL's from its own),
# KIND "hits" none at all (ray queries use + − × ÷ only, exact on both).
# ICD: Oclgrind's ICD library; it is registered for this process alone (OCL_ICD_VENDORS).
# Oclgrind 21.10 needs -cl-opt-disable (it rejects an intrinsic clang's optimiser emits); zrak
# does not cache programs for it (host/cl/program.cpp).
set -uo pipefail
source "$(dirname "$0")/lib.sh"
zrak=$1 icd=$2 out=$3 width=$4 kind=$5
shift 5
[ -f "$icd" ] || fail "Oclgrind's ICD library $icd is missing: install Debian's oclgrind (tools/install-deps.sh)"
rm -rf "$out" && mkdir -p "$out/vendors" || fail "cannot make $out"
echo "$icd" > "$out/vendors/oclgrind.icd"
ext=pfm
[ "$kind" = hits ] && ext=bin
# @RAYS@: rays made by tests/data/oclgrind/make_rays.py (for `zrak trace`).
python3 "$(dirname "$0")/../data/oclgrind/make_rays.py" "$out/rays.bin" || fail "cannot make rays"
args_for() {
  local a r=()
  for a in "${@:2}"; do a=${a//@OUT@/$1}; r+=("${a//@RAYS@/$out/rays.bin}"); done
  printf '%s\0' "${r[@]}"
}
mapfile -d '' grind_args < <(args_for "$out/oclgrind.$ext" "$@")
mapfile -d '' pocl_args < <(args_for "$out/pocl.$ext" "$@")

start=$(date +%s)
OCL_ICD_VENDORS=$out/vendors ZRAK_NO_CACHE=1 ZRAK_PACKET_WIDTH=$width OCLGRIND_BUILD_OPTIONS=-cl-opt-disable \
  OCLGRIND_DATA_RACES=1 OCLGRIND_UNINITIALIZED=1 OCLGRIND_LOG=$out/oclgrind.log \
  "$zrak" "${grind_args[@]}" --device Oclgrind >"$out/zrak.log" 2>&1
rc=$?
cat "$out/zrak.log"
if [ -s "$out/oclgrind.log" ]; then
  echo "--- Oclgrind's reports ($(grep -c -E '^[A-Z]' "$out/oclgrind.log") lines starting one; the first 80 lines):"
  head -80 "$out/oclgrind.log"
  fail "Oclgrind reported problems (width $width)"
fi
[ "$rc" -eq 0 ] || fail "zrak exited $rc on Oclgrind"
grep -q "Oclgrind" "$out/zrak.log" || [ "$kind" = hits ] || fail "zrak did not say it ran on Oclgrind"
echo "Oclgrind: no reports, $(( $(date +%s) - start )) s"

ZRAK_PACKET_WIDTH=$width "$zrak" "${pocl_args[@]}" >"$out/pocl.log" 2>&1 || { cat "$out/pocl.log"; fail "zrak failed on PoCL"; }
if [ "$kind" = hits ]; then
  cmp "$out/oclgrind.bin" "$out/pocl.bin" || fail "Oclgrind's hits differ from PoCL's"
  echo "PASS: width $width, no Oclgrind report, hits the same bit for bit as PoCL's"
else
  # PFM: "PF", width height, scale (negative: little-endian), then float RGB rows.
  max=$(python3 - "$out/oclgrind.pfm" "$out/pocl.pfm" <<'PY'
import struct, sys
def read(path):
    data = open(path, 'rb').read()
    parts = data.split(b'\n', 3)
    w, h = map(int, parts[1].split())
    endian = '<' if float(parts[2]) < 0 else '>'
    return (w, h), struct.unpack(endian + '%df' % (3 * w * h), parts[3][:12 * w * h])
(sa, a), (sb, b) = read(sys.argv[1]), read(sys.argv[2])
if sa != sb: sys.exit('sizes differ: %s and %s' % (sa, sb))
print(max(abs(x - y) for x, y in zip(a, b)))
PY
) || fail "cannot compare the images: $max"
  awk -v m="$max" 'BEGIN { exit !(m <= 1e-4) }' || fail "Oclgrind's image differs from PoCL's by $max (> 1e-4)"
  echo "PASS: width $width, no Oclgrind report, image within $max of PoCL's"
fi
