#!/usr/bin/env bash
# Keeps a queue entry's unfinished points where a commit can carry them, and puts them back:
# runs/ may not survive the machine (scripts/queue.sh park and start call this).
#   bash scripts/park.sh park RUNS_DIR PARKED_DIR     PARKED_DIR becomes RUNS_DIR's points that
#       have checkpointed and not finished (no performance.json), one <point>.tar.xz each: the
#       folder without its lock and older checkpoints. Built aside, then swapped in, so that a
#       failure leaves the previous park whole.
#   bash scripts/park.sh unpark PARKED_DIR RUNS_DIR   each parked point takes the place of its
#       folder in RUNS_DIR unless that folder has finished or holds a checkpoint as new as the
#       parked one (by its time stamp, which tar keeps). A folder without a checkpoint (a
#       committed copy put back by python/bands_restore.py, a start not yet checkpointed) is
#       replaced: the parked run supersedes it.
set -euo pipefail
[ $# -eq 3 ] || { echo "usage: bash scripts/park.sh park RUNS_DIR PARKED_DIR | unpark PARKED_DIR RUNS_DIR" >&2; exit 2; }

park() {
    local runs=$1 parked=${2%/} dir point
    local new="$parked.new"
    [ -d "$runs" ] || { echo "park.sh: no folder $runs" >&2; exit 2; }
    rm -rf "$new" && mkdir -p "$new"
    for dir in "$runs"/*/; do
        [ -f "$dir/checkpoint.bin" ] && [ ! -f "$dir/performance.json" ] || continue
        point=$(basename "$dir")
        tar -C "$runs" --exclude=run.lock --exclude=checkpoint.prev.bin \
            --exclude=checkpoint.new.bin -cJf "$new/$point.tar.xz" "$point"
        echo "parked $point ($(du -h "$new/$point.tar.xz" | cut -f1))"
    done
    rm -rf "$parked"
    if [ -n "$(ls -A "$new")" ]; then mv "$new" "$parked"; else rmdir "$new"; fi
}

unpark() {
    local parked=$1 runs=$2 archive point dir tmp newer
    for archive in "$parked"/*.tar.xz; do
        [ -f "$archive" ] || continue
        point=$(basename "$archive" .tar.xz)
        dir="$runs/$point"
        if [ -f "$dir/checkpoint.bin" ]; then
            [ -f "$dir/performance.json" ] && continue
            tmp=$(mktemp -d)
            tar -C "$tmp" -xJf "$archive" "$point/checkpoint.bin"
            newer=no
            [ "$tmp/$point/checkpoint.bin" -nt "$dir/checkpoint.bin" ] && newer=yes
            rm -rf "$tmp"
            [ $newer = yes ] || continue
        fi
        rm -rf "$dir" && mkdir -p "$runs"
        tar -C "$runs" -xJf "$archive"
        echo "$point put back from $archive"
    done
}

case "$1" in
park) park "$2" "$3" ;;
unpark) unpark "$2" "$3" ;;
*) echo "park.sh: unknown command $1 (park or unpark)" >&2; exit 2 ;;
esac
