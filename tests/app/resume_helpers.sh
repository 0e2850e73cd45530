# Shared by resume.sh and coupled_resume.sh (sourced). Needs exe, scenario, work and the list
# `compared` of file names or globs (relative to a run folder) that must match bitwise.

run() { "$exe" run "$scenario" --quiet --no-figures --threads 1 "$@"; }

# same DIR: every compared file of $work/full is byte-identical in DIR.
same() {
    local f name
    for name in "${compared[@]}"; do
        for f in "$work/full/"$name; do
            cmp "$f" "$1/$(basename "$f")" || { echo "$1: $(basename "$f") differs" >&2; exit 1; }
        done
    done
}

# start_run DIR: the run in the background; $pid is thermodem itself (not a subshell).
start_run() {
    "$exe" run "$scenario" --quiet --no-figures --threads 1 -o "$1" &
    pid=$!
}

wait_for_checkpoint() { # pid dir
    for _ in $(seq 1 1000); do
        [ -e "$2/checkpoint.h5" ] && return 0
        kill -0 "$1" 2>/dev/null || { echo "the run ended before its first checkpoint" >&2; exit 1; }
        sleep 0.005
    done
    echo "no checkpoint appeared" >&2; exit 1
}

# killed_then_resumed DIR: SIGKILL after the first checkpoint, then --resume; same results.
killed_then_resumed() {
    start_run "$1"
    wait_for_checkpoint $pid "$1"
    kill -KILL $pid; wait $pid 2>/dev/null || true
    [ ! -e "$1/summary.json" ] || { echo "the kill came too late (the run had finished)" >&2; exit 1; }
    run -o "$1" --resume
    same "$1"
}

# interrupted_then_resumed DIR: SIGINT after the first checkpoint (exit 4, outputs written),
# then --resume; same results.
interrupted_then_resumed() {
    local rc=0
    start_run "$1"
    wait_for_checkpoint $pid "$1"
    kill -INT $pid; wait $pid || rc=$?
    [ "$rc" -eq 4 ] || { echo "SIGINT exit code $rc, expected 4" >&2; exit 1; }
    grep -q '"stop_reason": "interrupted"' "$1/summary.json"
    run -o "$1" --resume
    same "$1"
}
