#!/usr/bin/env bash
# Runs `thermodem check` and `thermodem run` on a bad scenario (or `thermodem calibrate` on a
# bad calibration file, whose second line reads "# command: calibrate", or `thermodem sweep` on
# a bad sweep file, "# command: sweep"). Its first line reads
# "# expect: TEXT"; each command must exit with code 2 and print TEXT (after the file name) on
# stderr, and write nothing (the run's output folder is never created).
set -uo pipefail
exe=$1 scenario=$2
expected=$(sed -n '1s/^# expect: //p' "$scenario")
[ -n "$expected" ] || { echo "$scenario: first line must be '# expect: ...'" >&2; exit 1; }
command=$(sed -n '2s/^# command: //p' "$scenario")
if [ "$command" = calibrate ] || [ "$command" = sweep ]; then
    # A calibration or sweep file: the command must refuse it before creating its folder.
    work=$(mktemp -d)
    out=$("$exe" "$command" "$scenario" -o "$work/out" 2>&1 >/dev/null); rc=$?
    if [ -e "$work/out" ]; then echo "the refused $command created $work/out" >&2; exit 1; fi
    rm -rf "$work"
else
    out=$("$exe" check "$scenario" 2>&1 >/dev/null); rc=$?
    # `run` refuses it the same way, before its output folder exists
    work=$(mktemp -d)
    run_out=$("$exe" run "$scenario" -o "$work/out" --quiet --no-figures 2>&1 >/dev/null); run_rc=$?
    if [ -e "$work/out" ]; then echo "the refused run created its output folder" >&2; exit 1; fi
    rm -rf "$work"
    if [ $run_rc -ne 2 ]; then echo "run: exit code $run_rc, expected 2; output: $run_out" >&2; exit 1; fi
    case "$run_out" in
      *"$expected"*) ;;
      *) echo "run: message does not contain: $expected"; echo "got: $run_out"; exit 1 ;;
    esac
fi
if [ $rc -ne 2 ]; then echo "exit code $rc, expected 2; output: $out" >&2; exit 1; fi
case "$out" in
  *"$expected"*) echo "ok: $out" ;;
  *) echo "message does not contain: $expected"; echo "got: $out"; exit 1 ;;
esac
