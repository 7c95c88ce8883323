#!/usr/bin/env bash
# gesturetrace vs Blender Cycles on the SAME exported animation (issue 5): wall time per frame and image
# agreement (each renderer against a 16x-spp reference of its own; the two renderers against each other
# on a Lambertian version of the scene -- base colour 0.8, no specular layer -- with identical lights),
# then at EQUAL QUALITY: Cycles at --eq-spp (fixed, no adaptive sampling) against gesturetrace at the
# fewest samples whose error against its own reference is no worse than Cycles' against its own (both
# metrics, mean over the key frames): fixed spp (--eq-mode fixed, default) or adaptive sampling at the
# largest noise threshold (--eq-mode adaptive), timed over the whole sequence. Prints Markdown tables;
# raw numbers in OUT/results.json. Usage:
#   tools/cycles-benchmark.sh [--build DIR] [--out DIR] [--preset NAME | --scene FILE] [--spp N] [--frames 1-24]
#                             [--ref-frames 1,12] [--ref-factor 16] [--threads 2] [--resolution 640x480]
#                             [--eq-spp 16 (0 = skip)] [--eq-ref-spp 256] [--eq-mode fixed|adaptive]
#                             [--eq-min-spp 8 (adaptive)]
# Presets (lighting kinds, the same animation): benchmark (a point and an area light), environment (a bright
# constant sky alone), hdri (models/sky-sun.exr alone: sky gradient and a small bright sun, from
# tools/make_sky), studio (the shipped scenes' default studio rig) = scenes/benchmark.json or
# scenes/bench-NAME.json; skin (models/hand-skin.glb as random-walk subsurface skin under the benchmark's lights,
# scenes/bench-skin.json). A scene with a "skin" material makes the "Lambertian" renders keep the skin's
# random walk (gesturetrace --material-override lambert-sss, Cycles --lambert --keep-sss): their level ratio is
# then the subsurface scattering's agreement with Cycles'.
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
eq_spp=16
eq_ref_spp=256
eq_min_spp=0  # 0: eq_spp / 2
eq_mode=fixed
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --scene) scene="$2"; shift 2 ;;
    --preset)
      case "$2" in
        benchmark) scene="$here/scenes/benchmark.json" ;;
        environment|hdri|studio|skin) scene="$here/scenes/bench-$2.json" ;;
        *) echo "cycles-benchmark: unknown preset $2 (benchmark, environment, hdri, studio, skin)" >&2; exit 2 ;;
      esac
      [[ -f "$scene" ]] || { echo "cycles-benchmark: preset $2: $scene missing" >&2; exit 2; }
      shift 2 ;;
    --spp) spp="$2"; shift 2 ;;
    --frames) frames="$2"; shift 2 ;;
    --ref-frames) ref_frames="$2"; shift 2 ;;
    --ref-factor) ref_factor="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --resolution) resolution="$2"; shift 2 ;;
    --eq-spp) eq_spp="$2"; shift 2 ;;
    --eq-ref-spp) eq_ref_spp="$2"; shift 2 ;;
    --eq-min-spp) eq_min_spp="$2"; shift 2 ;;
    --eq-mode) eq_mode="$2"; shift 2 ;;
    -h|--help) sed -n 2,18p "$0"; exit 0 ;;
    *) echo "cycles-benchmark: unknown argument $1" >&2; exit 2 ;;
  esac
done

[[ "$eq_mode" == fixed || "$eq_mode" == adaptive ]] || { echo "cycles-benchmark: --eq-mode wants fixed or adaptive" >&2; exit 2; }
gt="$build/gesturetrace"
agree="$build/tools/image_agreement"
py=/usr/bin/python3  # Debian's python3 (numpy for Blender lives there)
for f in "$gt" "$agree"; do [[ -x "$f" ]] || { echo "cycles-benchmark: $f not built" >&2; exit 2; }; done
command -v blender >/dev/null || { echo "cycles-benchmark: blender not installed" >&2; exit 77; }

mkdir -p "$out"
log="$out/log.txt"
: >"$log"
ref_spp=$((spp * ref_factor))
# The scene's render.KEY (an integer), or DEFAULT.
scene_render() {  # KEY DEFAULT
  "$py" -c "import json,sys; print(json.load(open(sys.argv[1])).get('render',{}).get(sys.argv[2],int(sys.argv[3])))" \
    "$scene" "$1" "$2"
}
max_depth=$(scene_render max_depth 8)
seed=$(scene_render seed 1)
# First-bounce directions per camera sample (render.indirect_samples): every gesturetrace render of the scene uses it.
indirect=$(scene_render indirect_samples 1)
# Sky samples at the camera vertex under a constant sky alone (render.sky_samples, default 4): every render uses them.
sky=$(scene_render sky_samples 4)
# Samples in all on the hand (render.hand_spp): the equal-quality renders only. The renders that compare the two at
# EQUAL spp take --spp everywhere (equal_spp).
hand=$(scene_render hand_spp 0)
hand_radius=$(scene_render hand_radius_px 0)
equal_spp=(--hand-spp 0 --edge-spp 0)
ref_seed=$((seed + 7919))  # references use other sample sets: a test image must not share samples with its reference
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
# Lambertian versions: every surface Diffuse 0.8; a skin scene keeps its subsurface material.
gt_lambert=(--material-override lambert)
cy_lambert=(--lambert --albedo 0.8)
lambert_label="Lambertian"
if "$py" -c "import json,sys; sys.exit(0 if 'skin' in json.load(open(sys.argv[1])) else 1)" "$scene"; then
  gt_lambert=(--material-override lambert-sss)
  cy_lambert=(--lambert --albedo 0.8 --keep-sss)
  lambert_label="Lambertian + SSS skin"
fi
echo "$lambert_label" >"$out/lambert-label.txt"
gt_render gt-startup 1 1 "${equal_spp[@]}"
cy_render cycles-startup 1 1
gt_render gt "$spp" "$frames" "${equal_spp[@]}"
cy_render cycles "$spp" "$frames"
# Untimed renders (references, Lambertian versions): one gesturetrace and one Blender job side by side.
( gt_render gt-ref "$ref_spp" "$ref_frames" --seed "$ref_seed" "${equal_spp[@]}"
  gt_render gt-lambert "$spp" "$ref_frames" "${gt_lambert[@]}" "${equal_spp[@]}"
  gt_render gt-lambert-ref "$ref_spp" "$ref_frames" "${gt_lambert[@]}" --seed "$ref_seed" "${equal_spp[@]}" ) &
gt_job=$!
cy_render cycles-ref "$ref_spp" "$ref_frames" --seed "$ref_seed"
cy_render cycles-lambert "$spp" "$ref_frames" "${cy_lambert[@]}"
cy_render cycles-lambert-ref "$ref_spp" "$ref_frames" "${cy_lambert[@]}" --seed "$ref_seed"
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
              "lambert-gt-vs-cycles-lowspp gt-lambert cycles-lambert mix" \
              "authored-gt-vs-cycles gt-ref cycles-ref mix"; do
    read -r label a b kind <<<"$pair"
    case "$kind" in
      gt) fa=$(gt_frame "$a" "$f"); fb=$(gt_frame "$b" "$f") ;;
      cy) fa=$(cy_frame "$a" "$f"); fb=$(cy_frame "$b" "$f") ;;
      mix) fa=$(gt_frame "$a" "$f"); fb=$(cy_frame "$b" "$f") ;;
    esac
    echo "{\"label\": \"$label\", \"frame\": $f, \"m\": $("$agree" "$fa" "$fb")}" >>"$out/agreement.jsonl"
  done
done

# A skin scene: the level of the skin pixels alone (gesturetrace's albedo AOV: skin is coloured, every other
# surface of the lambert-sss renders grey), Rec.709 luminance, the two reference renders.
if [[ "$lambert_label" != Lambertian ]]; then
  : >"$out/skin-level.jsonl"
  lum_in_mask() {  # image mask -> mean luminance over the mask's weight
    local num den
    num=$(oiiotool "$1" --ch R,G,B "$2" --ch 0,0,0 --mul --chsum:weight=0.2126,0.7152,0.0722 --printstats 2>/dev/null | awk '/Stats Avg/{print $3}')
    den=$(oiiotool "$2" --printstats 2>/dev/null | awk '/Stats Avg/{print $3}')
    awk "BEGIN{print $num / $den}"
  }
  for f in "${keys[@]}"; do
    ga=$(gt_frame gt-lambert-ref "$f"); cb=$(cy_frame cycles-lambert-ref "$f")
    oiiotool "$ga" --ch albedo.R,albedo.B --chsum:weight=1,-1 --mulc 10 --subc 1 --clamp:min=0:max=1 -o "$out/skin-mask.$f.exr"
    lg=$(lum_in_mask "$ga" "$out/skin-mask.$f.exr"); lc=$(lum_in_mask "$cb" "$out/skin-mask.$f.exr")
    share=$(oiiotool "$out/skin-mask.$f.exr" --printstats 2>/dev/null | awk '/Stats Avg/{print $3}')
    echo "{\"frame\": $f, \"gt\": $lg, \"cycles\": $lc, \"ratio\": $(awk "BEGIN{print $lg / $lc}"), \"skin_share\": $share}" >>"$out/skin-level.jsonl"
  done
fi

# --- Equal quality ------------------------------------------------------------------------------
# "rel_rmse mean_rel_diff" of render A against reference B, each the mean over the key frames (one
# image_agreement run per frame); kind gt or cy picks the frame naming of both.
metrics() {  # a b kind
  local f fa fb
  for f in "${keys[@]}"; do
    if [[ "$3" == gt ]]; then fa=$(gt_frame "$1" "$f"); fb=$(gt_frame "$2" "$f"); else fa=$(cy_frame "$1" "$f"); fb=$(cy_frame "$2" "$f"); fi
    "$agree" "$fa" "$fb"
  done | "$py" -c "import json,sys; r=[json.loads(l) for l in sys.stdin]; print(*(sum(x[k] for x in r)/len(r) for k in ('rel_rmse','mean_rel_diff')))"
}
eq_row() {  # label spp threshold render kind reference
  local r d
  read -r r d < <(metrics "$4" "$6" "$5")
  echo "{\"label\": \"$1\", \"spp\": $2, \"threshold\": $3, \"rel_rmse\": $r, \"mean_rel_diff\": $d}" >>"$out/equal-quality.jsonl"
  echo "$r $d"
}
: >"$out/equal-quality.jsonl"
if [[ "$eq_spp" -gt 0 ]]; then
  echo "cycles-benchmark: equal quality: Cycles $eq_spp spp vs gesturetrace $eq_mode (references $eq_ref_spp spp)" >&2
  ( gt_render gt-eq-ref "$eq_ref_spp" "$ref_frames" --seed "$ref_seed" "${equal_spp[@]}" ) &
  gt_job=$!
  cy_render cycles-eq-ref "$eq_ref_spp" "$ref_frames" --seed "$ref_seed"
  wait "$gt_job"
  cy_render cycles-eq "$eq_spp" "$frames"
  read -r cy_rmse cy_mrd < <(eq_row cycles "$eq_spp" 0 cycles-eq cy cycles-eq-ref)
  # gesturetrace at Cycles' spp without adaptive sampling: the same-spp noise at this level.
  gt_render gt-eq-fixed "$eq_spp" "$ref_frames" "${equal_spp[@]}"
  eq_row gt-fixed "$eq_spp" 0 gt-eq-fixed gt gt-eq-ref >/dev/null
  chosen=""
  match() { "$py" -c "import sys; a=[float(x) for x in sys.argv[1:]]; sys.exit(0 if a[0] <= a[2] and a[1] <= a[3] else 1)" "$@"; }
  if [[ "$eq_mode" == fixed ]]; then
    # The fewest fixed samples per pixel that match Cycles' error on both metrics (the scene's hand_spp on the hand).
    for n in 1 2 3 4 5 6 8 10 12 16 20 24 32 48 64; do
      gt_render "gt-eq-cal-$n" "$n" "$ref_frames"
      read -r r d < <(eq_row gt-fixed-cal "$n" 0 "gt-eq-cal-$n" gt gt-eq-ref)
      if match "$r" "$d" "$cy_rmse" "$cy_mrd"; then chosen="$n"; break; fi
    done
    if [[ -n "$chosen" ]]; then
      gt_render gt-eq "$chosen" "$frames"
      echo "{\"label\": \"chosen\", \"mode\": \"fixed\", \"spp\": $chosen, \"threshold\": 0}" >>"$out/equal-quality.jsonl"
    fi
  else
    # The largest threshold (fewest samples) that matches Cycles' error on both metrics; max spp 4x Cycles'.
    eq_max=$((eq_spp * 4))
    [[ "$eq_min_spp" -gt 0 ]] || eq_min_spp=$(( eq_spp / 2 > 2 ? eq_spp / 2 : 2 ))
    for t in 0.05 0.035 0.025 0.018 0.013 0.009 0.0065 0.0045; do
      gt_render "gt-eq-cal-$t" "$eq_max" "$ref_frames" --adaptive "$t" --adaptive-min-spp "$eq_min_spp"
      read -r r d < <(eq_row gt-adaptive "$eq_max" "$t" "gt-eq-cal-$t" gt gt-eq-ref)
      if match "$r" "$d" "$cy_rmse" "$cy_mrd"; then chosen="$t"; break; fi
    done
    if [[ -n "$chosen" ]]; then
      gt_render gt-eq "$eq_max" "$frames" --adaptive "$chosen" --adaptive-min-spp "$eq_min_spp"
      echo "{\"label\": \"chosen\", \"mode\": \"adaptive\", \"spp\": $eq_max, \"min_spp\": $eq_min_spp, \"threshold\": $chosen}" >>"$out/equal-quality.jsonl"
    fi
  fi
fi

"$py" - "$out" "$spp" "$ref_spp" "$resolution" "$threads" "$indirect" "$sky" "$hand" "$hand_radius" <<'EOF'
import json, re, sys, os, statistics as st
out, spp, ref_spp, res, threads, indirect, sky, hand, hand_radius = sys.argv[1:10]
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
res_ = {"spp": int(spp), "ref_spp": int(ref_spp), "resolution": res, "threads": int(threads),
        "indirect_samples": int(indirect), "sky_samples": int(sky),
        "eq_hand_spp": int(hand), "eq_hand_radius_px": int(hand_radius),  # the equal-quality renders' (scene's) "frames": len(gt),
        "gt_frame_s": gt, "cycles_frame_s": cy, "gt_wall_s": wall("gt"), "cycles_wall_s": wall("cycles"),
        "gt_cpu_s": cpu("gt"), "cycles_cpu_s": cpu("cycles"), "gt_startup_cpu_s": cpu("gt-startup"),
        "cycles_startup_cpu_s": cpu("cycles-startup"), "load_average": os.getloadavg(),
        "agreement": agg}
eqrows = [json.loads(l) for l in open(f"{out}/equal-quality.jsonl")]
res_["equal_quality"] = eqrows
chosen = [r for r in eqrows if r["label"] == "chosen"]
if chosen:
    res_["gt_eq_frame_s"] = gt_times("gt-eq"); res_["cycles_eq_frame_s"] = cy_times("cycles-eq")
    res_["gt_eq_cpu_s"] = cpu("gt-eq"); res_["cycles_eq_cpu_s"] = cpu("cycles-eq")
lab = open(f"{out}/lambert-label.txt").read().strip() if os.path.exists(f"{out}/lambert-label.txt") else "Lambertian"
res_["lambert_label"] = lab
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
print(f"| {lab}: rel. RMSE vs own reference | {mean('gt-lambert-noise','rel_rmse'):.4f} | {mean('cycles-lambert-noise','rel_rmse'):.4f} |")
print(f"| {lab}: mean rel. diff vs own reference | {mean('gt-lambert-noise','mean_rel_diff'):.4f} | {mean('cycles-lambert-noise','mean_rel_diff'):.4f} |")
print(f"| {lab}, gesturetrace vs Cycles at {ref_spp} spp: mean rel. diff | {mean('lambert-gt-vs-cycles','mean_rel_diff'):.4f} | |")
print(f"| {lab}, gesturetrace vs Cycles at {ref_spp} spp: rel. RMSE | {mean('lambert-gt-vs-cycles','rel_rmse'):.4f} | |")
print(f"| {lab}, mean level ratio gesturetrace / Cycles | {mean('lambert-gt-vs-cycles','mean_ratio'):.4f} | |")
print(f"| {lab}, gesturetrace vs Cycles at {spp} spp: mean rel. diff | {mean('lambert-gt-vs-cycles-lowspp','mean_rel_diff'):.4f} | |")
if os.path.exists(f"{out}/skin-level.jsonl"):
    sl = [json.loads(l) for l in open(f"{out}/skin-level.jsonl")]
    res_["skin_level"] = sl
    json.dump(res_, open(f"{out}/results.json", "w"), indent=1)
    per_frame = ", ".join("%.4f" % r["ratio"] for r in sl)
    share = 100 * st.mean(r["skin_share"] for r in sl)
    print(f"| skin pixels only ({share:.0f}% of the image), {ref_spp} spp: level ratio gesturetrace / Cycles | {st.mean(r['ratio'] for r in sl):.4f} ({per_frame}) | |")
print(f"| as authored, mean level ratio gesturetrace / Cycles ({ref_spp} spp) | {mean('authored-gt-vs-cycles','mean_ratio'):.4f} | |")
if eqrows:
    cyr = next(r for r in eqrows if r["label"] == "cycles")
    fixed = next(r for r in eqrows if r["label"] == "gt-fixed")
    print()
    print(f"| equal quality, {res}, {threads} threads | gesturetrace | Blender Cycles 3.4 |")
    print("|---|---|---|")
    for r in eqrows:
        if r["label"] == "gt-adaptive":
            print(f"| calibration (key frames): adaptive {r['threshold']}, max {r['spp']} spp: rel. RMSE / mean rel. diff | {r['rel_rmse']:.4f} / {r['mean_rel_diff']:.4f} | |")
        if r["label"] == "gt-fixed-cal":
            print(f"| calibration (key frames): {r['spp']} spp: rel. RMSE / mean rel. diff | {r['rel_rmse']:.4f} / {r['mean_rel_diff']:.4f} | |")
    print(f"| fixed {fixed['spp']} spp: rel. RMSE / mean rel. diff vs own reference | {fixed['rel_rmse']:.4f} / {fixed['mean_rel_diff']:.4f} | {cyr['rel_rmse']:.4f} / {cyr['mean_rel_diff']:.4f} |")
    if chosen:
        c = chosen[0]
        if c["mode"] == "fixed":
            cal = next(r for r in eqrows if r["label"] == "gt-fixed-cal" and r["spp"] == c["spp"])
            setting = f"{c['spp']} spp fixed" + (
                f" ({hand} on the hand" + (f" and within {hand_radius} px of it" if int(hand_radius) > 0 else "") + ")"
                if int(hand) > c["spp"] else "") + (
                f", {indirect} first-bounce directions" if int(indirect) > 1 else "")
        else:
            cal = next(r for r in eqrows if r["label"] == "gt-adaptive" and r["threshold"] == c["threshold"])
            setting = f"adaptive {c['threshold']}, {c['min_spp']}-{c['spp']} spp" + (
                f", {indirect} first-bounce directions" if int(indirect) > 1 else "")
            if int(hand) > 0:
                setting += f", {hand} spp on the hand" + (f" and within {hand_radius} px of it" if int(hand_radius) > 0 else "")
        if int(sky) != 4:
            setting += f", {sky} sky samples at the camera vertex"
        ge, ce = gt_times("gt-eq"), cy_times("cycles-eq")
        print(f"| settings ({len(ge)} frames) | {setting} | {cyr['spp']} spp fixed |")
        print(f"| rel. RMSE / mean rel. diff vs own reference | {cal['rel_rmse']:.4f} / {cal['mean_rel_diff']:.4f} | {cyr['rel_rmse']:.4f} / {cyr['mean_rel_diff']:.4f} |")
        print(f"| mean wall s/frame (render loop) | {st.mean(ge):.2f} | {st.mean(ce):.2f} |")
        print(f"| whole process wall s / frame | {wall('gt-eq')/len(ge):.2f} | {wall('cycles-eq')/len(ce):.2f} |")
        print(f"| whole process CPU s / frame | {cpu('gt-eq')/len(ge):.2f} | {cpu('cycles-eq')/len(ce):.2f} |")
        print(f"| ratio Cycles / gesturetrace at equal quality | wall {st.mean(ce)/st.mean(ge):.2f} (whole process {wall('cycles-eq')/wall('gt-eq'):.2f}), CPU {(cpu('cycles-eq')/len(ce))/(cpu('gt-eq')/len(ge)):.2f} | |")
    else:
        print("| no gesturetrace setting in the calibration matched Cycles' error | | |")
EOF
