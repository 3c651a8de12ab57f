#!/bin/sh
# The flow state of every finished steady-range run (docs/dem.md, "Flow states"): `dem state` on
# out/steady/run_<theta>.h5 writes cases/steady/state_<theta>.h5 (the rule's numbers and the bulk
# series per block, 24 kB each) and one row of cases/steady/states.csv, sorted by angle.
# Usage: cases/steady/states.sh [stripes]   (from the repository root, after sweep.sh)
set -e
BIN=${1:-build/bin/stripes}
D=cases/steady
tmp=$(mktemp -d)
for f in $(ls out/steady/done_* | sed 's/.*done_//' | sort -g); do
  "$BIN" dem state out/steady/run_$f.h5 -output $D/state_$f.h5 -csv $tmp/$f.csv > $tmp/$f.txt
done
first=$(ls $tmp/*.csv | head -1)
{ head -1 "$first"; for f in $(ls out/steady/done_* | sed 's/.*done_//' | sort -g); do tail -n +2 $tmp/$f.csv; done; } > $D/states.csv
rm -r "$tmp"
echo "wrote $D/states.csv"
