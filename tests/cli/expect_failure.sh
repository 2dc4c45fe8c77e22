#!/usr/bin/env bash
# expect_failure.sh REGEX COMMAND...: passes when COMMAND exits non-zero (but not by a signal,
# i.e. not a crash) and its stderr matches REGEX.
regex=$1; shift
err=$("$@" 2>&1 >/dev/null); rc=$?
if [ "$rc" -eq 0 ]; then echo "expected a non-zero exit, got 0"; exit 1; fi
if [ "$rc" -ge 128 ]; then echo "crashed (exit $rc): $err"; exit 1; fi
if ! tr '\n' ' ' <<<"$err" | grep -Eq -- "$regex"; then echo "stderr does not match /$regex/:"; echo "$err"; exit 1; fi
echo "ok (exit $rc): $err"
