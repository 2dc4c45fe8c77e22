#!/usr/bin/env bash
# devices_test.sh ZRAK: `zrak devices` exits 0 and lists every device as the README shows it:
#   platform: NAME (VERSION)
#     0: NAME [CPU]
#        vendor V, OpenCL …, driver D, OpenCL C …
#        2 compute units, 21.5 GiB memory, max allocation 8.0 GiB
#        zrak: can run here, pixel sums by 64-bit atomics   (or: cannot run here, it lacks …)
#   default: 0 (…)
# indices 0, 1, … in order, each under a platform line, at least one compute unit, memory
# and a largest allocation no larger than it; the default is a listed index, and
# ZRAK_DEVICE=N moves it to N.
set -uo pipefail
source "$(dirname "$0")/lib.sh"
zrak=$1

out=$("$zrak" devices 2>&1) || fail "zrak devices exited $?: $out"
echo "$out"
summary=$(awk '
  function bad(msg) { print "line " NR ": " msg ": " $0; failed = 1; exit 1 }
  /^platform: .+ \(.+\)$/ { platforms++; expect = "device"; next }
  /^  [0-9]+: / {
    if (platforms == 0) bad("a device before any platform line")
    if (expect == "vendor" || expect == "memory" || expect == "zrak") bad("a device before the last one was complete")
    if (!match($0, /^  [0-9]+: .+ \[(CPU|GPU|accelerator|other)\]$/)) bad("not \"N: NAME [TYPE]\"")
    split($1, f, ":"); if (f[1] + 0 != devices) bad("index " f[1] ", expected " devices + 0)
    devices++; expect = "vendor"; next
  }
  /^     vendor / {
    if (expect != "vendor") bad("a vendor line out of place")
    if (!match($0, /^     vendor .+, .+, driver .+, .+$/)) bad("not \"vendor V, VERSION, driver D, C VERSION\"")
    expect = "memory"; next
  }
  /compute units/ {
    if (expect != "memory") bad("a memory line out of place")
    if (!match($0, /^     [0-9]+ compute units, [0-9]+\.[0-9] GiB memory, max allocation [0-9]+\.[0-9] GiB$/))
      bad("not \"U compute units, M GiB memory, max allocation A GiB\"")
    if ($1 + 0 < 1) bad("no compute unit")
    if ($4 + 0 <= 0 || $9 + 0 <= 0) bad("no memory")
    if ($9 + 0 > $4 + 0) bad("largest allocation above the memory")
    expect = "zrak"; next
  }
  /^     zrak: / {
    if (expect != "zrak") bad("a zrak line out of place")
    if (!match($0, /^     zrak: (can run here, pixel sums by .+|cannot run here, it lacks .+)$/))
      bad("not \"zrak: can run here, …\" or \"zrak: cannot run here, it lacks …\"")
    expect = "device"; next
  }
  /^default: [0-9]+ / {
    if (expect != "device") bad("default before the last device was complete")
    default_index = $2 + 0; have_default = 1; next
  }
  { bad("an unexpected line") }
  END {
    if (failed) exit 1
    if (devices == 0) { print "no device listed"; exit 1 }
    if (!have_default) { print "no default line"; exit 1 }
    if (default_index >= devices) { print "default " default_index " is not a listed index"; exit 1 }
    print devices, default_index
  }' <<<"$out") || fail "$summary"
read -r devices default_index <<<"$summary"

last=$((devices - 1))
moved=$(ZRAK_DEVICE=$last "$zrak" devices 2>&1) || fail "ZRAK_DEVICE=$last zrak devices exited $?: $moved"
grep -q "^default: $last " <<<"$moved" || fail "ZRAK_DEVICE=$last does not make device $last the default: $moved"
echo "PASS: $devices device(s), default $default_index; ZRAK_DEVICE=$last moves the default"
