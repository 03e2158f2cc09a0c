#!/usr/bin/env bash
# make demo: runs the main jobs on the samples (sketch2graph on every plan, align of the six-rooms
# scan with localisation of a walk, a plan across six-rooms and one across two floors) and says
# what it made and where.
set -euo pipefail
bin=$(realpath "${1:?usage: demo.sh path/to/sketchnav}")
root=$(cd "$(dirname "$0")/.." && pwd)
out="$root/build/demo"
mkdir -p "$out"
cd "$root/samples"

run() {
  local name=$1; shift
  echo "== sketchnav sketch2graph $* -o build/demo/$name.graph.json"
  "$bin" sketch2graph "$@" -o "$out/$name.graph.json" \
    --preview "$out/$name.preview.png" --geojson "$out/$name.geojson" --dot "$out/$name.dot" \
    ${LABELS:+--labels "$out/$name.labels.png"}
  "$bin" graph validate "$out/$name.graph.json"
  echo
}

LABELS=1 run six-rooms six-rooms/six-rooms.yaml
run six-rooms-dxf six-rooms/six-rooms.dxf
LABELS=1 run narrow-room narrow-room/narrow-room.yaml
LABELS=1 run slam-office slam-office/slam-office.yaml
run two-floors two-floors/ground.yaml two-floors/first.yaml --floors two-floors/floors.yaml

echo "== sketchnav graph route build/demo/six-rooms.graph.json r3 r6"
"$bin" graph route "$out/six-rooms.graph.json" r3 r6
echo
"$bin" render "$out/two-floors.graph.json" -o "$out/two-floors.svg"
echo

echo "== sketchnav align --graph build/demo/six-rooms.graph.json --cloud six-rooms/scan.pcd (no initial guess)"
"$bin" align --graph "$out/six-rooms.graph.json" --cloud six-rooms/scan.pcd \
  -o "$out/six-rooms.align.json" --overlay "$out/six-rooms.overlay.png" \
  --changes "$out/six-rooms.changes.json"
echo
echo "== sketchnav align locate --poses six-rooms/walk.csv"
"$bin" align locate --graph "$out/six-rooms.graph.json" --align "$out/six-rooms.align.json" \
  --poses six-rooms/walk.csv -o "$out/six-rooms.timeline.json" --csv "$out/six-rooms.timeline.csv"
echo

echo "== sketchnav plan six-rooms from r3 to r1"
"$bin" plan --graph "$out/six-rooms.graph.json" --from 16,7.5 --to r1 \
  -o "$out/six-rooms.plan.json" --png "$out/six-rooms.plan.png"
echo
echo "== sketchnav plan two-floors from r7 (ground floor) to r14 (first floor) by the stairs"
"$bin" plan --graph "$out/two-floors.graph.json" --from 11.4,2.5,ground --to r14 \
  -o "$out/two-floors.plan.json" --png "$out/two-floors.plan.png"
echo
echo "demo outputs are in $out:"
ls -1 "$out" | sed 's/^/  /'
