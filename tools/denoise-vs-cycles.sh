#!/usr/bin/env bash
# Equal-time comparison of gesturetrace's denoised frames with Blender Cycles without a denoiser (issue 14;
# Debian's Blender has no OpenImageDenoise): gesturetrace renders the frame at --spp with `--denoise`; Cycles
# renders the same exported frame at the spp that costs it as much CPU time (calibrated from its 1-spp and
# --spp renders, then rendered and timed); each image is compared with a --ref-spp reference of its own
# renderer (another seed). Time = CPU seconds (user + sys) of the render process minus those of a 1-spp
# render of the same frame (start-up, loading, BVH), so the comparison holds on a shared machine.
# Prints a Markdown table; numbers in OUT/results.json.
#   tools/denoise-vs-cycles.sh [--build DIR] [--out DIR] [--scene FILE] [--frame 12] [--spp 16]
#                              [--ref-spp 1024] [--threads 2] [--resolution 640x480] [--roi X0,Y0,X1,Y1]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="$here/build" out=/tmp/gt-denoise-vs-cycles scene="$here/scenes/benchmark.json"
frame=12 spp=16 ref_spp=1024 threads=2 resolution=640x480 roi=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --scene) scene="$2"; shift 2 ;;
    --frame) frame="$2"; shift 2 ;;
    --spp) spp="$2"; shift 2 ;;
    --ref-spp) ref_spp="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --resolution) resolution="$2"; shift 2 ;;
    --roi) roi="$2"; shift 2 ;;
    -h|--help) sed -n 2,10p "$0"; exit 0 ;;
    *) echo "denoise-vs-cycles: unknown argument $1" >&2; exit 2 ;;
  esac
done
gt="$build/gesturetrace" agree="$build/tools/image_agreement" py=/usr/bin/python3
for f in "$gt" "$agree"; do [[ -x "$f" ]] || { echo "denoise-vs-cycles: $f not built" >&2; exit 2; }; done
command -v blender >/dev/null || { echo "denoise-vs-cycles: blender not installed" >&2; exit 77; }
mkdir -p "$out"
max_depth=$("$py" -c "import json,sys; print(json.load(open(sys.argv[1])).get('render',{}).get('max_depth',8))" "$scene")
seed=$("$py" -c "import json,sys; print(json.load(open(sys.argv[1])).get('render',{}).get('seed',1))" "$scene")
ref_seed=$((seed + 7919))
glb="$out/scene.glb"
"$gt" export "$scene" -o "$glb" --resolution "$resolution" 2>"$out/export.log"

cpu_of() { awk '{print $2 + $3}' "$out/$1.time"; }
gt_render() {  # name spp [extra args]
  local name="$1" n="$2"; shift 2
  rm -rf "$out/$name"
  /usr/bin/time -f "%e %U %S" -o "$out/$name.time" "$gt" render "$scene" -o "$out/$name" --frames "$frame" \
    --resolution "$resolution" --spp "$n" --threads "$threads" --format exr --reproducible "$@" 2>"$out/$name.stderr"
}
cy_render() {  # name spp [extra args]
  local name="$1" n="$2"; shift 2
  rm -rf "$out/$name"
  /usr/bin/time -f "%e %U %S" -o "$out/$name.time" blender -b --factory-startup -noaudio -P "$here/tools/cycles_render.py" -- \
    --render "$glb" --out "$out/$name" --frames "$frame" --resolution "$resolution" --spp "$n" --threads "$threads" \
    --max-depth "$max_depth" --seed "$seed" "$@" >"$out/$name.stdout" 2>"$out/$name.stderr"
}
gt_frame() { ls "$out/$1"/*."$(printf %04d "$frame")".exr | head -1; }
cy_frame() { echo "$out/$1/frame.$(printf %04d "$frame").exr"; }

echo "denoise-vs-cycles: frame $frame, $resolution, $spp spp + denoise vs Cycles at equal CPU time (into $out)" >&2
gt_render gt-base 1 --no-denoise
gt_render gt-denoised "$spp" --denoise
gt_render gt-raw "$spp" --no-denoise
cy_render cy-base 1
cy_render cy-cal "$spp"
gt_work=$(awk "BEGIN{print $(cpu_of gt-denoised) - $(cpu_of gt-base)}")
cy_per_spp=$(awk "BEGIN{print ($(cpu_of cy-cal) - $(cpu_of cy-base)) / ($spp - 1)}")
cy_spp=$(awk "BEGIN{n = int(1 + $gt_work / $cy_per_spp + 0.5); print (n < 1 ? 1 : n)}")
cy_render cy-eq "$cy_spp"
gt_render gt-ref "$ref_spp" --no-denoise --seed "$ref_seed"
cy_render cy-ref "$ref_spp" --seed "$ref_seed"

roi_args=()
[[ -n "$roi" ]] && roi_args=(--roi "$roi")
{
  echo "\"gt_denoised\": $("$agree" "$(gt_frame gt-denoised)" "$(gt_frame gt-ref)" ${roi_args[@]+"${roi_args[@]}"}),"
  echo "\"gt_raw\": $("$agree" "$(gt_frame gt-raw)" "$(gt_frame gt-ref)" ${roi_args[@]+"${roi_args[@]}"}),"
  echo "\"cycles_equal_time\": $("$agree" "$(cy_frame cy-eq)" "$(cy_frame cy-ref)" ${roi_args[@]+"${roi_args[@]}"}),"
  echo "\"cycles_spp_calibration\": $("$agree" "$(cy_frame cy-cal)" "$(cy_frame cy-ref)" ${roi_args[@]+"${roi_args[@]}"}),"
} >"$out/agreement.part"
"$py" - "$out" "$spp" "$cy_spp" "$ref_spp" "$frame" "$resolution" "$threads" "$roi" <<'EOF'
import json, os, sys
out, spp, cy_spp, ref_spp, frame, res, threads, roi = sys.argv[1:9]
m = json.loads("{" + open(f"{out}/agreement.part").read().rstrip().rstrip(",") + "}")
def t(name):
    w, u, s = map(float, open(f"{out}/{name}.time").read().split()[-3:]); return w, u + s
work = {k: t(k)[1] - t(b)[1] for k, b in [("gt-denoised", "gt-base"), ("gt-raw", "gt-base"), ("cy-eq", "cy-base"),
                                          ("cy-cal", "cy-base")]}
r = {"frame": int(frame), "resolution": res, "threads": int(threads), "spp": int(spp), "cycles_spp": int(cy_spp),
     "ref_spp": int(ref_spp), "roi": roi, "render_cpu_s": work, "wall_s": {k: t(k)[0] for k in work},
     "load_average": os.getloadavg(), "agreement": m}
json.dump(r, open(f"{out}/results.json", "w"), indent=1)
where = f", region {roi}" if roi else ""
print(f"| frame {frame}, {res}, {threads} threads{where}; each vs its own {ref_spp}-spp reference | render CPU s | relMSE | SSIM | rel. RMSE |")
print("|---|---|---|---|---|")
for label, key, name in [(f"gesturetrace {spp} spp + denoise", "gt_denoised", "gt-denoised"),
                         (f"gesturetrace {spp} spp raw", "gt_raw", "gt-raw"),
                         (f"Cycles {cy_spp} spp (equal CPU time), no denoiser", "cycles_equal_time", "cy-eq"),
                         (f"Cycles {spp} spp", "cycles_spp_calibration", "cy-cal")]:
    a = m[key]
    print(f"| {label} | {work[name]:.2f} | {a['rel_mse']:.6f} | {a['ssim']:.4f} | {a['rel_rmse']:.4f} |")
print(f"\nload average {os.getloadavg()[0]:.1f}; render CPU s = process CPU minus a 1-spp render's of the same frame")
EOF
