#!/usr/bin/env bash
# walker_stability_map --boundary on a 3 x 3 map (xcm -0.004..0.004, m1 0.92..1.08): each column's
# upright run is bisected on both sides where a falling cell bounds it, every switch lies between
# its column's last upright and first falling cell, and each normal is a unit vector pointing from
# upright toward falling (down in m1 for a lower edge, up for an upper one).
# Usage: walker_boundary.sh WALKER_STABILITY_MAP WORK_DIR
set -euo pipefail
binary=$1
work=$2
rm -rf "$work"
"$binary" --threads 2 --cells 3 --xcm-range 0.004 --m1-range 0.08 --boundary --quiet --out "$work" > "$work.out"
if ! grep -q "upright m1 interval through the nominal (xcm = 0): by bisection" "$work.out"; then
  echo "walker_stability_map --boundary printed no interval through the nominal"; cat "$work.out"; exit 1
fi
table="$work/walker_boundary.csv"
edges=$(($(wc -l < "$table") - 1))
if [ "$edges" -lt 3 ]; then echo "expected an edge in each of the 3 columns at least, got $edges"; cat "$work.out"; exit 1; fi
# xcm,edge,m1,normal_xcm,normal_m1,grid_upright_m1,grid_falling_m1,offset_from_grid_halfway_cells,evaluations
awk -F, 'NR > 1 {
  low = $6 < $7 ? $6 : $7; high = $6 < $7 ? $7 : $6
  if (!($3 > low && $3 < high)) { print "edge at xcm " $1 ": m1 " $3 " is not between the grid cells " $6 " and " $7; bad = 1 }
  if (($2 == "lower") != ($7 < $6)) { print "edge at xcm " $1 ": a " $2 " edge with its falling cell at " $7; bad = 1 }
  if ($4 != "") {
    norm = sqrt($4 * $4 + $5 * $5)
    if (norm < 0.999 || norm > 1.001) { print "edge at xcm " $1 ": normal of length " norm; bad = 1 }
    if (($2 == "lower" && $5 >= 0) || ($2 == "upper" && $5 <= 0)) { print "edge at xcm " $1 ": normal (" $4 ", " $5 ") points away from the falling side"; bad = 1 }
    normals++
  }
} END { if (normals < 2) { print "expected normals for at least 2 edges, got " normals + 0; bad = 1 } exit bad }' "$table"
echo "walker_boundary: $edges column edges, each between its grid cells, normals toward falling"
