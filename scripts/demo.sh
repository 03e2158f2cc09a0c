#!/usr/bin/env bash
# make demo: runs sketch2graph on every sample and says what it made and where.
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
echo "demo outputs are in $out:"
ls -1 "$out" | sed 's/^/  /'
