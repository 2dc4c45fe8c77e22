#!/usr/bin/env bash
# gpu_check_test.sh REPO BUILD DIR: tools/gpu-check.sh here, where there is no GPU.
#   --bundle --quick: the bundle is under 60 MiB, names the glibc it needs, and carries neither
#     glibc's libraries nor OpenImageIO;
#   --run --quick --device PoCL --bundled-cxx: every step ok, each bundled program's
#     libraries from the bundle (LD_DEBUG=libs; libstdc++ too), OpenImageIO never loaded, and
#     the showcase as rendered here equal to the bundle's reference pixel for pixel (the same
#     device and settings);
#   --run without --device: this machine's own libstdc++ taken (it is the bundle's), a stand-in
#     for NVIDIA's OpenCL library registered in OUT/vendors, "no GPU", exit 2;
#   --run --device no-such-device: the steps fail, the rest still run, exit 1;
#   the unpacked bundle's zrak lists the PoCL device from an empty directory with an empty
#   environment and LD_LIBRARY_PATH pointing only into the bundle.
set -uo pipefail
source "$(dirname "$0")/lib.sh"
repo=$1
build=$2
dir=$3
rm -rf "$dir"
mkdir -p "$dir"
bundle=$dir/bundle
pocl="portable computing language"

bash "$repo/tools/gpu-check.sh" --bundle "$bundle" --build "$build" --quick >"$dir/bundle.log" 2>&1 ||
  fail "--bundle exited $?: $(tail -20 "$dir/bundle.log")"
cat "$dir/bundle.log"
bytes=$(du -sb "$bundle" | cut -f1)
[ "$bytes" -lt $((60 * 1024 * 1024)) ] || fail "the bundle is $bytes bytes, not under 60 MiB"
for f in gpu-check.sh MANIFEST.txt payload.tar.gz; do [ -s "$bundle/$f" ] || fail "the bundle has no $f"; done
grep -Eq '^needs on the target: Linux x86-64, glibc 2\.[0-9]+ or newer' "$bundle/MANIFEST.txt" ||
  fail "MANIFEST.txt names no glibc version: $(cat "$bundle/MANIFEST.txt")"
contents=$(tar -tzf "$bundle/payload.tar.gz") || fail "payload.tar.gz does not list"
for f in bin/zrak bin/zrak-import bin/zrak_cl_tests bin/clinfo lib/libOpenCL.so.1 lib/cxx/libstdc++.so.6 \
  reference/showcase-pocl.pfm data/scenes/showcase/showcase.json data/scenes/bunny/bun_zipper.ply \
  data/tests/data/dragon/dragon_vrip_res2.ply data/kernels/zrak.cl; do
  grep -qx "$f" <<<"$contents" || fail "the payload lacks $f"
done
if grep -E '^lib/(cxx/)?(libc|libm|libpthread|libdl|librt|ld-linux[^/]*)\.so|libOpenImageIO|libzrak_oiio' <<<"$contents"; then
  fail "the payload carries glibc's libraries or OpenImageIO (above)"
fi

# The run on PoCL, every process's loaded libraries recorded (one file per process).
mkdir -p "$dir/ld"
LD_DEBUG=libs LD_DEBUG_OUTPUT=$dir/ld/p bash "$bundle/gpu-check.sh" --run "$bundle" --quick --device "$pocl" \
  --bundled-cxx --out "$dir/results" >"$dir/run.log" 2>&1
rc=$?
cat "$dir/run.log"
[ $rc = 0 ] || fail "--run --quick --device PoCL exited $rc"
summary=$dir/results/summary.txt
[ -s "$summary" ] || fail "no summary.txt"
for s in unpack system opencl-icd clinfo devices cl-tests bench-mesh-bunny bench-mesh-dragon bench-demos showcase compare; do
  grep -Eq "^  $s +ok +[0-9.]+$" "$summary" || fail "step $s is not ok in the summary: $(cat "$summary")"
done
grep -q '^== summary: device [0-9]*: .*\[CPU\]$' "$summary" || fail "the summary names no device: $(head -3 "$summary")"
grep -q '^  0 of 11 steps failed' "$summary" || fail "not 0 of 11 steps failed: $(tail -1 "$summary")"
grep -q 'Platform Name *Portable Computing Language' "$dir/run.log" || fail "no clinfo summary in the run's output"
grep -Eq 'test cases: [0-9]+ \| [0-9]+ passed|All tests passed' "$dir/run.log" || fail "no [cl] test result in the run's output"
grep -q 'largest difference: 0 (R 0, G 0, B 0)$' "$dir/run.log" ||
  fail "the showcase rendered on PoCL again differs from the bundle's reference (same device and settings)"
expect_png "$bundle/reference/showcase-pocl.png" 64 64

# Each bundled program as the dynamic loader links it with the bundle's directories: every
# library from the bundle but glibc's own. (ldd's own way: LD_TRACE_LOADED_OBJECTS.)
for program in "$bundle"/bin/*; do
  trace=$(env LD_LIBRARY_PATH="$bundle/lib:$bundle/lib/cxx" LD_TRACE_LOADED_OBJECTS=1 "$program" 2>&1) ||
    fail "$program does not link: $trace"
  outside=$(awk -v b="$bundle/lib/" '$2 == "=>" && index($3, b) != 1 { print $1, $3 }' <<<"$trace" |
    grep -Ev '^(linux-vdso|libc|libm|libpthread|libdl|librt|libresolv)\.so' || true)
  [ -z "$outside" ] || fail "$(basename "$program") takes libraries from outside the bundle: $outside"
done
# In the run (every process's loaded libraries recorded, one file per process): the bundled
# programs took the bundle's OpenCL loader, and nothing loaded OpenImageIO.
opencl_loads=$(cat "$dir"/ld/p.* | grep -c "calling init: $bundle/lib/libOpenCL.so.1$")
[ "$opencl_loads" -ge 8 ] || fail "only $opencl_loads processes loaded the bundle's libOpenCL.so.1"
if grep -Eq 'calling init: .*(libOpenImageIO|libzrak_oiio)' "$dir"/ld/p.*; then
  fail "a process of the run loaded OpenImageIO: $(grep -El 'calling init: .*(libOpenImageIO|libzrak_oiio)' "$dir"/ld/p.*)"
fi
grep -q "calling init: $bundle/lib/cxx/libstdc++.so.6$" "$dir"/ld/p.* || fail "no process took the bundle's libstdc++ (--bundled-cxx)"

# Without --device, no GPU here: said, and exit 2. A stand-in for NVIDIA's library (a file of
# that name, which the ICD loader then fails to open) is registered in OUT/vendors beside a
# copy of PoCL's ICD file, through which PoCL is still listed.
mkdir -p "$dir/fake-nvidia"
echo "not a library" >"$dir/fake-nvidia/libnvidia-opencl.so.1"
out=$(GPU_CHECK_NVIDIA_DIRS=$dir/fake-nvidia bash "$bundle/gpu-check.sh" --run "$bundle" --quick --out "$dir/no-gpu" 2>&1)
rc=$?
[ $rc = 2 ] || fail "--run without a GPU and without --device exited $rc, not 2: $out"
grep -q 'no GPU among the OpenCL devices above' <<<"$out" || fail "no 'no GPU' message: $out"
grep -q "^registered $dir/fake-nvidia/libnvidia-opencl.so.1 in $dir/no-gpu/vendors/nvidia-gpu-check.icd" <<<"$out" ||
  fail "the stand-in NVIDIA library was not registered: $out"
[ "$(cat "$dir/no-gpu/vendors/nvidia-gpu-check.icd")" = "$dir/fake-nvidia/libnvidia-opencl.so.1" ] ||
  fail "the ICD file does not name the library: $(cat "$dir/no-gpu/vendors/nvidia-gpu-check.icd")"
for icd in /etc/OpenCL/vendors/*.icd; do
  cmp -s "$icd" "$dir/no-gpu/vendors/$(basename "$icd")" || fail "$icd was not copied beside it"
done
grep -q '^platform: Portable Computing Language' "$dir/no-gpu/logs/"*-devices.log || fail "PoCL is not listed beside the stand-in"
grep -q "libstdc++, libgcc_s: the target's own" <<<"$out" || fail "this machine's libstdc++ was not taken: $out"

# A device that does not exist: every step on it fails, the run goes on to the end and exits 1.
out=$(bash "$bundle/gpu-check.sh" --run "$bundle" --quick --device no-such-device --out "$dir/bad-device" 2>&1)
rc=$?
[ $rc = 1 ] || fail "--run --device no-such-device exited $rc, not 1: $out"
grep -Eq '^  compare +not run: no render to compare +-$' "$dir/bad-device/summary.txt" &&
  grep -q '^  6 of 10 steps failed' "$dir/bad-device/summary.txt" ||
  fail "the summary of a run on no device: $(cat "$dir/bad-device/summary.txt")"

# A clean directory, an empty environment, the bundle's libraries only.
mkdir -p "$dir/clean"
out=$(cd "$dir/clean" && env -i PATH=/usr/bin:/bin LD_LIBRARY_PATH="$bundle/lib:$bundle/lib/cxx" "$bundle/bin/zrak" devices 2>&1) ||
  fail "the bundle's zrak devices exited $?: $out"
echo "$out"
grep -q '^platform: Portable Computing Language' <<<"$out" || fail "no PoCL platform listed: $out"
grep -Eq '^  [0-9]+: .+ \[CPU\]$' <<<"$out" || fail "no CPU device listed: $out"
[ -z "$(ls -A "$dir/clean")" ] || fail "zrak devices wrote into the clean directory: $(ls -A "$dir/clean")"
# What the run unpacked (~100 MiB) goes; the bundle and the results stay for a look.
rm -rf "${bundle:?}"/{bin,lib,data,reference} "$bundle/.unpacked"
echo "PASS: the bundle ($bytes bytes) runs every step on PoCL from its own libraries, says 'no GPU' without one, and lists PoCL from a clean directory"
