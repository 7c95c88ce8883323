#!/usr/bin/env bash
# gesturetrace vs Blender Cycles on the SAME exported animation (issue 5): wall time per frame and image
# agreement (each renderer against a 16x-spp reference of its own; the two renderers against each other
# on a Lambertian version of the scene with identical lights). Prints a Markdown table; raw numbers in
# OUT/results.json. Usage:
#   tools/cycles-benchmark.sh [--build DIR] [--out DIR] [--scene FILE] [--spp N] [--frames 1-24]
#                             [--ref-frames 1,12] [--ref-factor 16] [--threads 2] [--resolution 640x480]
set -euo pipefail

here="$(cd "$(dirname "$0")/.." && pwd)"
build="$here/build"
out="/tmp/gt-cycles-benchmark"
scene="$here/scenes/benchmark.json"
spp=4
frames="1-24"
ref_frames="1,12"
ref_factor=16
threads=2
resolution="640x480"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --scene) scene="$2"; shift 2 ;;
    --spp) spp="$2"; shift 2 ;;
    --frames) frames="$2"; shift 2 ;;
    --ref-frames) ref_frames="$2"; shift 2 ;;
    --ref-factor) ref_factor="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --resolution) resolution="$2"; shift 2 ;;
    -h|--help) sed -n 2,8p "$0"; exit 0 ;;
    *) echo "cycles-benchmark: unknown argument $1" >&2; exit 2 ;;
  esac
done

gt="$build/gesturetrace"
agree="$build/tools/image_agreement"
py=/usr/bin/python3  # Debian's python3 (numpy for Blender lives there)
for f in "$gt" "$agree"; do [[ -x "$f" ]] || { echo "cycles-benchmark: $f not built" >&2; exit 2; }; done
command -v blender >/dev/null || { echo "cycles-benchmark: blender not installed" >&2; exit 77; }

mkdir -p "$out"
log="$out/log.txt"
: >"$log"
ref_spp=$((spp * ref_factor))
max_depth=$("$py" -c "import json,sys; print(json.load(open(sys.argv[1])).get('render',{}).get('max_depth',8))" "$scene")
seed=$("$py" -c "import json,sys; print(json.load(open(sys.argv[1])).get('render',{}).get('seed',1))" "$scene")
glb="$out/benchmark.glb"
"$gt" export "$scene" -o "$glb" --resolution "$resolution" 2>>"$log"

# gesturetrace: per-frame seconds from its progress lines ("frame N done S s").
gt_render() {  # name spp frames [extra args]
  local name="$1" n="$2" fr="$3"; shift 3
  rm -rf "$out/$name"
  local t0 t1
  t0=$(date +%s.%N)
  /usr/bin/time -f "%e %U %S" -o "$out/$name.time" "$gt" render "$scene" -o "$out/$name" --frames "$fr" --resolution "$resolution" --spp "$n" --threads "$threads" \
    --format exr --reproducible "$@" 2>"$out/$name.stderr"
  t1=$(date +%s.%N)
  echo "$name wall $(awk "BEGIN{print $t1 - $t0}") s" >>"$log"
  echo "$t0 $t1" >"$out/$name.wall"
}
cy_render() {  # name spp frames [extra args]
  local name="$1" n="$2" fr="$3"; shift 3
  rm -rf "$out/$name"
  local t0 t1
  t0=$(date +%s.%N)
  /usr/bin/time -f "%e %U %S" -o "$out/$name.time" blender -b --factory-startup -noaudio -P "$here/tools/cycles_render.py" -- --render "$glb" --out "$out/$name" \
    --frames "$fr" --resolution "$resolution" --spp "$n" --threads "$threads" --max-depth "$max_depth" \
    --seed "$seed" "$@" >"$out/$name.stdout" 2>"$out/$name.stderr"
  t1=$(date +%s.%N)
  echo "$name wall $(awk "BEGIN{print $t1 - $t0}") s" >>"$log"
  echo "$t0 $t1" >"$out/$name.wall"
}

echo "cycles-benchmark: rendering into $out (spp $spp, reference $ref_spp, $resolution, $threads threads)" >&2
gt_render gt-startup 1 1
cy_render cycles-startup 1 1
gt_render gt "$spp" "$frames"
cy_render cycles "$spp" "$frames"
# Untimed renders (references, Lambertian versions): one gesturetrace and one Blender job side by side.
( gt_render gt-ref "$ref_spp" "$ref_frames"
  gt_render gt-lambert "$spp" "$ref_frames" --material-override white-clay
  gt_render gt-lambert-ref "$ref_spp" "$ref_frames" --material-override white-clay ) &
gt_job=$!
cy_render cycles-ref "$ref_spp" "$ref_frames"
cy_render cycles-lambert "$spp" "$ref_frames" --lambert --albedo 0.8
cy_render cycles-lambert-ref "$ref_spp" "$ref_frames" --lambert --albedo 0.8
wait "$gt_job"

# Image agreement per key frame. gesturetrace names frames by the scene's output.name pattern.
gt_frame() { ls "$out/$1"/*."$(printf %04d "$2")".exr 2>/dev/null | head -1; }
cy_frame() { echo "$out/$1/frame.$(printf %04d "$2").exr"; }
: >"$out/agreement.jsonl"
IFS=, read -ra keys <<<"$ref_frames"
for f in "${keys[@]}"; do
  for pair in "gt-noise gt gt-ref gt" "cycles-noise cycles cycles-ref cy" \
              "gt-lambert-noise gt-lambert gt-lambert-ref gt" "cycles-lambert-noise cycles-lambert cycles-lambert-ref cy" \
              "lambert-gt-vs-cycles gt-lambert-ref cycles-lambert-ref mix" \
              "lambert-gt-vs-cycles-lowspp gt-lambert cycles-lambert mix"; do
    read -r label a b kind <<<"$pair"
    case "$kind" in
      gt) fa=$(gt_frame "$a" "$f"); fb=$(gt_frame "$b" "$f") ;;
      cy) fa=$(cy_frame "$a" "$f"); fb=$(cy_frame "$b" "$f") ;;
      mix) fa=$(gt_frame "$a" "$f"); fb=$(cy_frame "$b" "$f") ;;
    esac
    echo "{\"label\": \"$label\", \"frame\": $f, \"m\": $("$agree" "$fa" "$fb")}" >>"$out/agreement.jsonl"
  done
done

"$py" - "$out" "$spp" "$ref_spp" "$resolution" "$threads" <<'EOF'
import json, re, sys, os, statistics as st
out, spp, ref_spp, res, threads = sys.argv[1:6]
def gt_times(name):
    return [float(m.group(2)) for m in re.finditer(r"frame (\d+) done ([0-9.]+) s", open(f"{out}/{name}.stderr").read())]
def cy_times(name):
    return [float(m.group(2)) for m in re.finditer(r"CYCLES-FRAME (\d+) ([0-9.]+)", open(f"{out}/{name}.stdout").read())]
def wall(name):
    a, b = map(float, open(f"{out}/{name}.wall").read().split()); return b - a
def cpu(name):  # user + sys seconds of the whole process (robust when other jobs share the cores)
    e, u, s = map(float, open(f"{out}/{name}.time").read().split()[-3:]); return u + s
gt, cy = gt_times("gt"), cy_times("cycles")
rows = [json.loads(l) for l in open(f"{out}/agreement.jsonl")]
agg = {}
for r in rows:
    agg.setdefault(r["label"], []).append(r["m"])
def mean(label, key): return st.mean(m[key] for m in agg[label])
res_ = {"spp": int(spp), "ref_spp": int(ref_spp), "resolution": res, "threads": int(threads), "frames": len(gt),
        "gt_frame_s": gt, "cycles_frame_s": cy, "gt_wall_s": wall("gt"), "cycles_wall_s": wall("cycles"),
        "gt_cpu_s": cpu("gt"), "cycles_cpu_s": cpu("cycles"), "gt_startup_cpu_s": cpu("gt-startup"),
        "cycles_startup_cpu_s": cpu("cycles-startup"), "load_average": os.getloadavg(),
        "agreement": agg}
json.dump(res_, open(f"{out}/results.json", "w"), indent=1)
print(f"| {res}, {spp} spp, {threads} threads, {len(gt)} frames | gesturetrace | Blender Cycles 3.4 |")
print("|---|---|---|")
print(f"| mean s/frame (render loop) | {st.mean(gt):.2f} | {st.mean(cy):.2f} |")
print(f"| median s/frame | {st.median(gt):.2f} | {st.median(cy):.2f} |")
print(f"| whole process, s (incl. load) | {wall('gt'):.1f} | {wall('cycles'):.1f} |")
print(f"| whole process CPU s (user+sys) / frame | {cpu('gt')/len(gt):.2f} | {cpu('cycles')/len(cy):.2f} |")
print(f"| startup: 1 frame at 1 spp, CPU s | {cpu('gt-startup'):.2f} | {cpu('cycles-startup'):.2f} |")
print(f"| CPU s / frame without startup | {(cpu('gt')-cpu('gt-startup'))/len(gt):.2f} | {(cpu('cycles')-cpu('cycles-startup'))/len(cy):.2f} |")
print(f"| ratio Cycles / gesturetrace (mean wall s/frame) | {st.mean(cy)/st.mean(gt):.2f} | |")
print(f"| ratio Cycles / gesturetrace (CPU s/frame without startup) | {(cpu('cycles')-cpu('cycles-startup'))/len(cy)/((cpu('gt')-cpu('gt-startup'))/len(gt)):.2f} | |")
print(f"| rel. RMSE vs own {ref_spp}-spp reference (materials as authored) | {mean('gt-noise','rel_rmse'):.4f} | {mean('cycles-noise','rel_rmse'):.4f} |")
print(f"| mean rel. diff vs own reference (as authored) | {mean('gt-noise','mean_rel_diff'):.4f} | {mean('cycles-noise','mean_rel_diff'):.4f} |")
print(f"| Lambertian: rel. RMSE vs own reference | {mean('gt-lambert-noise','rel_rmse'):.4f} | {mean('cycles-lambert-noise','rel_rmse'):.4f} |")
print(f"| Lambertian: mean rel. diff vs own reference | {mean('gt-lambert-noise','mean_rel_diff'):.4f} | {mean('cycles-lambert-noise','mean_rel_diff'):.4f} |")
print(f"| Lambertian, gesturetrace vs Cycles at {ref_spp} spp: mean rel. diff | {mean('lambert-gt-vs-cycles','mean_rel_diff'):.4f} | |")
print(f"| Lambertian, gesturetrace vs Cycles at {ref_spp} spp: rel. RMSE | {mean('lambert-gt-vs-cycles','rel_rmse'):.4f} | |")
print(f"| Lambertian, mean level ratio gesturetrace / Cycles | {mean('lambert-gt-vs-cycles','mean_ratio'):.4f} | |")
print(f"| Lambertian, gesturetrace vs Cycles at {spp} spp: mean rel. diff | {mean('lambert-gt-vs-cycles-lowspp','mean_rel_diff'):.4f} | |")
EOF
