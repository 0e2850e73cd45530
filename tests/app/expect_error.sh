#!/usr/bin/env bash
# Runs `thermodem check` on a bad scenario. Its first line reads "# expect: TEXT"; the check
# must exit with code 2 and print TEXT (after the file name) on stderr, and write nothing.
set -uo pipefail
exe=$1 scenario=$2
expected=$(sed -n '1s/^# expect: //p' "$scenario")
[ -n "$expected" ] || { echo "$scenario: first line must be '# expect: ...'" >&2; exit 1; }
out=$("$exe" check "$scenario" 2>&1 >/dev/null); rc=$?
if [ $rc -ne 2 ]; then echo "exit code $rc, expected 2; output: $out" >&2; exit 1; fi
case "$out" in
  *"$expected"*) echo "ok: $out" ;;
  *) echo "message does not contain: $expected"; echo "got: $out"; exit 1 ;;
esac
