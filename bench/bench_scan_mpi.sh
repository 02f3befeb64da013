#!/bin/bash
# MPI speed-up of curvefold scan: the same 2-D scan on 1 and 2 processes (1 thread each).
# usage: bench_scan_mpi.sh CURVEFOLD PROBLEMS_DIR
set -eu
CF=$1
P=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
if ! "$CF" --version | grep -q '(scan across processes: mpi)'; then
  echo "# curvefold was built without MPI: no MPI benchmark"
  exit 0
fi
echo "# scene grid processes seconds"
for np in 1 2; do
  s=$(date +%s.%N)
  mpirun --allow-run-as-root --oversubscribe -np $np "$CF" scan "$P/wavy.yaml" --x crease.folded.tau=-0.5:0.5:200 \
    --y t=0.5:1:200 --threads 1 --quiet --out "$T/np$np" > /dev/null
  e=$(date +%s.%N)
  printf 'wavy 200x200 %d %.3f\n' $np "$(echo "$e - $s" | bc -l)"
done
cmp -s "$T/np1/scan.csv" "$T/np2/scan.csv" && echo "# 1 and 2 processes: identical scan.csv"
