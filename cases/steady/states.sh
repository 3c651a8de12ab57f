#!/bin/sh
# The flow state of every finished steady-range run (docs/dem.md, "Flow states"): `dem state` on
# <dir>/run_<theta>.h5 writes cases/steady/state<tag>_<theta>.h5 (the rule's numbers and the bulk
# series per block, 24 kB each) and one row of cases/steady/states<tag>.csv, sorted by angle.
# Usage: cases/steady/states.sh [stripes] [dir] [tag]   (from the repository root, after sweep.sh or
#        boxes.sh; defaults: build/bin/stripes, out/steady, no tag; e.g. out/steady_w16 _w16)
set -e
BIN=${1:-build/bin/stripes}
DIR=${2:-out/steady}
TAG=${3:-}
D=cases/steady
tmp=$(mktemp -d)
angles=$(ls $DIR/done_* | sed 's/.*done_//' | sort -g)
for f in $angles; do
  "$BIN" dem state $DIR/run_$f.h5 -output "$D/state${TAG}_$f.h5" -csv $tmp/$f.csv > $tmp/$f.txt
done
first=$(ls $tmp/*.csv | head -1)
{ head -1 "$first"; for f in $angles; do tail -n +2 $tmp/$f.csv; done; } > "$D/states$TAG.csv"
rm -r "$tmp"
echo "wrote $D/states$TAG.csv"
