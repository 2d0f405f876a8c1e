#!/usr/bin/env bash
# The project's queue of long background runs: any session starts or resumes them, and
# stops them with a checkpoint before it ends. An entry is a sweep file (run by `chuteflow
# sweep` with its workers) or a list of single points (a .points file, run one after another
# by scripts/run_points.sh, which resumes and passes SIGTERM on). Each entry runs in
# runs/<name>/ (progress in
# runs/<name>.log) from its own copy of the binary (runs/<name>-bin/chuteflow, made at its
# first start), so that rebuilding the project does not change a sweep under way; delete the
# copy to move an entry to a new build (a point stopped inside its averaging window by a build
# of an older checkpoint format cannot be continued by a newer one, which says so: let such an
# entry finish on its copy). Points checkpoint every 50 sqrt(D/g) or less and a
# sweep skips its finished points, so a later session continues where this one stopped.
# runs/ may not survive the machine: `park` keeps each stopped, unfinished point (its folder
# with its last checkpoint, xz-compressed) in parked/<name>/<point>.tar.xz, to be committed,
# and `start` puts a parked point back where runs/ lacks it or holds an older checkpoint of
# it (or none), so that a lost runs/ costs the steps since the last park, not the points.
#   bash scripts/queue.sh           start or resume every entry
#   bash scripts/queue.sh stop      SIGTERM them (each running point writes its checkpoint)
#                                   and wait until they have exited
#   bash scripts/queue.sh park      replace parked/<name>/ by the entry's unfinished points
#                                   (refused while it runs): commit parked/ afterwards
#   bash scripts/queue.sh status    what runs, and each sweep's last progress line
#   bash scripts/queue.sh start NAME...   only the entries named (likewise stop, park, status)
set -euo pipefail
cd "$(dirname "$0")/.."

# An entry may name the committed folder its finished points are kept in: for a sweep
# (python/bands_collect.py's), when runs/<name>/ is missing (runs/ lost) `start` first rebuilds
# it from there (python/bands_restore.py), so that the sweep continues its chains from the
# committed final states instead of starting over; for a list, a point committed there
# (<folder>/<point>/summary.json) is not run again. A finished sweep whose points are not
# committed one by one leaves the list (reduced_refine: its table is validation/reduced_refine/).
# name | sweep file or .points list | workers (sweeps) | nice (the bands' chain and the
# experiment that may change how its points start first: nice 5 weighs 3x nice 10) | kept in
QUEUE=(
  "bands|examples/bands_sweep.toml|2|5|validation/bands"  # the phase diagram's first bands
  "stress_points|examples/stress_sweep.toml|1|19"          # docs/rheology.md's (26, 4)
  "vl_sensitivity|examples/vl_sensitivity.points|1|10|validation/vl_sensitivity" # the V_L offset
  "regime_search|examples/regime_search.points|1|10|validation/regime_search" # A, S, B, (18, 5) random
  "continuation_check|examples/continuation_check.points|1|12|validation/continuation"
  "chain_velocity|examples/chain_velocity.points|1|5|validation/continuation"
)

running() { [ -f "runs/$1.pid" ] && kill -0 "$(cat "runs/$1.pid")" 2>/dev/null; }

command="${1:-start}"
[ $# -gt 0 ] && shift
only=("$@")
for n in "${only[@]}"; do
    printf '%s\n' "${QUEUE[@]}" | grep -q "^$n|" || { echo "queue.sh: no entry named $n" >&2; exit 2; }
done
for entry in "${QUEUE[@]}"; do
    IFS='|' read -r name sweep jobs niceness kept <<< "$entry"
    if [ ${#only[@]} -gt 0 ] && [[ ! " ${only[*]} " == *" $name "* ]]; then continue; fi
    case "$command" in
    stop)
        if running "$name"; then
            kill -TERM "$(cat "runs/$name.pid")" && echo "$name: stopping"
            for _ in $(seq 120); do running "$name" || break; sleep 1; done
            running "$name" && echo "$name: still running after 120 s" >&2
        fi
        ;;
    park)
        if running "$name"; then echo "$name: running: stop it before parking" >&2; exit 2; fi
        [ -d "runs/$name" ] && bash scripts/park.sh park "runs/$name" "parked/$name" | sed "s/^/$name: /"
        ;;
    status)
        if running "$name"; then state="running (pid $(cat "runs/$name.pid"))"; else state="stopped"; fi
        echo "$name: $state; $(grep 'points\|^t = \|finished' "runs/$name.log" 2>/dev/null | tail -1)"
        ;;
    start)
        if running "$name"; then
            echo "$name: already running (pid $(cat "runs/$name.pid"))"
            continue
        fi
        # A fresh machine (runs/ and the build gone) installs and builds first.
        mkdir -p "runs/$name-bin"
        if [ ! -x "runs/$name-bin/chuteflow" ]; then
            [ -x build/src/chuteflow ] || { bash scripts/install_deps.sh && bash scripts/build.sh; }
            cp build/src/chuteflow "runs/$name-bin/"
        fi
        if [[ $sweep != *.points ]] && [ -n "$kept" ] && [ ! -d "runs/$name" ]; then
            /usr/bin/python3 python/bands_restore.py "$kept" "runs/$name" | tee -a "runs/$name.log"
        fi
        bash scripts/park.sh unpark "parked/$name" "runs/$name" | tee -a "runs/$name.log"
        if [[ $sweep == *.points ]]; then
            CHUTEFLOW="runs/$name-bin/chuteflow" nohup nice -n "$niceness" \
                bash scripts/run_points.sh "$sweep" "runs/$name" $kept >> "runs/$name.log" 2>&1 &
        else
            nohup nice -n "$niceness" "runs/$name-bin/chuteflow" sweep "$sweep" \
                --out "runs/$name" --jobs "$jobs" >> "runs/$name.log" 2>&1 &
        fi
        echo $! > "runs/$name.pid"
        echo "$name: running (pid $!): tail -f runs/$name.log"
        ;;
    *)
        echo "usage: bash scripts/queue.sh [start|stop|park|status] [NAME...]" >&2
        exit 2
        ;;
    esac
done
