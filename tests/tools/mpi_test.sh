#!/bin/sh
# `mpirun -n 3 multinav compare|train` (issue 27) against one process: compare's output byte for
# byte, train's network file, curve and checkpoint; a signal ends every rank with nothing written;
# --resume of a stopped MPI training with another K; bad input ends every rank with status 2 and
# writes nothing. Usage: mpi_test.sh MULTINAV MPIEXEC
set -eu
multinav=$1
mpiexec=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cd "$dir"
mpi() { n=$1; shift; "$mpiexec" --allow-run-as-root --oversubscribe -n "$n" "$@"; }
fail() { echo "FAIL: $*" >&2; exit 1; }
compare="compare --random 12 --robots 8 --seed 5 --planners nn,pfm,orca --strategies 1,2 --threads 1"
"$multinav" $compare --format json --no-timings --quiet >one-compare.json
mpi 3 "$multinav" $compare --format json --no-timings --quiet >three-compare.json
cmp one-compare.json three-compare.json || fail "compare: json differs under mpirun -n 3"
mpi 3 "$multinav" $compare --format md --no-timings --quiet --out three-compare.md
"$multinav" $compare --format md --no-timings --quiet --out one-compare.md
cmp one-compare.md three-compare.md || fail "compare: md differs under mpirun -n 3"
# Progress comes from rank 0 alone: one final line.
mpi 3 "$multinav" $compare --format csv --no-timings --out three.csv 2>progress.txt
[ "$(grep -c 'compare: 72/72 runs' progress.txt)" -eq 1 ] || fail "compare: progress not from rank 0 alone"
# A signal: every rank stops, nothing is written. The compare is far longer than the wait (some
# minutes of work; 800 runs of 8 robots took under 2 s on an idle machine and finished first).
"$mpiexec" --allow-run-as-root --oversubscribe -n 3 "$multinav" compare --random 1000 --robots 32 \
  --planners pfm,orca --threads 1 --quiet --out stopped.md &
pid=$!
sleep 2
kill -INT $pid
status=0
wait $pid || status=$?
[ "$status" -ne 0 ] || fail "stopped compare exited 0"
[ ! -e stopped.md ] || fail "a stopped compare wrote its output"
ls | grep -q '^stopped\.md' && fail "a stopped compare left a temporary file"
status=0
mpi 3 "$multinav" compare --random 2 --planners nn,bogus --out bad.md 2>err.txt || status=$?
[ "$status" -eq 2 ] || fail "compare, bad input: status $status, expected 2"
[ ! -e bad.md ] || fail "compare, bad input wrote output"

train="--scenes 6 --population 12 --generations 5 --threads 1 --quiet"

"$multinav" train $train --out one.json --curve one.csv --checkpoint one.ckpt
mpi 3 "$multinav" train $train --out three.json --curve three.csv --checkpoint three.ckpt
cmp one.json three.json || fail "train: network differs under mpirun -n 3"
cmp one.csv three.csv || fail "train: curve differs under mpirun -n 3"
# The checkpoints differ only in the output paths they name.
sed 's/three\./one./g' three.ckpt | cmp - one.ckpt || fail "train: checkpoint differs"

# Stopped under K = 3 (SIGINT once a generation's checkpoint exists), resumed under K = 2. The
# trainings are far longer than the test waits, so the stops do not depend on the machine's speed
# (with 400 generations an idle machine finished the resumed one before the signal was sent).
long=100000
# (mpirun itself in the background, so that $! is its process: a background shell ignores SIGINT.)
"$mpiexec" --allow-run-as-root --oversubscribe -n 3 "$multinav" train --scenes 6 --population 12 \
  --generations $long --threads 1 --quiet --out long.json --checkpoint long.ckpt &
pid=$!
i=0
while [ ! -s long.ckpt ] && [ $i -lt 600 ]; do sleep 0.1; i=$((i + 1)); done
kill -INT $pid
status=0
wait $pid || status=$?
[ "$status" -ne 0 ] || fail "stopped training exited 0"
[ ! -e long.json ] || fail "a stopped training wrote its network"
gen=$(sed 's/.*"generation":\([0-9]*\).*/\1/' long.ckpt)
[ "$gen" -lt "$long" ] || fail "the training was not stopped"
# The checkpoint's own generation count is kept on resume; one process to the same end for
# comparison.
"$mpiexec" --allow-run-as-root --oversubscribe -n 2 "$multinav" train --resume long.ckpt \
  --threads 1 --quiet --generations $long &
pid=$!
sleep 1
kill -INT $pid
wait $pid || true
gen2=$(sed 's/.*"generation":\([0-9]*\).*/\1/' long.ckpt)
[ "$gen2" -ge "$gen" ] || fail "resume under K = 2 went back from generation $gen to $gen2"
cp long.ckpt resumed.ckpt
sed 's/"generations":'"$long"'/"generations":'"$((gen2 + 2))"'/' resumed.ckpt >short.ckpt
grep -q '"generations":'"$((gen2 + 2))" short.ckpt || fail "the resumed checkpoint's generation count was not found"
mpi 2 "$multinav" train --resume short.ckpt --threads 1 --quiet --out resumed.json
"$multinav" train --scenes 6 --population 12 --generations $((gen2 + 2)) --threads 1 --quiet \
  --out straight.json
cmp resumed.json straight.json || fail "stop under K = 3 and resume under K = 2 differ"

# Bad input: every rank ends with status 2 and nothing is written.
status=0
mpi 3 "$multinav" train --population 1 --out bad.json 2>err.txt || status=$?
[ "$status" -eq 2 ] || fail "bad input: status $status, expected 2"
[ ! -e bad.json ] || fail "bad input wrote output"
echo "mpi_test: ok"
