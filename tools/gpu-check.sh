#!/usr/bin/env bash
# gpu-check.sh: zrak on a Linux machine with an NVIDIA GPU and its driver but none of zrak's
# packages (issue 12, section 4), in two commands:
#
#   tools/gpu-check.sh --bundle DIR [--build BUILD] [--quick]
#       here, after a build: DIR gets this script, MANIFEST.txt and payload.tar.gz (zrak,
#       zrak-import, the [cl] test binary, clinfo, every shared library they need but glibc's,
#       the scenes and models the checks read, and the showcase rendered on PoCL as the
#       reference), under 60 MiB. Builds nothing: BUILD (default build) must hold zrak,
#       zrak-import and zrak_cl_tests.
#   DIR/gpu-check.sh --run DIR [--out OUT] [--device SPEC] [--quick]
#       there: unpacks the payload into DIR, registers NVIDIA's OpenCL library with the ICD
#       loader when the driver has one but no ICD file (inside OUT: no root, nothing written
#       into /etc), prints clinfo's summary and `zrak devices`, runs the [cl] tests on the
#       GPU, `zrak bench --mesh` on the bunny and the dragon, `zrak bench --demos --sizes
#       512,1024`, renders the showcase as the reference was rendered and compares the two
#       (`zrak compare`). Every step has a time limit, their sum 8 minutes; a failed step does
#       not stop the others; a table of steps ends the run, which exits 1 if any failed (2:
#       no GPU and no --device). Logs and images go to OUT (default DIR/results).
#
# --device SPEC runs on another device (an index or a name substring, as zrak's --device);
# --quick makes every measurement tiny, for tests/cli/gpu_check_test.sh on PoCL (given to
# --bundle, the reference too: 64², 1 spp); --bundled-cxx takes the bundle's libstdc++ and
# libgcc_s even where the target's own would do.
set -uo pipefail

die() {
  echo "gpu-check: $*" >&2
  exit 1
}

usage() {
  sed -n '2,/^set -uo pipefail/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'
  exit "${1:-0}"
}

# The bundle's size limit, and the time limits of --run's steps in seconds (their sum: 480).
readonly MAX_BUNDLE_BYTES=$((60 * 1024 * 1024))
declare -A LIMIT=([unpack]=20 [system]=10 [opencl-icd]=5 [clinfo]=15 [devices]=20 [cl-tests]=150
  [bench-mesh-bunny]=45 [bench-mesh-dragon]=45 [bench-demos]=125 [showcase]=35 [compare]=10)
# The PoCL device the reference is rendered on, and the showcase's settings (the scene's own:
# 768², 4 spp, 16 light samples, depth 5; --quick: 64², 1 spp, 2 light samples).
readonly REFERENCE_DEVICE="portable computing language"
readonly SHOWCASE=scenes/showcase/showcase.json
SHOWCASE_ARGS=()
QUICK_SHOWCASE_ARGS=(--size 64x64 --spp 1 --area-samples 2)
# The one [cl] test case the bundle cannot run: the robot demo's dwarf wears JPEG textures,
# which zrak reads only through OpenImageIO (its 260 libraries are not in the bundle).
readonly CL_TESTS_EXCLUDED='~demos: robot renders*'
# --quick: a few quick [cl] test cases that still build the kernels and trace and render.
readonly CL_TESTS_QUICK='device struct layouts*,kernel source*,renderer: the Cornell box*'

mode="" dir="" build=build out="" device="" quick=0 bundled_cxx=0
while [ $# -gt 0 ]; do
  case $1 in
    --bundle | --run)
      [ -n "$mode" ] && die "give one of --bundle DIR and --run DIR"
      mode=${1#--}
      [ $# -ge 2 ] || die "$1 needs a directory"
      dir=$2
      shift 2
      ;;
    --build) build=${2:?--build needs a directory}; shift 2 ;;
    --out) out=${2:?--out needs a directory}; shift 2 ;;
    --device) device=${2:?--device needs an index or a name}; shift 2 ;;
    --quick) quick=1; shift ;;
    --bundled-cxx) bundled_cxx=1; shift ;;
    -h | --help) usage 0 ;;
    *) echo "gpu-check: unknown argument '$1'" >&2; usage 2 ;;
  esac
done
[ -n "$mode" ] || usage 2

now() { date +%s.%N; }
seconds_since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }

# Shared libraries that come with every glibc: the target's own must be used, so they stay
# out of the bundle (the manifest names the glibc version the bundle needs instead).
is_glibc_library() {
  case $(basename "$1") in
    linux-vdso.so* | ld-linux*.so* | libc.so* | libm.so* | libmvec.so* | libpthread.so* | libdl.so* | \
      librt.so* | libresolv.so* | libutil.so* | libanl.so* | libnsl.so* | libBrokenLocale.so* | \
      libnss_*.so* | libthread_db.so* | libc_malloc_debug.so* | libmemusage.so* | libpcprofile.so*)
      return 0 ;;
  esac
  return 1
}

# ---------------------------------------------------------------------------------------
# --bundle
# ---------------------------------------------------------------------------------------

# The files the checks read, as paths in the repository (the payload's data/ keeps them so:
# the [cl] tests read them under ZRAK_TEST_SOURCE_DIR, the demos relative to the working
# directory). The dragon is the repository's 202,520-triangle res2 scan (ASCII PLY, 7 MiB, 2.2
# in the gzip'd payload): the 871K full-resolution scan is not in the repository, and the
# 810K ×4 subdivision of README's table is a stand-in that tools/make_bench_meshes.py writes.
DATA_FILES=(
  kernels                                  # program_test expands the kernel source
  scenes/showcase scenes/cornell_spheres.json scenes/bunny
  scenes/bart                              # animated_scene_test (Robots, Kitchen); the driving demo's car
  scenes/characters/robot-expressive       # the robot demo
  scenes/characters/dwarf                  # demo_scenes_test (its test case is excluded: JPEG)
  tests/data/cornell-box                   # the showcase
  tests/data/teapot                        # the showcase, the three demos, traversal and renderer tests
  tests/data/dragon                        # bench --mesh, the Embree comparison
)

bundle() {
  local repo stage bin f lib
  repo=$(cd "$(dirname "$0")/.." && pwd) || die "cannot find the repository"
  [ -d "$build" ] || die "$build: no such build directory (build first: make build, or --build DIR)"
  build=$(cd "$build" && pwd)
  local -A binary=([zrak]=$build/tools/zrak/zrak [zrak-import]=$build/tools/zrak/zrak-import
    [zrak_cl_tests]=$build/tests/zrak_cl_tests)
  for bin in zrak zrak-import zrak_cl_tests; do
    [ -x "${binary[$bin]}" ] || die "${binary[$bin]}: missing (cmake --build $build --target zrak zrak-import zrak_cl_tests)"
  done
  local clinfo
  clinfo=$(command -v clinfo) || die "no clinfo here (apt-get install clinfo)"
  for tool in ldd objdump tar gzip; do command -v $tool >/dev/null || die "$tool is needed to bundle"; done

  if [ -e "$dir" ] && [ -n "$(ls -A "$dir" 2>/dev/null)" ]; then
    # Only a previous bundle is replaced; anything else is someone's directory.
    [ -f "$dir/MANIFEST.txt" ] && grep -q '^zrak GPU check bundle' "$dir/MANIFEST.txt" ||
      die "$dir exists and is not empty (and not a previous bundle): give a new directory"
    rm -rf "${dir:?}"/* "$dir"/.stage
  fi
  mkdir -p "$dir" || die "cannot create $dir"
  dir=$(cd "$dir" && pwd)
  stage=$dir/.stage
  mkdir -p "$stage/bin" "$stage/lib" "$stage/data" "$stage/reference"
  local t0
  t0=$(now)

  # The programs, and every shared library they load but glibc's. libstdc++ and libgcc_s
  # come too: the target's may be older than the ones they were built against.
  cp "${binary[zrak]}" "${binary[zrak-import]}" "${binary[zrak_cl_tests]}" "$clinfo" "$stage/bin/" || die "copying the programs"
  # Without their symbol tables and debug information: a build with it (RelWithDebInfo, the
  # sanitizers' build) would not fit the 60 MiB, and the run needs none of it.
  if command -v strip >/dev/null; then
    for bin in "$stage"/bin/*; do strip --strip-unneeded "$bin" || die "stripping $bin"; done
  fi
  local -A libs=()
  for bin in "$stage"/bin/*; do
    while read -r name path; do
      [ -n "$path" ] || continue
      is_glibc_library "$name" && continue
      libs[$name]=$path
    done < <(ldd "$bin" | awk '$2 == "=>" && $3 ~ /^\// { print $1, $3 }
                             $2 == "=>" && $3 == "not" { print "MISSING", $1 }')
  done
  [ -z "${libs[MISSING]:-}" ] || die "a program needs a library this machine lacks: ${libs[MISSING]}"
  for lib in "${!libs[@]}"; do cp -L "${libs[$lib]}" "$stage/lib/$lib" || die "copying ${libs[$lib]}"; done
  # libstdc++ and libgcc_s apart, in lib/cxx: GCC 12's libstdc++ needs glibc 2.36 (arc4random)
  # where everything else needs 2.35 at most, so the run takes the target's own when they have
  # every symbol version the programs need (Ubuntu 22.04's do, with glibc 2.35).
  mkdir -p "$stage/lib/cxx"
  for lib in libstdc++.so.6 libgcc_s.so.1; do
    [ -f "$stage/lib/$lib" ] && mv "$stage/lib/$lib" "$stage/lib/cxx/"
  done
  [ -f "$stage/lib/libOpenCL.so.1" ] || die "zrak does not load libOpenCL.so.1?"
  local icd_loader
  icd_loader=$(dpkg -S "$(readlink -f "${libs[libOpenCL.so.1]}")" 2>/dev/null | cut -d: -f1)

  # The data, and the reference: the showcase on PoCL, as float (PFM: exact, and written
  # without OpenImageIO), with the settings the run renders it with.
  (cd "$repo" && cp -r --parents "${DATA_FILES[@]}" "$stage/data/") || die "copying the data"
  local args=("${SHOWCASE_ARGS[@]}")
  [ $quick = 1 ] && args=("${QUICK_SHOWCASE_ARGS[@]}")
  : >"$stage/reference/showcase.args"
  [ ${#args[@]} = 0 ] || printf '%s\n' "${args[@]}" >"$stage/reference/showcase.args"
  local settings="${args[*]}"
  [ -n "$settings" ] || settings="the scene's own settings"
  echo "gpu-check: the reference, $SHOWCASE on PoCL ($settings)"
  (cd "$stage/data" && env LD_LIBRARY_PATH="$stage/lib:$stage/lib/cxx" ZRAK_DEVICE="$REFERENCE_DEVICE" "$stage/bin/zrak" render \
    "$SHOWCASE" -o "$stage/reference/showcase-pocl.pfm" "${args[@]}" &&
    env LD_LIBRARY_PATH="$stage/lib:$stage/lib/cxx" ZRAK_DEVICE="$REFERENCE_DEVICE" "$stage/bin/zrak" render \
      "$SHOWCASE" -o "$stage/reference/showcase-pocl.png" "${args[@]}") >"$stage/reference/showcase-pocl.log" 2>&1 ||
    die "rendering the reference failed: $(tail -5 "$stage/reference/showcase-pocl.log")"
  grep -E '^zrak render|device' "$stage/reference/showcase-pocl.log" | head -3 | sed 's/^/  /'
  cp "$0" "$dir/gpu-check.sh" && chmod +x "$dir/gpu-check.sh"

  # The newest symbol versions they need: of glibc (the target's must be at least that), with
  # and without the bundle's libstdc++ and libgcc_s, and of those two.
  newest() {  # newest PREFIX FILE…: the highest PREFIX_x.y version the files' symbols need
    local prefix=$1
    shift
    for f in "$@"; do objdump -T "$f"; done 2>/dev/null | grep -o "(${prefix}_[0-9][0-9.]*)" | tr -d '()' |
      sed "s/^${prefix}_//" | sort -uV | tail -1
  }
  local programs=("$stage"/bin/* "$stage"/lib/*.so*)
  local glibc glibc_cxx glibcxx cxxabi gcc
  glibc=$(newest GLIBC "${programs[@]}")
  glibc_cxx=$(newest GLIBC "${programs[@]}" "$stage"/lib/cxx/*)
  glibcxx=$(newest GLIBCXX "${programs[@]}")
  cxxabi=$(newest CXXABI "${programs[@]}")
  gcc=$(newest GCC "${programs[@]}")
  [ -n "$glibc" ] && [ -n "$glibcxx" ] || die "objdump found no GLIBC or GLIBCXX symbol versions"

  tar -C "$stage" -czf "$dir/payload.tar.gz" bin lib data reference || die "packing the payload"
  {
    echo "zrak GPU check bundle"
    echo "made: $(date -u '+%Y-%m-%d %H:%M UTC') on $(uname -n), from $(git -C "$repo" describe --always --dirty 2>/dev/null || echo 'an unknown commit') ($build)"
    echo "mode: $([ $quick = 1 ] && echo 'quick (tiny measurements: a test of the script)' || echo full)"
    echo "needs on the target: Linux x86-64, glibc $glibc or newer (getconf GNU_LIBC_VERSION), an OpenCL driver"
    echo "  (NVIDIA's: libnvidia-opencl.so.1, registered by the run when no ICD file names it), bash, coreutils, tar, gzip;"
    echo "  libstdc++ and libgcc_s: the target's own when they have GLIBCXX_$glibcxx, CXXABI_$cxxabi and GCC_$gcc, else"
    echo "  the bundle's (lib/cxx), which need glibc $glibc_cxx or newer"
    echo "requires: glibc=$glibc glibc_with_bundled_cxx=$glibc_cxx GLIBCXX=$glibcxx CXXABI=$cxxabi GCC=$gcc"
    echo "run there: DIR/gpu-check.sh --run DIR [--out OUT] [--device SPEC]"
    echo "reference: $SHOWCASE on $(sed -n 's/^zrak render: .*, on \(.*\)$/\1/p' "$stage/reference/showcase-pocl.log" | head -1) (PoCL), $settings"
    echo "ICD loader: libOpenCL.so.1 from ${icd_loader:-an unknown package}"
    echo "programs (payload bin/):"
    (cd "$stage/bin" && ls -l | awk 'NR > 1 { printf "  %-24s %10d bytes\n", $9, $5 }')
    echo "libraries (payload lib/ and lib/cxx/; glibc's own are the target's):"
    (cd "$stage/lib" && find . -type f -printf '%P %s\n' | sort | awk '{ printf "  %-32s %10d bytes\n", $1, $2 }')
    echo "data (payload data/): ${DATA_FILES[*]}"
    echo "unpacked: $(du -sb "$stage" | cut -f1) bytes; payload.tar.gz: $(stat -c %s "$dir/payload.tar.gz") bytes"
  } >"$dir/MANIFEST.txt"
  rm -rf "$stage"

  local bytes
  bytes=$(du -sb "$dir" | cut -f1)
  echo "bundle: size $(awk -v b="$bytes" 'BEGIN { printf "%.1f MiB", b / 1048576 }') ($bytes bytes, limit 60 MiB)" |
    tee -a "$dir/MANIFEST.txt"
  echo "gpu-check: $dir in $(seconds_since "$t0") s; needs glibc $glibc or newer on the target ($glibc_cxx with the bundle's libstdc++)"
  sed -n '/^programs/,/^data/p' "$dir/MANIFEST.txt" | sed 's/^/  /'
  [ "$bytes" -lt $MAX_BUNDLE_BYTES ] || die "the bundle is $bytes bytes, not under 60 MiB"
}

# ---------------------------------------------------------------------------------------
# --run
# ---------------------------------------------------------------------------------------

STEPS=() RESULTS=() TIMES=()
step_count=0
LAST_LOG=""

# step NAME [--in DIR] COMMAND…: runs COMMAND (in DIR) under the step's time limit, its output
# into OUT/logs/NN-NAME.log and onto the console, and records ok, failed (exit N) or timed out.
# A shell function of this script runs in this shell (what it exports stays) without a limit:
# those are quick, and bound what they call themselves.
step() {
  local name=$1 in=.
  shift
  if [ "${1:-}" = --in ]; then
    in=$2
    shift 2
  fi
  local limit=${LIMIT[$name]} t0 rc
  step_count=$((step_count + 1))
  LAST_LOG=$(printf '%s/logs/%02d-%s.log' "$out" "$step_count" "$name")
  echo
  echo "== $name (limit ${limit} s)"
  t0=$(now)
  if declare -F "$1" >/dev/null; then
    "$@" >"$LAST_LOG" 2>&1
    rc=$?
    cat "$LAST_LOG"
  else
    (cd "$in" && exec timeout --kill-after=5 "$limit" "$@") 2>&1 | tee "$LAST_LOG"
    rc=${PIPESTATUS[0]}
  fi
  local took
  took=$(seconds_since "$t0")
  STEPS+=("$name")
  TIMES+=("$took")
  # 124: timeout's own status; 137 (SIGKILL) after the limit: it did not stop when told to.
  if [ $rc = 0 ]; then
    RESULTS+=(ok)
  elif [ $rc = 124 ] || { [ $rc = 137 ] && awk -v t="$took" -v l="$limit" 'BEGIN { exit !(t >= l) }'; }; then
    RESULTS+=("timed out (${limit} s)")
  elif [ $rc -gt 128 ]; then
    RESULTS+=("crashed (signal $((rc - 128)))")
  else
    RESULTS+=("failed (exit $rc)")
  fi
  return "$rc"
}

# A step that did not run: recorded so, and counted as a failure.
skip_step() {
  STEPS+=("$1")
  TIMES+=("-")
  RESULTS+=("not run: $2")
}

# The table of steps, also into OUT/summary.txt; returns how many did not end ok.
summary() {
  local failed=0 i
  for i in "${!STEPS[@]}"; do [ "${RESULTS[$i]}" = ok ] || failed=$((failed + 1)); done
  {
    echo
    echo "== summary: ${device_line:-no device chosen}"
    printf '  %-20s %-30s %8s\n' step result seconds
    for i in "${!STEPS[@]}"; do printf '  %-20s %-30s %8s\n' "${STEPS[$i]}" "${RESULTS[$i]}" "${TIMES[$i]}"; done
    echo "  $failed of ${#STEPS[@]} steps failed; everything is in $out (copy it back: tar czf results.tar.gz -C $(dirname "$out") $(basename "$out"))"
  } | tee "$out/summary.txt"
  return "$failed"
}

# zrak and clinfo from the bundle run with the bundle's libraries only (and the directory of
# NVIDIA's OpenCL library when the dynamic loader would not find its neighbours by itself):
# "${bundled[@]}" PROGRAM …, set once the ICD step has looked.
bundled=()

# required KEY: a version the bundle's manifest says it needs (its "requires:" line).
required() {
  sed -n 's/^requires: //p' "$dir/MANIFEST.txt" | tr ' ' '\n' | sed -n "s/^$1=//p"
}

# version_at_least HAVE NEED
version_at_least() {
  [ "$(printf '%s\n%s\n' "$2" "$1" | sort -V | head -1)" = "$2" ]
}

# where_library NAME: the target's own copy, as the dynamic loader finds it. (awk reads all of
# ldconfig's list: leaving early could kill ldconfig with SIGPIPE, which pipefail turns into a
# failed lookup that has already printed its line, and the loop below would print a second.)
where_library() {
  local d
  (ldconfig -p 2>/dev/null || /sbin/ldconfig -p 2>/dev/null) |
    awk -v n="$1" '$1 == n && /x86-64/ && !found { print $NF; found = 1 }' | grep . && return 0
  for d in /usr/lib/x86_64-linux-gnu /lib/x86_64-linux-gnu /usr/lib64 /lib64 /usr/lib; do
    [ -e "$d/$1" ] && echo "$d/$1" && return 0
  done
  return 1
}

# The machine, and whether the bundle can run on it: its glibc, and which libstdc++ and
# libgcc_s to take (cxx_dir: "" for the target's own, else the bundle's lib/cxx).
system_info() {
  echo "host: $(uname -srm), $(. /etc/os-release 2>/dev/null && echo "$PRETTY_NAME")"
  echo "CPU: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //'), $(nproc) threads," \
    "$(awk '/MemTotal/ { printf "%.1f GiB", $2 / 1048576 }' /proc/meminfo)"
  if command -v nvidia-smi >/dev/null; then
    timeout 10 nvidia-smi --query-gpu=index,name,driver_version,memory.total,compute_cap --format=csv 2>&1 |
      sed 's/^/nvidia-smi: /'
  else
    echo "nvidia-smi: not found"
  fi
  local have need need_cxx stdcxx gcc_s
  have=$(getconf GNU_LIBC_VERSION 2>/dev/null | awk '{ print $2 }')
  need=$(required glibc)
  need_cxx=$(required glibc_with_bundled_cxx)
  echo "glibc: ${have:-unknown} (the bundle needs $need, $need_cxx with its own libstdc++)"
  if [ -n "$have" ] && ! version_at_least "$have" "$need"; then
    echo "glibc $have is older than the $need the bundle needs: nothing of it will start here"
    return 1
  fi
  cxx_dir=$dir/lib/cxx
  if [ $bundled_cxx = 1 ]; then
    echo "libstdc++, libgcc_s: the bundle's (--bundled-cxx)"
    return 0
  fi
  stdcxx=$(where_library libstdc++.so.6)
  gcc_s=$(where_library libgcc_s.so.1)
  if [ -n "$stdcxx" ] && [ -n "$gcc_s" ] && grep -qa "GLIBCXX_$(required GLIBCXX)" "$stdcxx" &&
    grep -qa "CXXABI_$(required CXXABI)" "$stdcxx" && grep -qa "GCC_$(required GCC)" "$gcc_s"; then
    cxx_dir=""
    echo "libstdc++, libgcc_s: the target's own ($stdcxx, $gcc_s have every version the programs need)"
  elif [ -z "$have" ] || version_at_least "$have" "$need_cxx"; then
    echo "libstdc++, libgcc_s: the bundle's (the target's ${stdcxx:-libstdc++} lacks GLIBCXX_$(required GLIBCXX) or another version the programs need)"
  else
    echo "the target's libstdc++ (${stdcxx:-none}) is older than the programs need, and the bundle's needs glibc $need_cxx: nothing of it will start here"
    return 1
  fi
}

# NVIDIA's OpenCL library with the ICD loader: when no ICD file in /etc/OpenCL/vendors names
# it but the driver has libnvidia-opencl.so.1, an ICD file for it goes into OUT/vendors, with
# copies of the ICD files already there (OCL_ICD_VENDORS replaces the system's directory).
register_nvidia_icd() {
  local vendors=${OCL_ICD_VENDORS:-/etc/OpenCL/vendors} icd lib="" d
  if [ -d "$vendors" ]; then
    for icd in "$vendors"/*.icd; do
      [ -f "$icd" ] && echo "ICD file $icd: $(cat "$icd")"
    done
  fi
  if grep -qs nvidia "$vendors"/*.icd; then
    echo "NVIDIA's OpenCL library is registered already: nothing to do"
    return 0
  fi
  lib=$( (ldconfig -p 2>/dev/null || /sbin/ldconfig -p 2>/dev/null) | awk '/libnvidia-opencl\.so\.1 .*x86-64/ { print $NF; exit }')
  if [ -z "$lib" ]; then
    # GPU_CHECK_NVIDIA_DIRS (directories, colon-separated) first: tests/cli/gpu_check_test.sh
    # plants a stand-in there.
    local dirs=()
    IFS=: read -r -a dirs <<<"${GPU_CHECK_NVIDIA_DIRS:-}"
    for d in "${dirs[@]}" /usr/lib/x86_64-linux-gnu /usr/lib64 /usr/lib /usr/local/nvidia/lib64 /usr/local/nvidia/lib \
      /usr/lib/x86_64-linux-gnu/nvidia/current /run/nvidia/driver/usr/lib64 /run/nvidia/driver/usr/lib/x86_64-linux-gnu; do
      if [ -e "$d/libnvidia-opencl.so.1" ]; then
        lib=$d/libnvidia-opencl.so.1
        # Not in the loader's cache: its neighbours (libcuda.so.1, …) are found through this.
        extra_lib_dir=$d
        break
      fi
    done
  fi
  if [ -z "$lib" ]; then
    echo "no libnvidia-opencl.so.1 (ldconfig -p, /usr/lib/x86_64-linux-gnu, /usr/lib64, /usr/local/nvidia/lib64, …):"
    echo "nothing to register; the ICD loader sees only what $vendors lists"
    return 0
  fi
  mkdir -p "$out/vendors"
  for icd in "$vendors"/*.icd; do [ -f "$icd" ] && cp "$icd" "$out/vendors/"; done
  echo "$lib" >"$out/vendors/nvidia-gpu-check.icd"
  export OCL_ICD_VENDORS=$out/vendors
  echo "registered $lib in $OCL_ICD_VENDORS/nvidia-gpu-check.icd (OCL_ICD_VENDORS=$OCL_ICD_VENDORS)"
}

clinfo_summary() {
  timeout 10 "${bundled[@]}" "$dir/bin/clinfo" -l || return 1
  timeout 10 "${bundled[@]}" "$dir/bin/clinfo" >"$out/clinfo.txt" 2>&1 || return 1
  grep -E '^ *(Platform Name|Platform Version|Device Name|Device Vendor|Device Version|Driver Version|Device OpenCL C Version|Device Type|Max compute units|Max clock frequency|Global memory size|Max memory allocation|Max work group size|Preferred work group size multiple|  Correctly-rounded divide and sqrt operations) ' \
    "$out/clinfo.txt" | sed 's/  */ /g' | awk '!seen[$0]++'  # the platform's lines come again under later headings
  echo "(everything clinfo prints: $out/clinfo.txt)"
}

run() {
  [ -f "$dir/payload.tar.gz" ] && [ -f "$dir/MANIFEST.txt" ] || die "$dir: not a bundle (no payload.tar.gz, MANIFEST.txt)"
  dir=$(cd "$dir" && pwd)
  out=${out:-$dir/results}
  mkdir -p "$out/logs" || die "cannot create $out"
  out=$(cd "$out" && pwd)
  exec > >(tee "$out/gpu-check.log") 2>&1
  echo "gpu-check --run $dir$([ $quick = 1 ] && echo ' --quick') into $out, $(date -u '+%Y-%m-%d %H:%M UTC')"
  sed -n '1,4p' "$dir/MANIFEST.txt"
  extra_lib_dir="" cxx_dir=""
  device_line=""
  # zrak's kernel cache in OUT (the first step that builds kernels pays for it), unless the
  # caller keeps one of its own.
  export ZRAK_CACHE_DIR=${ZRAK_CACHE_DIR:-$out/kernel-cache}
  unset ZRAK_DEVICE ZRAK_PACKET_WIDTH ZRAK_KERNEL_DIR ZRAK_DEVICE_MEMORY

  # Unpacked once: again only when the payload is newer than what was unpacked from it.
  if [ ! -f "$dir/.unpacked" ] || [ "$dir/payload.tar.gz" -nt "$dir/.unpacked" ]; then
    step unpack tar -C "$dir" -xzf "$dir/payload.tar.gz" && touch "$dir/.unpacked"
  fi
  step system system_info || { summary; exit 1; }
  step opencl-icd register_nvidia_icd
  bundled=(env LD_LIBRARY_PATH="$dir/lib${cxx_dir:+:$cxx_dir}${extra_lib_dir:+:$extra_lib_dir}")
  step clinfo clinfo_summary
  step devices "${bundled[@]}" "$dir/bin/zrak" devices
  local devices_log=$LAST_LOG

  local spec=$device
  if [ -z "$spec" ]; then
    spec=$(awk '/^  [0-9]+: .*\[GPU\]$/ { sub(/:.*/, ""); print $1 + 0; exit }' "$devices_log")
    if [ -z "$spec" ]; then
      echo
      echo "gpu-check: no GPU among the OpenCL devices above: nothing to check here."
      echo "  With an NVIDIA GPU: is its driver loaded (nvidia-smi), and does the opencl-icd step find libnvidia-opencl.so.1?"
      echo "  --device SPEC runs the checks on another device."
      summary
      exit 2
    fi
  fi
  # The device zrak takes for SPEC, as `zrak devices` lists it (an index, or the first whose
  # platform, name or vendor contains SPEC).
  device_line=$(awk -v s="$spec" '
    /^platform: / { platform = tolower($0) }
    /^  [0-9]+: / && !found { line = $0; sub(/^  /, "", line)
      if (s ~ /^[0-9]+$/ ? $1 + 0 == s + 0 : index(platform " " tolower(line), tolower(s))) { print "device " line; found = 1 } }' \
    "$devices_log")
  echo
  [ -n "$device_line" ] || device_line="device '$spec' (not among those listed: the steps will say so)"
  echo "gpu-check: the checks run on $device_line"
  export ZRAK_DEVICE=$spec

  local cl_spec=$CL_TESTS_EXCLUDED
  [ $quick = 1 ] && cl_spec=$CL_TESTS_QUICK
  step cl-tests --in "$dir/data" "${bundled[@]}" ZRAK_TEST_SOURCE_DIR="$dir/data" "$dir/bin/zrak_cl_tests" \
    --durations yes "$cl_spec"

  local mesh_args=(--embree) demos=(--demos --sizes 512,1024 --out "$out/bench-demos")
  if [ $quick = 1 ]; then
    mesh_args=(--embree --size 64 --runs 1)
    # bench --demos always measures 512² with an area light and with 4x AA, minutes on PoCL:
    # --quick measures the driving demo's scene at 32² instead.
    demos=(--scene demo:driving --sizes 32 --runs 1)
  fi
  step bench-mesh-bunny "${bundled[@]}" "$dir/bin/zrak" bench --mesh "$dir/data/scenes/bunny/bun_zipper.ply" "${mesh_args[@]}"
  step bench-mesh-dragon "${bundled[@]}" "$dir/bin/zrak" bench --mesh "$dir/data/tests/data/dragon/dragon_vrip_res2.ply" \
    "${mesh_args[@]}"
  # The demos find their models relative to the working directory (demos/scenes/procedural.cpp).
  step bench-demos --in "$dir/data" "${bundled[@]}" "$dir/bin/zrak" bench "${demos[@]}"

  local args=()
  mapfile -t args <"$dir/reference/showcase.args"
  if step showcase "${bundled[@]}" "$dir/bin/zrak" render "$dir/data/$SHOWCASE" -o "$out/showcase-gpu.pfm" "${args[@]}"; then
    step compare "${bundled[@]}" "$dir/bin/zrak" compare "$dir/reference/showcase-pocl.pfm" "$out/showcase-gpu.pfm"
  else
    skip_step compare "no render to compare"
  fi
  summary
  local failed=$?
  [ $failed = 0 ] || exit 1
}

case $mode in
  bundle) bundle ;;
  run) run ;;
esac
