#!/usr/bin/env bash
# expect_one_line.sh REGEX COMMAND...: as expect_failure.sh, and stderr is exactly one line
# (a library's own message printed beside zrak's is a second line).
regex=$1; shift
err=$("$@" 2>&1 >/dev/null); rc=$?
if [ "$rc" -eq 0 ]; then echo "expected a non-zero exit, got 0"; exit 1; fi
if [ "$rc" -ge 128 ]; then echo "crashed (exit $rc): $err"; exit 1; fi
lines=$(printf '%s\n' "$err" | wc -l)
if [ "$lines" -ne 1 ]; then echo "stderr has $lines lines, expected one:"; echo "$err"; exit 1; fi
if ! grep -Eq -- "$regex" <<<"$err"; then echo "stderr does not match /$regex/:"; echo "$err"; exit 1; fi
echo "ok (exit $rc): $err"
