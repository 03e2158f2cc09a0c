#!/usr/bin/env bash
# Runs the benchmarks of a build folder configured with -DSKETCHNAV_BUILD_BENCHMARKS=ON and writes
# docs/benchmarks.md. Usage: scripts/bench.sh BUILD_DIR   (`make bench` uses build/bench).
set -euo pipefail

BUILD_DIR=${1:?usage: scripts/bench.sh BUILD_DIR}
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BIN="$BUILD_DIR/tests/bench"
OUT="$ROOT/docs/benchmarks.md"
PY=/usr/bin/python3

for prog in sketch_bench sketch_quality; do
  if [[ ! -x "$BIN/$prog" ]]; then
    echo "bench.sh: $BIN/$prog not found; configure with -DSKETCHNAV_BUILD_BENCHMARKS=ON and build" >&2
    exit 1
  fi
done

TMP=$(mktemp -d /tmp/sketchnav_bench.XXXXXX)
trap 'rm -rf "$TMP"' EXIT

echo "== generating plans"
"$BIN/sketch_bench" --write-plans "$TMP" | tee "$TMP/plans.txt"
for size in 1000 4000; do
  echo "== RasterToGraph ${size} x ${size} px (one core, own process for peak memory)"
  "$BIN/sketch_bench" --plans "$TMP" --benchmark_filter="BM_RasterToGraph/${size}" \
    --benchmark_repetitions=3 \
    --benchmark_out="$TMP/raster_${size}.json" --benchmark_out_format=json
done

# Whole processes (issue 17): start-up and loading included, as a user sees them.
SKETCHNAV="$BUILD_DIR/tools/sketchnav/sketchnav"
RES_1000=$(sed -n 's|^plan_1000.png: .*, \([0-9.]*\) m/px,.*|\1|p' "$TMP/plans.txt")
echo "== whole process: sketchnav --version; sketch2graph on the 1000 x 1000 px plan"
ldd "$SKETCHNAV" | wc -l > "$TMP/process_libs.txt"
"$PY" "$ROOT/scripts/whole_process.py" --runs 20 --json "$TMP/process_version.json" -- \
  "$SKETCHNAV" --version
"$PY" "$ROOT/scripts/whole_process.py" --runs 10 --json "$TMP/process_sketch2graph.json" -- \
  "$SKETCHNAV" sketch2graph "$TMP/plan_1000.png" --resolution "$RES_1000" \
  -o "$TMP/plan_1000.graph.json"

echo "== segmentation quality on the synthetic test set"
mkdir -p "$TMP/quality"
"$BIN/sketch_quality" "$TMP/quality" | tee "$TMP/quality.md"
echo "== segmentation quality on office floors"
mkdir -p "$TMP/offices"
"$BIN/sketch_quality" "$TMP/offices" --offices | tee "$TMP/offices.md"

echo "== RasterToGraph on simulated SLAM maps (three export styles)"
SLAM_MD=""
if [[ -x "$BIN/slam_quality" ]]; then
  mkdir -p "$TMP/slam"
  "$BIN/slam_quality" "$TMP/slam" | tee "$TMP/slam.md"
  SLAM_MD="$TMP/slam.md"
fi

echo "== plan clearances against the pixels of simulated SLAM maps"
CLEARANCE_MD=""
if [[ -x "$BIN/plan_clearance" ]]; then
  mkdir -p "$TMP/clearance"
  "$BIN/plan_clearance" "$TMP/clearance" | tee "$TMP/clearance.md"
  CLEARANCE_MD="$TMP/clearance.md"
fi

echo "== raster property: generated and perturbed plans through RasterToGraph"
PROPERTY_MD=""
if [[ -x "$BIN/raster_property" ]]; then
  mkdir -p "$TMP/property"
  "$BIN/raster_property" "$TMP/property" --cases 3000 | tee "$TMP/property.md"
  PROPERTY_MD="$TMP/property.md"
fi

echo "== alignment accuracy on simulated scans of the samples"
ALIGN_MD=""
if [[ -x "$BIN/align_quality" ]]; then
  "$BIN/align_quality" 2> >(grep -v '^\[pcl::' >&2) | tee "$TMP/align.md"
  ALIGN_MD="$TMP/align.md"
fi

echo "== whole commands on a 250 m x 200 m office floor (own processes: time and peak memory)"
LARGE_MD=""
SKETCHNAV="$BUILD_DIR/tools/sketchnav/sketchnav"
if [[ -x "$BIN/align_quality" && -x "$SKETCHNAV" ]]; then
  LARGE="$TMP/large"
  mkdir -p "$LARGE"
  TRUTH=$("$BIN/align_quality" --write-large "$LARGE")
  timed() {  # timed NAME COMMAND...: runs it under /usr/bin/time -v, keeps its stdout / stderr
    local name=$1; shift
    /usr/bin/time -v -o "$LARGE/$name.time" "$@" >"$LARGE/$name.out" 2>"$LARGE/$name.err"
    cat "$LARGE/$name.out"
  }
  timed sketch2graph "$SKETCHNAV" sketch2graph "$LARGE/large.dxf" -o "$LARGE/large.graph.json"
  timed align "$SKETCHNAV" align --graph "$LARGE/large.graph.json" --cloud "$LARGE/large-scan.pcd" \
    -o "$LARGE/large.align.json"
  # From the scan's corridor to the region whose task point is farthest from it.
  TO=$("$PY" - "$LARGE/large.graph.json" $TRUTH <<'PYEOF'
import json, math, sys
g = json.load(open(sys.argv[1]))
x, y = float(sys.argv[2]), float(sys.argv[3])
far = max(g["regions"], key=lambda r: math.hypot(r["task_point"][0] - x, r["task_point"][1] - y))
print(far["id"])
PYEOF
)
  read -r TX TY _ <<<"$TRUTH"
  timed plan "$SKETCHNAV" plan --graph "$LARGE/large.graph.json" --from "$TX,$TY" --to "$TO" \
    -o "$LARGE/large.plan.json"
  "$PY" - "$LARGE" "$TO" $TRUTH >"$TMP/large.md" <<'PYEOF'
import json, math, re, sys
d, to = sys.argv[1], sys.argv[2]
tx, ty, tyaw, w, h = map(float, sys.argv[3:8])
def usage(name):
    t = open(f"{d}/{name}.time").read()
    wall = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (\S+)", t).group(1)
    secs = sum(float(p) * 60 ** i for i, p in enumerate(reversed(wall.split(":"))))
    cpu = float(re.search(r"User time \(seconds\): (\S+)", t).group(1)) + float(
        re.search(r"System time \(seconds\): (\S+)", t).group(1))
    rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", t).group(1)) / 1024
    return secs, cpu, rss
g = json.load(open(f"{d}/large.graph.json"))
a = json.load(open(f"{d}/large.align.json"))
p = json.load(open(f"{d}/large.plan.json"))
pose = a["best"]["pose"]
terr = math.hypot(pose["x_m"] - tx, pose["y_m"] - ty) * 100
yerr = abs(math.remainder(pose["yaw_rad"] - tyaw, 2 * math.pi)) * 180 / math.pi
grids = next((l for l in open(f"{d}/align.out") if l.startswith("grids:")), "").strip()
rows = [
    ("sketch2graph large.dxf", f"{len(g['regions'])} regions, {len(g['portals'])} portals"),
    ("align (no guess)", f"error {terr:.1f} cm, {yerr:.3f} deg; ambiguous {str(a['ambiguous']).lower()}; "
     f"notes {len(a.get('notes', []))}"),
    (f"plan to {to}", f"resolution {p['request']['resolution_m']} m, route {len(p['route']['regions'])} regions, "
     f"{p['summary']['length_m']:.1f} m"),
]
print(f"Office floor {w:.1f} m x {h:.1f} m (16 corridor wings of 55 offices a side), its DXF, and a")
print("2D scan (1440 beams, 30 m, 2 cm noise, 10 % outliers) from a corridor; every command with")
print("default options. Peak memory = maximum resident set size (`/usr/bin/time -v`).")
print("")
print("| command | wall time (s) | CPU time (s) | peak memory (MB) | result |")
print("|---|---|---|---|---|")
for (name, result), key in zip(rows, ["sketch2graph", "align", "plan"]):
    secs, cpu, rss = usage(key)
    print(f"| {name} | {secs:.2f} | {cpu:.2f} | {rss:.0f} | {result} |")
print("")
print(f"align's {grids}")
PYEOF
  cat "$TMP/large.md"
  LARGE_MD="$TMP/large.md"
fi

echo "== change detection on simulated scans of changed buildings"
CHANGES_MD=""
if [[ -x "$BIN/changes_quality" ]]; then
  "$BIN/changes_quality" | tee "$TMP/changes.md"
  CHANGES_MD="$TMP/changes.md"
fi

# Other benchmark programs of the folder: run with their defaults, results kept as JSON.
others=()
for prog in "$BIN"/*_bench; do
  name=$(basename "$prog")
  [[ -x "$prog" && "$name" != sketch_bench ]] || continue
  echo "== $name"
  "$prog" --benchmark_out="$TMP/other_${name}.json" --benchmark_out_format=json
  others+=("$TMP/other_${name}.json")
done

CPU=$(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //' || echo unknown)
NPROC=$(nproc)
DATE=$(date -u +%F)
COMMIT=$(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown)

SLAM_MD="$SLAM_MD" CLEARANCE_MD="$CLEARANCE_MD" PROPERTY_MD="$PROPERTY_MD" ALIGN_MD="$ALIGN_MD" CHANGES_MD="$CHANGES_MD" LARGE_MD="$LARGE_MD" "$PY" - "$TMP" "$OUT" "$CPU" "$NPROC" "$DATE" "$COMMIT" "${others[@]}" <<'EOF'
import json, os, sys
tmp, out, cpu, nproc, date, commit = sys.argv[1:7]
others = sys.argv[7:]
lines = []
w = lines.append
w("# Benchmarks")
w("")
w("Generated by `make bench` (scripts/bench.sh); do not edit by hand.")
w("")
w(f"- date: {date}; commit: {commit}")
w(f"- machine: {cpu}, {nproc} logical cores (benchmarks run on one: `cv::setNumThreads(1)`)")
w("- build: Release (CMake preset `bench`)")
w("")
w("## RasterToGraph speed (issue 2, sec. 6)")
w("")
w("Generated architectural office plans (corridor wings, text, door arcs, windows) on a square")
w("canvas; time per conversion including reading and decoding the PNG; peak memory is the")
w("process's `ru_maxrss` (one process per size). Recall / precision score the plan's own")
w("segmentation against the generator's ground truth (Bormann et al. 2016).")
w("")
w("`met` compares the CPU time of the (single-threaded) conversion with the target (the median of")
w("three repetitions, each the mean of its iterations); the wall time is shown beside it and is")
w("larger when other jobs share the machine while the benchmark runs.")
w("")
w("| plan | resolution | GT rooms | regions | CPU time (s) | wall time (s) | target (s) | met | peak memory (MB) | recall | precision | iterations |")
w("|---|---|---|---|---|---|---|---|---|---|---|---|")
targets = {1000: 0.15, 4000: 2.0}
for size in (1000, 4000):
    path = os.path.join(tmp, f"raster_{size}.json")
    with open(path) as f:
        data = json.load(f)
    # Three repetitions in one process: the median's row (a VM's page-fault and reclaim cost
    # swings single runs by tens of per cent); a run without aggregates gives its one row.
    rows = [b for b in data["benchmarks"] if b.get("aggregate_name") == "median"]
    rows = rows or [b for b in data["benchmarks"] if b.get("run_type") != "aggregate"]
    for b in rows:
        if "error_message" in b:
            w(f"| {size} x {size} px | | | error: {b['error_message']} | | | {targets[size]} | no | | | | |")
            continue
        unit = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b.get("time_unit", "ns")]
        wall = b["real_time"] * unit
        cpu = b["cpu_time"] * unit
        met = "yes" if cpu <= targets[size] else "**no**"
        w(f"| {size} x {size} px | {b['resolution_cm']:.1f} cm/px | {b['gt_rooms']:.0f} | {b['regions']:.0f} | {cpu:.3f} | {wall:.3f} | {targets[size]} | {met} | {b['peak_rss_MB']:.0f} | {b['recall']:.3f} | {b['precision']:.3f} | {b['iterations']} |")
w("")
w("The reference implementation of the 2016 survey needs 1.6 s (morphological) to 13 s (Voronoi)")
w("per map of the 1000 x 1000 px kind.")
w("")
w("## Whole process: start-up and sketch2graph (issue 17)")
w("")
w("The `sketchnav` binary of this build run as a user runs it, from exec to exit (the dynamic")
w("loader, static initialisers, reading the PNG, writing the graph), by scripts/whole_process.py:")
w("each run one child (posix_spawn, wait4), wall time from a monotonic clock around it, CPU time")
w("(user + system) and peak resident memory (ru_maxrss) from the kernel's accounting of that child;")
w("one warm-up run, then 20 runs (`--version`) or 10 (`sketch2graph`, on the 1000 x 1000 px plan")
w("above, at its resolution). As in the RasterToGraph table, `met` compares the median CPU time")
w("with the target: it is the wall time the command needs on a free core (files are in the page")
w("cache), while the wall times beside it grow when other jobs share the machine.")
w("")
with open(os.path.join(tmp, "process_libs.txt")) as f:
    libs = f.read().strip()
w(f"Shared libraries loaded (`ldd sketchnav | wc -l`): {libs}.")
w("")
w("| command | wall min (s) | wall median (s) | CPU median (s) | peak memory median (MB) | target (s) | met | runs |")
w("|---|---|---|---|---|---|---|---|")
for name, label, target in (("version", "`sketchnav --version`", 0.030),
                            ("sketch2graph", "`sketchnav sketch2graph` 1000 x 1000 px plan", 0.15)):
    with open(os.path.join(tmp, f"process_{name}.json")) as f:
        p = json.load(f)
    met = "yes" if p["cpu_s"]["median"] <= target else "**no**"
    w(f"| {label} | {p['wall_s']['min']:.4f} | {p['wall_s']['median']:.4f} | {p['cpu_s']['median']:.4f} | {p['peak_rss_MB']['median']:.0f} | {target} | {met} | {p['runs']} |")
w("")
w("## Room-segmentation quality (issue 2, sec. 6)")
w("")
w("RasterToGraph on the labelled synthetic test set (`QualityTestSet()` in")
w("lib/fixtures/include/sketchnav/fixtures/synth.hpp, generated by seed at run time), scored as in")
w("Bormann et al., ICRA 2016: recall = mean over ground-truth rooms of the share covered by the")
w("best-overlapping region; precision = mean over regions of the share inside the best-overlapping")
w("room; wall, outside and door-opening pixels are ignored. Target: >= 0.95 / 0.95 without furniture")
w("clutter, >= 0.90 / 0.90 with (the best published methods reach about 95/95 and 87/95).")
w("")
with open(os.path.join(tmp, "quality.md")) as f:
    lines.extend(f.read().rstrip("\n").split("\n"))
w("")
w("The regression test (tests/unit/sketch/segmentation_quality_test.cpp) holds the target on every")
w("map. Hatched walls count as solid (enclosed pockets narrower than a door are filled), so door")
w("swings are dropped as thin lines; stair treads and other fields of parallel thin lines are fill,")
w("not wall; words (free-standing thin-line drawings, touching letters) go before gaps are closed;")
w("lines are one pixel wide at any resolution and walls one pixel thicker than them keep their")
w("straight strokes; the wall thickness is measured on strokes only, so SLAM furniture does not")
w("inflate it. On a wider random set (`sketch_quality DIR --wide 120 [--seed S]`: every layout,")
w("walls 0.05-0.5 m thin / thick / hatched, doors 0.6-1.8 m, 2-8 cm/px, SLAM noise, furniture)")
w("6 (seed 1) and 4 (seed 2) of 120 maps are below target: noisy 1-3 px SLAM walls at coarse")
w("resolution, thick-walled stairwells (treads kept as wall) and walls as thin as their swings.")
w("")
w("## Room segmentation on office floors (issue 17)")
w("")
w("`sketch_quality DIR --offices`: the labelled office-floor set (`OfficeFloorTestSet()` in")
w("lib/sketch/include/sketchnav/sketch/synth.hpp), clean black-and-white building maps like those")
w("of Bormann et al. 2016: corridor networks (straight, L, T, U; 1.4-2.5 m wide) lined with small")
w("offices (2.5-4 m) behind 0.8-1.2 m doors at most 0.2 m narrower than the corridor, suites and")
w("labs or halls joined by 1.5-3 m openings, at 2-10 cm/px; furnished versions with shelves, desks")
w("and cabinets against the walls, chairs and tables as filled blobs (15 % of the floor; the ground")
w("truth keeps their pixels in the room, so recall, precision and IoU are scored over the rooms'")
w("whole area); two of the floors as SLAM maps. Mean IoU = mean over rooms of the intersection over")
w("union with the best region. Targets (means): 0.97 / 0.97 / 0.90 unfurnished, 0.90 / 0.96 / 0.85")
w("furnished; the best published method (Voronoi) reaches 0.95 / 0.96 / 0.89 and 0.87 / 0.96 / 0.81")
w("on the real maps of that paper.")
w("")
with open(os.path.join(tmp, "offices.md")) as f:
    lines.extend(f.read().rstrip("\n").split("\n"))
w("")
w("The regression test (OfficeFloorQuality in tests/unit/sketch/segmentation_quality_test.cpp)")
w("holds the targets on eight of the maps.")
slam_md = os.environ.get("SLAM_MD", "")
if slam_md:
    w("")
    w("## Raster pipeline on simulated SLAM maps (issue 17)")
    w("")
    w("`slam_quality` (tests/bench/slam_quality.cpp): the buildings of `SlamTestSet()`")
    w("(lib/fixtures/include/sketchnav/fixtures/synth_slam.hpp) mapped as SLAM maps them: lib/sim's 2D")
    w("LiDAR (720 beams, 2 cm noise, 0.2 % outliers, 10-25 m range) along a tour from room to room")
    w("through the doors (some rooms only seen from their doorway), windows open to the laser,")
    w("furniture (tables as legs), walking people, a drifting insertion pose (a few cm), a log-odds")
    w("grid thresholded as map_saver does. Each map exported as map_server trinary PGM + YAML,")
    w("black-and-white PGM + YAML (unknown black) and a grey-unknown PNG (unknown 128, resolution")
    w("given), converted by RasterToGraph as `sketch2graph` does. exit = the CLI's exit code (5: the")
    w("graph fails ValidateGraph); recall / precision as above against the known cells of each")
    w("room; mean IoU per room; coverage = share of the free cells inside the building (occupied")
    w("cells closed with a 1.5 m disc, holes filled) that some region's polygon covers;")
    w("connected = the region graph is connected through its portals.")
    w("")
    with open(slam_md) as f:
        lines.extend(f.read().rstrip("\n").split("\n"))
clearance_md = os.environ.get("CLEARANCE_MD", "")
if clearance_md:
    w("")
    w("## Plan clearances against the map's pixels (issue 17)")
    w("")
    w("`plan_clearance` (tests/bench/plan_clearance.cpp): each building of `SlamTestSet()` mapped")
    w("as above, exported as trinary PGM + YAML, converted by RasterToGraph and flown by")
    w("plan::PlanMission (what `sketchnav plan` runs) from the largest region's task point to up to")
    w("six other regions. For every profile sample, the distance to the nearest occupied pixel of")
    w("the exported map (its square) is measured on the pixels and compared with the two clearances")
    w("the plan reports: the planning grid's field (`clearance_m`) and the exact distance to the")
    w("graph's walls (`wall_clearance_m`), both capped by floor and ceiling. \"above it\" is how much")
    w("a reported clearance exceeds the truth (at most one pixel is the target), \"below it\" how")
    w("much the truth exceeds the wall clearance (walls lie inside the obstacle pixels: <= 0).")
    w("")
    with open(clearance_md) as f:
        lines.extend(f.read().rstrip("\n").split("\n"))
property_md = os.environ.get("PROPERTY_MD", "")
if property_md:
    w("")
    w("## Raster property test (issue 17)")
    w("")
    w("`raster_property` (tests/bench/raster_property.cpp): 3000 plans of")
    w("lib/fixtures/include/sketchnav/fixtures/raster_property.hpp (seed 1): architectural drawings,")
    w("rendered occupancy maps and simulated SLAM runs of synthetic buildings at 0.02-0.2 m/px, at most")
    w("300 x 300 px, with random wall thickness, resampling, rotation by any angle (nearest or")
    w("bilinear), trinary / black-and-white / grey-unknown exports, clutter (blobs, strokes, text),")
    w("salt-and-pepper and Gaussian noise, crops through rooms; each converted by RasterToGraph and")
    w("validated. refused = exit 3 (no enclosed region or no walls: crops whose rooms all touch the border);")
    w("invalid = the graph fails ValidateGraph (must be 0); the repair net's actions are counted from")
    w("the conversion's warnings (items, and cases in which they occur). Time: generating the plans")
    w("and converting them (writing and reading the files included), one core.")
    w("")
    with open(property_md) as f:
        lines.extend(f.read().rstrip("\n").split("\n"))
align_md = os.environ.get("ALIGN_MD", "")
if align_md:
    w("")
    w("## Alignment (issue 3, \"Accuracy, speed and determinism\")")
    w("")
    w("`align_quality` (tests/bench/align_quality.cpp): the samples' graphs (DXF, slam-office from")
    w("its PGM) are the world of the LiDAR simulator (lib/sim): 2D scanner 1440 beams / 360 deg or")
    w("VLP-16-like 16 x 1800, 30 m range, range noise sigma 2 cm, the stated share of outliers; the")
    w("sensor at a seeded random pose (room, position >= 0.5 m from walls, yaw uniform) at flight")
    w("height. Partial views close the doors of the scanned room(s) with walls. Obstacles: one box")
    w("and two people (cylinders r = 0.25 m, 1.75 m) per region, none in the sketch. Sketch errors:")
    w("the longest wall piece 0.3 m off in the building; the building 3 % larger than the sketch")
    w("(sim2). Align() runs from an unknown pose (global search). success = error < 10 cm and")
    w("< 1 deg; ambiguous = Align flagged the result ambiguous; confident wrong = not a success and")
    w("not flagged. Errors over all scans (median / p95). CPU = process CPU time of one Align()")
    w("call (model built inside); the stage times are those stages run alone. Baselines: plain PCL")
    w("ICP (RunIcp) from identity, and from our global search's best hypothesis.")
    w("Targets: success >= 98 % when the scan covers >= two rooms, else ambiguity, never confident")
    w("wrong; median <= 2 cm / 0.2 deg; refinement <= 10 ms, global initialisation <= 200 ms.")
    w("")
    with open(align_md) as f:
        lines.extend(f.read().rstrip("\n").split("\n"))
large_md = os.environ.get("LARGE_MD", "")
if large_md:
    w("")
    w("## Large floors: whole commands (issue 17)")
    w("")
    with open(large_md) as f:
        lines.extend(f.read().rstrip("\n").split("\n"))
changes_md = os.environ.get("CHANGES_MD", "")
if changes_md:
    w("")
    w("## Change detection (issue 3, \"Changes\")")
    w("")
    w("`changes_quality` (tests/bench/changes_quality.cpp): simulated 2D scans (VLP-16 in the last")
    w("case; 10 % outliers, 2 cm noise) of the samples where the building differs from the sketch:")
    w("one box (0.4-1.2 m) and two people (r 0.2-0.3 m) per region; an interior wall next to the")
    w("scanned room gone (every face and piece of it within 5 deg and 0.45 m); a doorway of the")
    w("scanned room closed by a box. DetectChanges")
    w("runs at the true pose (the stage alone) and at Align's pose from no guess (the chain of")
    w("`sketchnav align --changes`). A truth obstacle is visible when >= 10 returns hit it; found")
    w("when a reported box (grown 0.1 m) overlaps its footprint; precision = reported obstacles")
    w("overlapping a truth one. change found = the gone wall reported as removed / the closed")
    w("doorway reported as blocked. False reports are per scan. Align flagged ambiguous: share of")
    w("scans whose pose Align marked ambiguous (a wrong room among look-alikes shows up there).")
    w("")
    with open(changes_md) as f:
        lines.extend(f.read().rstrip("\n").split("\n"))
for path in others:
    name = os.path.basename(path)[len("other_"):-len(".json")]
    with open(path) as f:
        data = json.load(f)
    w("")
    w(f"## {name}")
    w("")
    # Repeated benchmarks report aggregates only: their median rows are kept.
    rows = [b for b in data["benchmarks"]
            if b.get("run_type") != "aggregate" or b.get("aggregate_name") == "median"]
    keys = []
    for b in rows:
        for k in b:
            if k not in keys and k not in ("name", "family_index", "per_family_instance_index", "run_name",
                                           "run_type", "repetitions", "repetition_index", "threads",
                                           "aggregate_name", "aggregate_unit",
                                           "iterations", "real_time", "cpu_time", "time_unit"):
                keys.append(k)
    w("CPU time per iteration (one thread); wall time is larger when other jobs share the machine.")
    w("")
    w("| benchmark | CPU time | iterations | " + " | ".join(keys) + " |")
    w("|---|---|---|" + "---|" * len(keys))
    for b in rows:
        vals = []
        for k in keys:
            v = b.get(k, "")
            vals.append(f"{v:.4g}" if isinstance(v, float) else str(v))
        w(f"| {b['name']} | {b['cpu_time']:.3f} {b.get('time_unit', 'ns')} | {b['iterations']} | " + " | ".join(vals) + " |")
with open(out + ".tmp", "w") as f:
    f.write("\n".join(lines) + "\n")
os.replace(out + ".tmp", out)
print(f"wrote {out}")
EOF
