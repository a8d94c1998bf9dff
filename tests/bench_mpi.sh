#!/usr/bin/env bash
# make bench-mpi: the default job (pump-default, 142 speeds x 450 revolutions, both methods) with
# N = 1 and N = 2 ranks of the MPI build, one OpenMP thread per rank, in independent and continuation mode:
# wall time, speed-up, per-rank busy time, and a check that both give the same results.json (timings
# masked). Then the projection to 8, 64 and 512 ranks (tests/mpi_projection.c) from the per-item costs of
# the N = 1 independent run. Each configuration runs BENCH_MPI_REPS (3) times, the fastest is kept: the
# machine may be shared. Results stay in build/bench-mpi/ for a look afterwards.
set -eu
RBS_MPI=${RBS_MPI:-build/mpi/rbsreport}
PROJ=${PROJ:-build/tests/mpi_projection}
RUN=${MPIRUN:-mpirun --oversubscribe}
[ "$(id -u)" = 0 ] && case "$RUN" in *allow-run-as-root*) ;; *) RUN="$RUN --allow-run-as-root" ;; esac
V=templates/variants/pump-default.ini
REPS=${BENCH_MPI_REPS:-3}
D=build/bench-mpi
rm -rf "$D"
mkdir -p "$D"
now() { date +%s.%N; }
field() { # FILE KEY: a number of the top-level "timings" object
    python3 tests/results_json.py get "$1" "timings.$2"
}
array() { # FILE KEY: the values of a timings array, space separated, 2 decimals
    python3 -c 'import json,sys; print(" ".join("%.2f" % x for x in json.load(open(sys.argv[1]))["timings"][sys.argv[2]]))' "$1" "$2"
}
echo "bench-mpi: $RBS_MPI sweep $V --threads 1 --quiet, on $(nproc) cores, fastest of $REPS; load average now: $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%-13s %5s %8s %8s %8s %8s  %-18s %-18s %s\n' mode ranks wall[s] speedup sweep[s] speedup "busy/rank [s]" "cpu/rank [s]" "finish[s]"
for mode in independent continuation; do
    w1= s1=
    for n in 1 2; do
        out=$D/$mode-n$n w=
        for rep in $(seq "$REPS"); do # the fastest of REPS runs (the machine may be shared)
            t0=$(now)
            $RUN -q -n $n "$RBS_MPI" sweep $V --mode $mode --threads 1 --quiet -o "$out.try" >"$out.log" 2>&1 ||
                { echo "bench-mpi: $mode N=$n failed:"; cat "$out.log"; exit 1; }
            t1=$(now)
            wt=$(awk -v a="$t0" -v b="$t1" 'BEGIN{print b - a}')
            if [ -z "$w" ] || awk -v a="$wt" -v b="$w" 'BEGIN{exit !(a < b)}'; then w=$wt; rm -rf "$out"; mv "$out.try" "$out"; else rm -rf "$out.try"; fi
        done
        sw=$(field "$out/results.json" wall_seconds)
        [ -z "$w1" ] && w1=$w s1=$sw
        printf '%-13s %5d %8.2f %8.2f %8.2f %8.2f  %-18s %-18s %.2f\n' $mode $n "$w" "$(awk -v a="$w1" -v b="$w" 'BEGIN{print a / b}')" \
            "$sw" "$(awk -v a="$s1" -v b="$sw" 'BEGIN{print a / b}')" "$(array "$out/results.json" rank_busy_seconds)" \
            "$(array "$out/results.json" rank_cpu_seconds)" "$(field "$out/results.json" finish_seconds)"
    done
    if cmp -s <(python3 tests/results_json.py mask-timings "$D/$mode-n1/results.json") \
        <(python3 tests/results_json.py mask-timings "$D/$mode-n2/results.json") &&
        cmp -s "$D/$mode-n1/results.bin" "$D/$mode-n2/results.bin"; then
        echo "  $mode: N = 2 results.json identical to N = 1 (timings masked)"
    else
        echo "  $mode: N = 2 results.json DIFFERS from N = 1"; exit 1
    fi
done
echo "wall = the whole mpirun command (0.5 s of it is MPI start-up); sweep = timings.wall_seconds (sweep + finish);"
echo "busy = seconds each rank spent computing items; finish = rank 0's events and history re-runs, serial"
echo
"$PROJ" "$D/independent-n1/results.json" "$D/independent-n2/results.json" --variants 50 --step 1 --ranks 8,64,512
