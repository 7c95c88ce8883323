#!/usr/bin/env bash
# Bad input to every input path of gesturetrace (issue 6): each case must exit with code 2, print
# exactly one line on stderr that names the file and field (or line) at fault, and write nothing to
# the output folder. Cases are a table: name | expected stderr fragment | command (run by eval).
#   tests/cli/bad_input.sh GESTURETRACE SOURCE_DIR BUILD_DIR
set -uo pipefail
bin=$1 src=$(cd "$2" && pwd)
work=$(mktemp -d /tmp/gt-bad-input.XXXXXX)
mounted=""
cleanup() { [ -n "$mounted" ] && umount "$mounted" 2>/dev/null; rm -rf "$work" "${O:-}"; }
trap cleanup EXIT
M=$src/models
# Small hands keep every case fast: the skeleton-only and one-triangle glTFs of the fuzz corpus.
H=$src/tests/fuzz/corpus/gltf
W=$work
failures=0 cases=0
# The fixture hands live in the source tree, outside the scenes' folder ($W): admit that one folder (the
# roots a command uses are docs/farm-safety.md's; the confinement cases below escape to other places).
export GESTURETRACE_ALLOW_PATH=$H
# A folder outside every root, for the confinement cases (issue 18).
O=$(mktemp -d /tmp/gt-bad-input-outside.XXXXXX)

# --- fixtures ---------------------------------------------------------------------------------
# A valid scene to start from, and a helper that writes a variant: scene NAME 'JSON'.
base_seq='"sequence": {"gestures": ["fist", "one"], "minor_frames": 2, "hold_frames": 0}'
scene() { printf '%s\n' "$2" >"$W/$1.json"; }
ok_hand="\"hand\": \"$H/hand-one-triangle.gltf\", \"gestures\": \"$M/gestures.json\""
scene good "{$ok_hand, \"decoding\": \"$M/decoding.json\", $base_seq, \"render\": {\"resolution\": [16, 12], \"spp\": 1}}"

scene malformed "{$ok_hand, $base_seq"
scene wrong_type "{\"hand\": 5, \"gestures\": \"$M/gestures.json\", $base_seq}"
scene huge_number "{$ok_hand, $base_seq, \"camera\": {\"position\": [0, 1e999, 0.45], \"look_at\": [0, 0.09, 0]}}"
scene unknown_key "{$ok_hand, $base_seq, \"outptu\": {}}"
scene missing_hand "{\"gestures\": \"$M/gestures.json\", $base_seq}"
scene missing_sequence "{$ok_hand}"
scene hand_not_found "{\"hand\": \"$W/nope.glb\", \"gestures\": \"$M/gestures.json\", $base_seq}"
scene unknown_gesture "{$ok_hand, \"sequence\": {\"gestures\": [\"fist\", \"wave\"]}}"
scene zero_minor "{$ok_hand, \"sequence\": {\"gestures\": [\"fist\", \"one\"], \"minor_frames\": 0}}"
scene negative_hold "{$ok_hand, \"sequence\": {\"gestures\": [\"fist\", \"one\"], \"hold_frames\": -3}}"
scene too_long "{$ok_hand, \"sequence\": {\"random\": {\"count\": 1000000}, \"minor_frames\": 1000000}}"
scene bad_prop "{$ok_hand, $base_seq, \"props\": [{\"gltf\": \"$M/backdrop.glb\", \"scale\": -1}]}"
scene bad_output_format "{$ok_hand, $base_seq, \"output\": {\"format\": \"tiff\"}}"
scene bad_spp_scene "{$ok_hand, $base_seq, \"render\": {\"spp\": 0}}"
scene bad_resolution_scene "{$ok_hand, $base_seq, \"render\": {\"resolution\": [100000, 100000]}}"
scene string_spp "{$ok_hand, $base_seq, \"render\": {\"spp\": \"many\"}}"
scene bad_edge_spp "{$ok_hand, $base_seq, \"render\": {\"edge_spp\": -1}}"
scene bad_indirect "{$ok_hand, $base_seq, \"render\": {\"indirect_samples\": 0}}"
scene bad_sky "{$ok_hand, $base_seq, \"render\": {\"sky_samples\": 65}}"
scene bad_hand_spp "{$ok_hand, $base_seq, \"render\": {\"hand_spp\": 1.5}}"
scene bad_edge_radius "{$ok_hand, $base_seq, \"render\": {\"edge_radius_px\": 65}}"
scene adaptive_neg "{$ok_hand, $base_seq, \"render\": {\"adaptive\": {\"threshold\": -0.01}}}"
scene adaptive_nothr "{$ok_hand, $base_seq, \"render\": {\"adaptive\": {\"min_spp\": 8}}}"
scene light_sampling "{$ok_hand, $base_seq, \"render\": {\"light_sampling\": \"some\"}}"
scene bad_override "{$ok_hand, $base_seq, \"render\": {\"material_override\": \"chrome\"}}"

# Joint maps and hand parts (issue 13).
scene map_no_node "{$ok_hand, $base_seq, \"joint_map\": {\"Bone.404\": \"index-finger-tip\"}}"
scene map_twice "{$ok_hand, $base_seq, \"joint_map\": {\"a\": \"index_tip\", \"b\": \"index-finger-tip\"}}"
scene map_not_joint "{$ok_hand, $base_seq, \"joint_map\": {\"a\": \"elbow\"}}"
scene parts_no_skin "{$ok_hand, $base_seq, \"hand_parts\": \"skin\"}"
scene bad_skinning "{$ok_hand, $base_seq, \"skinning\": \"spline\"}"
scene skin_radius "{$ok_hand, $base_seq, \"skin\": {\"radius_mm\": [0, 1, 1]}}"
scene skin_albedo "{$ok_hand, $base_seq, \"skin\": {\"albedo\": [1.5, 0.5, 0.5]}}"
scene skin_key "{$ok_hand, $base_seq, \"skin\": {\"radius\": [1, 1, 1]}}"
scene skin_no_skin "{$ok_hand, $base_seq, \"skin\": {}}"
# A material asking for subsurface scattering with a negative mean free path (glTF extras).
sed 's/"pbrMetallicRoughness":{"baseColorFactor":\[0.8,0.6,0.5,1\]/"extras":{"subsurface":{"radius_mm":[-1,1,1]}},&/' \
  "$H/hand-one-triangle.gltf" >"$W/sss-negative.gltf"
scene sss_extras "{\"hand\": \"$W/sss-negative.gltf\", \"gestures\": \"$M/gestures.json\", $base_seq}"

# Hostile skins (issue 18 point 5), made from the fuzz corpus's small skinned hand
# (tests/fuzz/make_skin_seeds.py): a joint index past the skin's joints, NaN, negative and all-zero
# weights, and a skin none of whose joints is a hand joint.
python3 - "$src/tests/fuzz" "$W" <<'PY'
import math, sys
sys.path.insert(0, sys.argv[1])
import make_skin_seeds as s
w = sys.argv[2]
ok = s.INFLUENCES
s.write_gltf("skin-joint-range.gltf", *s.model(table=[[(7, 1.0)]] + ok[1:]), folder=w)
s.write_gltf("skin-nan-weight.gltf", *s.model(table=ok[:2] + [[(1, math.nan), (2, 0.5)]] + ok[3:]), folder=w)
s.write_gltf("skin-negative-weight.gltf", *s.model(table=ok[:3] + [[(1, -0.5), (2, 1.0)]] + ok[4:]), folder=w)
s.write_gltf("skin-zero-weights.gltf", *s.model(table=ok[:4] + [[(2, 0.0)]] + ok[5:]), folder=w)
s.write_gltf("skin-no-hand-joint.gltf", *s.model(table=[[(0, 1.0)]] * 6, joint_nodes=[25]), folder=w)
PY
for g in joint-range nan-weight negative-weight zero-weights no-hand-joint; do
  scene "skin_$g" "{\"hand\": \"$W/skin-$g.gltf\", \"gestures\": \"$M/gestures.json\", \"hand_parts\": \"skin\", $base_seq}"
done

# Gesture libraries.
printf '{"gestures": [' >"$W/gestures-malformed.json"
python3 - "$M/gestures.json" "$W" <<'PY'
import json, sys, copy
lib = json.load(open(sys.argv[1])); w = sys.argv[2]
def dump(name, doc): open(f"{w}/{name}.json", "w").write(json.dumps(doc))
d = copy.deepcopy(lib); d["gestures"][1]["fingers"]["index"]["flex_deg"][0] = 400; dump("gestures-range", d)
d = copy.deepcopy(lib); del d["gestures"][1]["fingers"]["ring"]; dump("gestures-missing-finger", d)
d = copy.deepcopy(lib); d["gestures"][1]["fingers"]["index"]["flex_deg"] = [1, 2]; dump("gestures-arity", d)
d = copy.deepcopy(lib); d["gestures"][1]["fingers"]["index"]["spread_deg"] = "wide"; dump("gestures-type", d)
d = copy.deepcopy(lib); d["gestures"][2]["name"] = d["gestures"][1]["name"]; dump("gestures-duplicate", d)
d = copy.deepcopy(lib); d["gestures"][1]["colour"] = "red"; dump("gestures-unknown-key", d)
PY
# The huge number has to be spliced as text: JSON writers refuse to produce 1e999.
sed 's/"spread_deg": \([-0-9.e]*\)/"spread_deg": 1e999/' "$M/gestures.json" >"$W/gestures-huge.json"
for g in malformed range missing-finger arity type duplicate unknown-key huge; do
  scene "lib_$g" "{\"hand\": \"$H/hand-skeleton.gltf\", \"gestures\": \"$W/gestures-$g.json\", $base_seq}"
done

# Decoding libraries (read by render for labels and by decode).
python3 - "$M/decoding.json" "$W" <<'PY'
import json, sys, copy
lib = json.load(open(sys.argv[1])); w = sys.argv[2]
def dump(name, doc): open(f"{w}/{name}.json", "w").write(json.dumps(doc))
d = copy.deepcopy(lib); d["gestures"][0]["tolerance_deg"] = "loose"; dump("decoding-type", d)
d = copy.deepcopy(lib); d["gestures"][0]["essential"]["thumbb"] = {"curl_deg": 0}; dump("decoding-finger", d)
d = copy.deepcopy(lib); d["gestures"][0]["essential"] = {}; dump("decoding-empty", d)
PY
printf '{"gestures": [}' >"$W/decoding-malformed.json"
scene dec_type "{$ok_hand, \"decoding\": \"$W/decoding-type.json\", $base_seq}"

# glTF / GLB hand models, made from the small fuzz-corpus hands.
python3 - "$H" "$W" <<'PY'
import copy, json, struct, sys
h, w = sys.argv[1], sys.argv[2]
glb = open(f"{h}/prop-triangle-light.glb", "rb").read()
open(f"{w}/truncated.glb", "wb").write(glb[: len(glb) // 2])
open(f"{w}/wrong-magic.glb", "wb").write(b"gLTF" + glb[4:])
doc = json.load(open(f"{h}/hand-one-triangle.gltf"))
def gltf(d, name): open(f"{w}/{name}.gltf", "w").write(json.dumps(d))
joint = next(i for i, x in enumerate(doc["nodes"]) if x.get("name") == "index-finger-phalanx-proximal")
d = copy.deepcopy(doc); d["buffers"] = [{"byteLength": d["buffers"][0]["byteLength"], "uri": "missing.bin"}]; gltf(d, "missing-buffer")
d = copy.deepcopy(doc); d["nodes"][joint]["scale"] = [0, 0, 0]; gltf(d, "singular")
d = copy.deepcopy(doc); d["nodes"][joint]["name"] = "index-finger-knuckle"; gltf(d, "missing-joint")
d = copy.deepcopy(doc); d["accessors"][0]["count"] = 4000000000; gltf(d, "huge-count")
d = copy.deepcopy(doc); d["nodes"][joint]["rotation"] = [0, 0, 0, 0]; gltf(d, "zero-quaternion")
d = copy.deepcopy(doc); d["nodes"][joint]["translation"] = [0, "NaN", 0]; gltf(d, "nan-translation")
d = copy.deepcopy(doc); d["nodes"][joint]["matrix"] = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0]; gltf(d, "projective")
d = copy.deepcopy(doc); d["nodes"].append({"name": "Wrist_L"}); d["scenes"][0]["nodes"].append(len(d["nodes"]) - 1); gltf(d, "joint-twice")
text = json.dumps(doc).replace('"translation": [', '"translation": [1e999, ', 1)
open(f"{w}/huge-translation.gltf", "w").write(text)
PY
for g in truncated.glb wrong-magic.glb missing-buffer.gltf singular.gltf missing-joint.gltf huge-count.gltf \
         zero-quaternion.gltf nan-translation.gltf projective.gltf huge-translation.gltf joint-twice.gltf; do
  scene "gltf_${g%.*}" "{\"hand\": \"$W/$g\", \"gestures\": \"$M/gestures.json\", $base_seq}"
done

# Landmark CSV (decode).
hdr="x0,y0,z0$(for i in $(seq 1 20); do printf ',x%d,y%d,z%d' $i $i $i; done)"
row() { python3 -c "print(','.join(['0.5']*63))"; }
good_row=$(row)
printf '%s\n%s\n%s\n' "$hdr" "$good_row" "${good_row%,*}" >"$W/ragged.csv"
printf '%s\n%s\n%s\n' "$hdr" "$good_row" "abc,${good_row#*,}" >"$W/nonnumber.csv"
printf '%s\n%s\n%s\n' "$hdr" "$good_row" "nan,${good_row#*,}" >"$W/nan.csv"
printf '%s\n%s\n' "$hdr" "${good_row%,*}" | cut -d, -f1-30 >"$W/few.csv"
printf '%s\n%s\n' "$hdr" "1e999,${good_row#*,}" >"$W/huge.csv"
printf '%s\n' "$hdr" "$good_row" >"$W/good.csv"


# --- confinement, limits and hostile text (issue 18, docs/farm-safety.md) ---------------------
python3 - "$H" "$W" "$O" <<'PY2'
import json, struct, sys, base64, os
h, w, o = sys.argv[1:4]
tri = struct.pack("<9f", 0, 0, 0, 0.1, 0, 0, 0, 0.1, 0)
def prop(folder, name, buffer_uri, extra=None, positions=tri):
    d = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
         "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
         "accessors": [{"bufferView": 0, "componentType": 5126, "count": len(positions) // 12, "type": "VEC3",
                        "min": [0, 0, 0], "max": [0.1, 0.1, 0]}],
         "bufferViews": [{"buffer": 0, "byteLength": len(positions)}],
         "buffers": [{"uri": buffer_uri, "byteLength": len(positions)}]}
    if extra: d.update(extra)
    open(f"{folder}/{name}", "w").write(json.dumps(d))
def data(b): return "data:application/octet-stream;base64," + base64.b64encode(b).decode()
open(f"{o}/tri.bin", "wb").write(tri)
prop(o, "tri.gltf", "tri.bin")
prop(w, "evil.gltf", "../../../../../../../../etc/shadow")             # the issue's case
prop(w, "evil-encoded.gltf", "..%2F..%2F..%2F..%2F..%2F..%2F..%2Fetc%2Fpasswd")
prop(w, "evil-abs.gltf", f"{o}/tri.bin")
os.symlink(f"{o}/tri.bin", f"{w}/link.bin")
prop(w, "evil-link.gltf", "link.bin")
os.symlink(f"{o}/tri.gltf", f"{w}/link.gltf")
# A PNG header declaring 100000 x 100000 pixels (40 GB as RGBA): refused from the header.
png = b"\x89PNG\r\n\x1a\n" + struct.pack(">I", 13) + b"IHDR" + struct.pack(">II", 100000, 100000) + b"\x08\x06\x00\x00\x00" + b"\0" * 4
prop(w, "huge-texture.gltf", data(tri), {"images": [{"uri": data(png)}]})
prop(w, "four-triangles.gltf", data(tri * 4), positions=tri * 4)
PY2
mkfifo "$W/fifo.json" "$W/fifo.gltf"  # would block a reader forever
scene fifo_gestures "{\"hand\": \"$H/hand-one-triangle.gltf\", \"gestures\": \"fifo.json\", $base_seq}"
scene fifo_prop "{$ok_hand, $base_seq, \"props\": [{\"gltf\": \"fifo.gltf\"}]}"
scene esc_prop_dotdot "{$ok_hand, $base_seq, \"props\": [{\"gltf\": \"../../../../../../../../etc/shadow\"}]}"
scene esc_prop_abs "{$ok_hand, $base_seq, \"props\": [{\"gltf\": \"$O/tri.gltf\"}]}"
scene esc_prop_link "{$ok_hand, $base_seq, \"props\": [{\"gltf\": \"link.gltf\"}]}"
scene esc_hand "{\"hand\": \"../../../../../../..$O/tri.gltf\", \"gestures\": \"$M/gestures.json\", $base_seq}"
scene esc_gestures "{\"hand\": \"$H/hand-one-triangle.gltf\", \"gestures\": \"/etc/passwd\", $base_seq}"
scene esc_decoding "{$ok_hand, \"decoding\": \"../../../../../../../etc/passwd\", $base_seq}"
scene esc_env "{$ok_hand, $base_seq, \"environment\": {\"map\": \"../../../../../../../etc/shadow\"}}"
scene esc_dome "{$ok_hand, $base_seq, \"lights\": [{\"type\": \"dome\", \"map\": \"$O/tri.bin\"}]}"
scene esc_output "{$ok_hand, $base_seq, \"output\": {\"folder\": \"$O/frames\"}}"
scene esc_buffer "{$ok_hand, $base_seq, \"props\": [{\"gltf\": \"evil.gltf\"}]}"
scene esc_buffer_encoded "{$ok_hand, $base_seq, \"props\": [{\"gltf\": \"evil-encoded.gltf\"}]}"
scene esc_buffer_abs "{$ok_hand, $base_seq, \"props\": [{\"gltf\": \"evil-abs.gltf\"}]}"
scene esc_buffer_link "{$ok_hand, $base_seq, \"props\": [{\"gltf\": \"evil-link.gltf\"}]}"
scene huge_texture "{$ok_hand, $base_seq, \"props\": [{\"gltf\": \"huge-texture.gltf\"}]}"
scene four_triangles "{$ok_hand, $base_seq, \"props\": [{\"gltf\": \"four-triangles.gltf\"}]}"
scene big_frames "{$ok_hand, \"sequence\": {\"gestures\": [\"fist\", \"one\"], \"minor_frames\": 40}, \"render\": {\"resolution\": [16, 12], \"spp\": 1}}"
oiiotool --pattern constant:color=0.5,0.5,0.5 1100x1000 3 -d half -o "$W/big-env.exr" >/dev/null 2>&1 || true
scene big_env "{$ok_hand, $base_seq, \"environment\": {\"map\": \"big-env.exr\"}, \"render\": {\"resolution\": [16, 12], \"spp\": 1}}"
# Hostile text: a key with an escape sequence and BEL (valid JSON escapes), raw invalid UTF-8 in a string
# (a JSON syntax error), a path with an OSC title sequence, and a 3000-byte gesture name.
printf '{"hand": "%s/hand-one-triangle.gltf", "gestures": "%s/gestures.json", %s, "\\u001b[2J\\u0007x": 1}\n' "$H" "$M" "$base_seq" >"$W/hostile_key.json"
printf '{"hand": "%s/hand-one-triangle.gltf", "gestures": "%s/gestures.json", %s, "description": "caf\351 \300\257"}\n' "$H" "$M" "$base_seq" >"$W/hostile_utf8.json"
printf '{"hand": "%s/hand-one-triangle.gltf\\u001b]0;pwned\\u0007", "gestures": "%s/gestures.json", %s}\n' "$H" "$M" "$base_seq" >"$W/hostile_path.json"
printf '{"hand": "%s/hand-one-triangle.gltf", "gestures": "%s/gestures.json", "sequence": {"gestures": ["fist", "\\u001b[31m%s"]}}\n' "$H" "$M" "$(head -c 3000 /dev/zero | tr '\0' 'g')" >"$W/hostile_long.json"
{ printf '%s\n' "$hdr"; printf '\033[2J\377,%s\n' "${good_row#*,}"; } >"$W/hostile.csv"
head -c 2000000 /dev/zero | tr '\0' '7' >"$W/long-line.csv"
python3 -c "print(','.join(['0.5'] * 5000))" >"$W/wide.csv"

# Denoise folders (issue 18 point 5): frames without the feature layers, a frame cut short, and frames
# of two sizes; every case must fail in the check pass, before a denoised frame exists.
scene dn "{$ok_hand, \"decoding\": \"$M/decoding.json\", $base_seq, \"render\": {\"resolution\": [8, 6], \"spp\": 1}}"
dn_render() { "$bin" render "$W/dn.json" --format exr --frames "$1" -o "$2" "${@:3}" >/dev/null 2>&1; }
dn_render 1-2 "$W/dn_plain"
dn_render 1-3 "$W/dn_trunc" --denoise-features
f3=$(ls "$W"/dn_trunc/*0003.exr)
head -c "$(($(stat -c %s "$f3") * 2 / 3))" "$f3" >"$W/cut.exr" && mv "$W/cut.exr" "$f3"
dn_render 1 "$W/dn_sizes" --denoise-features
dn_render 2 "$W/dn_sizes" --denoise-features --resolution 10x6
dn_render 1 "$W/dn_wide" --denoise-features --resolution 8192x2
# Headers OpenEXR's two readers read two ways (the denoise_frame fuzz target's out-of-memory inputs).
R=$src/tests/fuzz/regressions/denoise_frame
mkdir -p "$W/dn_twice" "$W/dn_chlist"
cp "$R/oom-de75977d676e9d92398de9cc54b9883721c9ce1c" "$W/dn_twice/frame.0001.exr"
cp "$R/oom-0f6d5be1405f5ea91d58a472a7298fc83bb27774" "$W/dn_chlist/frame.0001.exr"

# A regular file where the output folder's parent should be.
: >"$W/plainfile"

# Data-set randomisation (issue 15): reversed ranges, values outside their domain, negative counts, an
# empty environment folder, unknown keys, randomised lights with the scene's own lights, a bad crop.
ds_base="$ok_hand, \"dataset\": {\"frames\": 3}"
ds() { scene "$1" "{$ds_base, \"randomize\": $2}"; }
ds ds_reversed_palm '{"proportions": {"palm": [1.05, 0.95]}}'
ds ds_proportion_domain '{"proportions": {"segments": [0.5, 1.0]}}'
ds ds_unknown_proportion '{"proportions": {"thumb": [0.9, 1.1]}}'
ds ds_albedo_domain '{"materials": {"albedo": [[0.9, 0.8, 1.7], [0.3, 0.2, 0.1]]}}'
ds ds_reversed_roughness '{"materials": {"roughness": [0.9, 0.1]}}'
ds ds_unknown_material '{"materials": {"metallic": [0, 1]}}'
ds ds_backdrop_shape '{"backdrop": {"albedo": [0.2, 0.8]}}'
ds ds_reversed_temperature '{"lights": {"temperature_k": [8000, 3000]}}'
ds ds_negative_intensity '{"lights": {"intensity": [-2, 1]}}'
ds ds_unknown_light '{"lights": {"fill_ratio": [1, 2]}}'
mkdir -p "$W/no-maps" && echo "not a map" >"$W/no-maps/readme.txt"
ds ds_empty_env "{\"environment\": {\"folder\": \"$W/no-maps\"}}"
ds ds_env_no_folder '{"environment": {"rotation_deg": [0, 90]}}'
ds ds_reversed_env_rotation "{\"environment\": {\"folder\": \"$M\", \"rotation_deg\": [90, 0]}}"
scene ds_lights_with_scene_lights "{$ds_base, \"randomize\": {\"lights\": {\"intensity\": [0.5, 1]}}, \"lights\": [{\"type\": \"point\", \"position\": [0, 1, 1], \"intensity\": 2}]}"
scene ds_negative_frames "{$ok_hand, \"dataset\": {\"frames\": -4}}"
scene crop_negative "{$ok_hand, $base_seq, \"output\": {\"crop\": {\"size\": -256}}}"
scene crop_unknown "{$ok_hand, $base_seq, \"output\": {\"crop\": {\"size\": 256, \"pad\": 0.2}}}"
scene crop_margin "{$ok_hand, $base_seq, \"output\": {\"crop\": {\"size\": 256, \"margin\": -0.1}}}"

# --- the table --------------------------------------------------------------------------------
# name | fragment the single stderr line must contain | command
cases_table=$(cat <<EOT
scene malformed JSON         | malformed.json: line                          | render $W/malformed.json -o $W/out
scene wrong type             | wrong_type.json: /hand                        | render $W/wrong_type.json -o $W/out
scene 1e999 number           | huge_number.json: line 1                      | render $W/huge_number.json -o $W/out
scene unknown key            | unknown_key.json: /outptu                     | render $W/unknown_key.json -o $W/out
scene missing hand           | missing_hand.json: /hand                      | render $W/missing_hand.json -o $W/out
scene missing sequence       | missing_sequence.json: /sequence              | render $W/missing_sequence.json -o $W/out
scene hand file not found    | nope.glb                                      | render $W/hand_not_found.json -o $W/out
scene unknown gesture        | /sequence/gestures/1                          | render $W/unknown_gesture.json -o $W/out
scene minor_frames 0         | zero_minor.json: /sequence/minor_frames       | render $W/zero_minor.json -o $W/out
scene hold_frames -3         | negative_hold.json: /sequence/hold_frames     | render $W/negative_hold.json -o $W/out
scene 10^12 frames           | too_long.json: /sequence                      | render $W/too_long.json -o $W/out
scene prop scale -1          | bad_prop.json: /props/0/scale                 | render $W/bad_prop.json -o $W/out
scene output format          | bad_output_format.json: /output/format        | render $W/bad_output_format.json -o $W/out
scene render spp 0           | bad_spp_scene.json: /render/spp               | render $W/bad_spp_scene.json -o $W/out
scene render resolution      | bad_resolution_scene.json: /render/resolution | render $W/bad_resolution_scene.json -o $W/out
scene render spp string      | string_spp.json: /render/spp                  | render $W/string_spp.json -o $W/out
scene render edge_spp -1     | bad_edge_spp.json: /render/edge_spp          | render $W/bad_edge_spp.json -o $W/out
scene render indirect 0      | bad_indirect.json: /render/indirect_samples  | render $W/bad_indirect.json -o $W/out
scene render sky 65          | bad_sky.json: /render/sky_samples            | render $W/bad_sky.json -o $W/out
scene render hand_spp 1.5    | bad_hand_spp.json: /render/hand_spp          | render $W/bad_hand_spp.json -o $W/out
scene render edge_radius 65  | bad_edge_radius.json: /render/edge_radius_px | render $W/bad_edge_radius.json -o $W/out
scene adaptive threshold < 0 | adaptive_neg.json: /render/adaptive/threshold | render $W/adaptive_neg.json -o $W/out
scene adaptive no threshold  | adaptive_nothr.json: /render/adaptive/threshold | render $W/adaptive_nothr.json -o $W/out
scene light_sampling value   | light_sampling.json: /render/light_sampling   | render $W/light_sampling.json -o $W/out
scene material override      | bad_override.json: /render/material_override  | render $W/bad_override.json -o $W/out
motion on bad scene          | missing_hand.json: /hand                      | motion $W/missing_hand.json --csv $W/out.csv
gestures malformed           | gestures-malformed.json: line                 | render $W/lib_malformed.json -o $W/out
gestures angle out of range  | gestures-range.json: /gestures/1/fingers/index/flex_deg/0 | render $W/lib_range.json -o $W/out
gestures missing finger      | gestures-missing-finger.json: /gestures/1/fingers/ring | render $W/lib_missing-finger.json -o $W/out
gestures flex arity          | gestures-arity.json: /gestures/1/fingers/index/flex_deg | render $W/lib_arity.json -o $W/out
gestures spread type         | gestures-type.json: /gestures/1/fingers/index/spread_deg | render $W/lib_type.json -o $W/out
gestures duplicate name      | gestures-duplicate.json: /gestures/2/name     | render $W/lib_duplicate.json -o $W/out
gestures unknown key         | gestures-unknown-key.json: /gestures/1/colour | render $W/lib_unknown-key.json -o $W/out
gestures 1e999               | gestures-huge.json: line                      | render $W/lib_huge.json -o $W/out
decoding type (render)       | decoding-type.json: /gestures/0/tolerance_deg | render $W/dec_type.json -o $W/out
decoding type (decode)       | decoding-type.json: /gestures/0/tolerance_deg | decode $W/good.csv --library $W/decoding-type.json -o $W/out.csv
decoding unknown finger      | decoding-finger.json: /gestures/0/essential/thumbb | decode $W/good.csv --library $W/decoding-finger.json -o $W/out.csv
decoding no essential finger | decoding-empty.json: /gestures/0/essential    | decode $W/good.csv --library $W/decoding-empty.json -o $W/out.csv
decoding malformed           | decoding-malformed.json                       | decode $W/good.csv --library $W/decoding-malformed.json -o $W/out.csv
glb truncated                | truncated.glb                                 | render $W/gltf_truncated.json -o $W/out
glb wrong magic              | wrong-magic.glb                               | render $W/gltf_wrong-magic.json -o $W/out
gltf missing buffer          | missing-buffer.gltf                           | render $W/gltf_missing-buffer.json -o $W/out
glb singular joint transform | singular.gltf: /nodes/                        | render $W/gltf_singular.json -o $W/out
glb missing WebXR joint      | missing-joint.gltf: /nodes                    | render $W/gltf_missing-joint.json -o $W/out
glb huge accessor count      | huge-count.gltf                               | render $W/gltf_huge-count.json -o $W/out
glb zero quaternion          | zero-quaternion.gltf: /nodes/                  | render $W/gltf_zero-quaternion.json -o $W/out
glb NaN translation          | nan-translation.gltf                          | render $W/gltf_nan-translation.json -o $W/out
gltf projective matrix       | projective.gltf: /nodes                       | render $W/gltf_projective.json -o $W/out
gltf 1e999 translation       | huge-translation.gltf                         | render $W/gltf_huge-translation.json -o $W/out
glb joint twice              | joint-twice.gltf: /nodes/                     | render $W/gltf_joint-twice.json -o $W/out
joint map naming no node     | map_no_node.json: /joint_map/Bone.404         | render $W/map_no_node.json -o $W/out
joint map one joint twice    | map_twice.json: /joint_map/b                  | render $W/map_twice.json -o $W/out
joint map not a joint name   | map_not_joint.json: /joint_map/a              | render $W/map_not_joint.json -o $W/out
hand_parts skin, no skin     | parts_no_skin.json: /hand_parts               | render $W/parts_no_skin.json -o $W/out
unknown skinning method      | bad_skinning.json: /skinning                  | render $W/bad_skinning.json -o $W/out
skin mean free path zero     | skin_radius.json: /skin/radius_mm/0           | render $W/skin_radius.json -o $W/out
skin albedo above 1          | skin_albedo.json: /skin/albedo/0              | render $W/skin_albedo.json -o $W/out
skin unknown key             | skin_key.json: /skin                          | render $W/skin_key.json -o $W/out
skin material, no skin       | skin_no_skin.json: /skin                      | render $W/skin_no_skin.json -o $W/out
glTF subsurface radius < 0   | sss-negative.gltf: /materials/0/extras/subsurface/radius_mm/0 | render $W/sss_extras.json -o $W/out
csv ragged row               | ragged.csv: line 3                            | decode $W/ragged.csv -o $W/out.csv
csv non-number               | nonnumber.csv: line 3                         | decode $W/nonnumber.csv -o $W/out.csv
csv NaN                      | nan.csv: line 3                               | decode $W/nan.csv -o $W/out.csv
csv too few columns          | few.csv: line 1                               | decode $W/few.csv -o $W/out.csv
csv 1e999                    | huge.csv: line 2                              | decode $W/huge.csv -o $W/out.csv
csv missing file             | $W/absent.csv                                 | decode $W/absent.csv -o $W/out.csv
skin joint index past joints | skin-joint-range.gltf: /meshes/0/primitives (JOINTS_0): vertex 0 names joint 7 but skin 0 has 3 | render $W/skin_joint-range.json -o $W/out
skin NaN weight              | skin-nan-weight.gltf: /accessors/3: element 2 is not finite (/meshes/0/primitives/0/attributes/WEIGHTS_0) | render $W/skin_nan-weight.json -o $W/out
skin negative weight         | skin-negative-weight.gltf: /accessors/3: element 3 has a negative weight | render $W/skin_negative-weight.json -o $W/out
skin all-zero weights        | skin-zero-weights.gltf: /meshes/0/primitives/0/attributes/WEIGHTS_0: vertex 4 has weights that sum to zero | render $W/skin_zero-weights.json -o $W/out
skin with no hand joint      | skin-no-hand-joint.gltf: /skins/0: none of its 1 joints is a hand joint | render $W/skin_no-hand-joint.json -o $W/out
denoise no feature layers    | dn_plain/frame.0001.exr: layer colorA: missing channel colorA.R | denoise $W/dn_plain -o $W/out
denoise truncated EXR        | dn_trunc/frame.0003.exr: truncated EXR        | denoise $W/dn_trunc -o $W/out
denoise frames of two sizes  | dn_sizes/frame.0002.exr: size: 10x6 differs from frame.0001.exr's 8x6 | denoise $W/dn_sizes -o $W/out
denoise attribute twice      | dn_twice/frame.0001.exr: not an EXR frame: header attribute 'gt:frame' appears twice | denoise $W/dn_twice -o $W/out
denoise chlist past its size | dn_chlist/frame.0001.exr: not an EXR frame: header attribute 'channels': its channel list does not end | denoise $W/dn_chlist -o $W/out
denoise chunk limit          | dn_wide/frame.0001.exr: a chunk of 2 scanlines x 8192 pixels x | denoise $W/dn_wide -o $W/out --limit frame_chunk_mb=1
cli spp 0                    | --spp                                         | render $W/good.json -o $W/out --spp 0
cli edge-spp -1              | --edge-spp                                    | render $W/good.json -o $W/out --edge-spp -1
cli hand-spp -1              | --hand-spp                                    | render $W/good.json -o $W/out --hand-spp -1
cli indirect-samples 17      | --indirect-samples                            | render $W/good.json -o $W/out --indirect-samples 17
cli sky-samples 0            | --sky-samples                                 | render $W/good.json -o $W/out --sky-samples 0
cli hand-radius 17           | --hand-radius                                 | render $W/good.json -o $W/out --hand-radius 17
cli edge-radius -1           | --edge-radius                                 | render $W/good.json -o $W/out --edge-radius -1
cli spp -4                   | --spp                                         | render $W/good.json -o $W/out --spp -4
cli seed -1                  | --seed                                        | render $W/good.json -o $W/out --seed -1
cli adaptive -1              | --adaptive                                    | render $W/good.json -o $W/out --adaptive -1
cli light sampling           | --light-sampling                              | render $W/good.json -o $W/out --light-sampling some
cli material override        | --material-override                           | render $W/good.json -o $W/out --material-override chrome
cli adaptive min spp 1       | --adaptive-min-spp                            | render $W/good.json -o $W/out --adaptive 0.01 --adaptive-min-spp 1
cli resolution 100000x100000 | --resolution                                  | render $W/good.json -o $W/out --resolution 100000x100000
cli resolution 0x10          | --resolution                                  | render $W/good.json -o $W/out --resolution 0x10
cli resolution text          | --resolution                                  | render $W/good.json -o $W/out --resolution big
cli frames 0                 | --frames                                      | render $W/good.json -o $W/out --frames 0
cli frames reversed          | --frames                                      | render $W/good.json -o $W/out --frames 3-1
cli frames past end          | --frames                                      | render $W/good.json -o $W/out --frames 1-999
cli frames text              | --frames                                      | render $W/good.json -o $W/out --frames one
cli threads -1               | --threads                                     | render $W/good.json -o $W/out --threads -1
cli scene missing            | absent.json                                   | render $W/absent.json -o $W/out
cli output under a file      | $W/plainfile/out                              | render $W/good.json -o $W/plainfile/out
cli output under /proc       | /proc/version/x                               | render $W/good.json -o /proc/version/x
cli decode smoothing 0       | --smoothing                                   | decode $W/good.csv --smoothing 0 -o $W/out.csv
cli decode aspect            | --aspect                                      | decode $W/good.csv --aspect 16/0 -o $W/out.csv
decode output /dev/full      | /dev/full                                     | decode $W/good.csv -o /dev/full
motion /dev/full             | --csv                                         | motion $W/good.json --csv /dev/full
motion stdout to /dev/full   | --csv                                         | motion $W/good.json --csv - >/dev/full
fifo as gesture library      | fifo.json: not a regular file                 | render $W/fifo_gestures.json -o $W/out
fifo as prop glTF            | fifo.gltf: not a regular file                 | render $W/fifo_prop.json -o $W/out
conf prop ../etc/shadow      | esc_prop_dotdot.json: /props/0/gltf: path "../../../../../../../../etc/shadow" resolves to "/etc/shadow", outside the allowed roots | render $W/esc_prop_dotdot.json -o $W/out
conf prop absolute outside   | esc_prop_abs.json: /props/0/gltf: path "$O/tri.gltf" resolves to | render $W/esc_prop_abs.json -o $W/out
conf prop symlink outside    | esc_prop_link.json: /props/0/gltf: path "link.gltf" resolves to "$O/tri.gltf" | render $W/esc_prop_link.json -o $W/out
conf hand via ..             | esc_hand.json: /hand: path                    | render $W/esc_hand.json -o $W/out
conf gestures /etc/passwd    | esc_gestures.json: /gestures: path "/etc/passwd" | render $W/esc_gestures.json -o $W/out
conf decoding via ..         | esc_decoding.json: /decoding: path            | render $W/esc_decoding.json -o $W/out
conf environment map         | esc_env.json: /environment/map: path          | render $W/esc_env.json -o $W/out
conf dome light map          | esc_dome.json: /lights/0/map: path            | render $W/esc_dome.json -o $W/out
conf output folder           | esc_output.json: /output/folder: path         | render $W/esc_output.json
conf glTF buffer etc/shadow  | evil.gltf: /buffers/0/uri: path "../../../../../../../../etc/shadow" resolves to "/etc/shadow" | render $W/esc_buffer.json -o $W/out
conf glTF buffer %2F         | evil-encoded.gltf: /buffers/0/uri: path       | render $W/esc_buffer_encoded.json -o $W/out
conf glTF buffer absolute    | evil-abs.gltf: /buffers/0/uri: absolute path  | render $W/esc_buffer_abs.json -o $W/out
conf glTF buffer symlink     | evil-link.gltf: /buffers/0/uri: path "link.bin" resolves to "$O/tri.bin" | render $W/esc_buffer_link.json -o $W/out
conf export copies nothing   | evil.gltf: /buffers/0/uri                     | export $W/esc_buffer.json -o $W/out.glb
conf motion etc/shadow       | evil.gltf: /buffers/0/uri                     | motion $W/esc_buffer.json --csv $W/out.csv
conf --allow-path not a dir  | --allow-path                                  | render $W/good.json -o $W/out --allow-path $W/nope
limit 40 GB texture          | huge-texture.gltf: /images/0: image of 100000x100000 pixels exceeds the limit image_mpixels=64 | render $W/huge_texture.json -o $W/out
limit triangles per mesh     | four-triangles.gltf: /meshes/0: mesh of 4 triangles exceeds the limit mesh_triangles=3 | render $W/four_triangles.json -o $W/out --limit mesh_triangles=3
limit triangles in total     | exceeds the limit total_triangles=4           | render $W/four_triangles.json -o $W/out --limit total_triangles=4
limit frames                 | big_frames.json: /sequence: a sequence of 41 frames exceeds the limit frames=40 | render $W/big_frames.json -o $W/out --limit frames=40
limit samples per frame      | /render: 16x12 pixels at 2 spp exceeds the limit samples_per_frame=200 | render $W/good.json -o $W/out --spp 2 --limit samples_per_frame=200
limit edge samples per frame | /render: 16x12 pixels at 4 spp (edge_spp) exceeds the limit samples_per_frame=700 | render $W/good.json -o $W/out --spp 2 --edge-spp 4 --limit samples_per_frame=700
limit hand samples per frame | /render: 16x12 pixels at 6 spp (hand_spp) exceeds the limit samples_per_frame=1000 | render $W/good.json -o $W/out --spp 2 --edge-spp 4 --hand-spp 6 --limit samples_per_frame=1000
limit environment map        | big-env.exr: environment map of 1100x1000 pixels exceeds the limit environment_mpixels=1 | render $W/big_env.json -o $W/out --limit environment_mpixels=1
limit csv line               | long-line.csv: line 1: line longer than 1048576 bytes exceeds the limit csv_line_kb=1024 | decode $W/long-line.csv -o $W/out.csv
limit csv columns            | wide.csv: line 1: more than 4096 fields exceeds the limit csv_columns=4096 | decode $W/wide.csv -o $W/out.csv
limit unknown name           | --limit: unknown limit "nope"                 | render $W/good.json -o $W/out --limit nope=3
limit not a number           | --limit: expected frames=N                    | render $W/good.json -o $W/out --limit frames=many
text hostile key             | hostile_key.json: /\x1b[2J\x07x: unknown key "\x1b[2J\x07x" | render $W/hostile_key.json -o $W/out
text invalid UTF-8 in scene  | hostile_utf8.json: line 1                     | render $W/hostile_utf8.json -o $W/out
text hostile path            | hand-one-triangle.gltf\x1b]0;pwned\x07       | render $W/hostile_path.json -o $W/out
text long hostile gesture    | /sequence/gestures/1                          | render $W/hostile_long.json -o $W/out
text hostile csv field       | hostile.csv: line 2: column x0: expected a number, got "\x1b[2J\xff" | decode $W/hostile.csv -o $W/out.csv
dataset reversed palm        | ds_reversed_palm.json: /randomize/proportions/palm: reversed range | render $W/ds_reversed_palm.json -o $W/out
dataset proportion domain    | ds_proportion_domain.json: /randomize/proportions/segments/0 | render $W/ds_proportion_domain.json -o $W/out
dataset unknown proportion   | ds_unknown_proportion.json: /randomize/proportions/thumb | render $W/ds_unknown_proportion.json -o $W/out
dataset albedo above 1       | ds_albedo_domain.json: /randomize/materials/albedo/0/2 | render $W/ds_albedo_domain.json -o $W/out
dataset reversed roughness   | ds_reversed_roughness.json: /randomize/materials/roughness: reversed range | render $W/ds_reversed_roughness.json -o $W/out
dataset unknown material key | ds_unknown_material.json: /randomize/materials/metallic | render $W/ds_unknown_material.json -o $W/out
dataset backdrop not colours | ds_backdrop_shape.json: /randomize/backdrop/albedo | render $W/ds_backdrop_shape.json -o $W/out
dataset reversed temperature | ds_reversed_temperature.json: /randomize/lights/temperature_k: reversed range | render $W/ds_reversed_temperature.json -o $W/out
dataset negative intensity   | ds_negative_intensity.json: /randomize/lights/intensity/0 | render $W/ds_negative_intensity.json -o $W/out
dataset unknown light key    | ds_unknown_light.json: /randomize/lights/fill_ratio | render $W/ds_unknown_light.json -o $W/out
dataset empty env folder     | ds_empty_env.json: /randomize/environment/folder: no .exr or .hdr map | render $W/ds_empty_env.json -o $W/out
dataset env without folder   | ds_env_no_folder.json: /randomize/environment | render $W/ds_env_no_folder.json -o $W/out
dataset reversed env rotation | ds_reversed_env_rotation.json: /randomize/environment/rotation_deg: reversed range | render $W/ds_reversed_env_rotation.json -o $W/out
dataset lights and own lights | ds_lights_with_scene_lights.json: /randomize/lights | render $W/ds_lights_with_scene_lights.json -o $W/out
dataset negative frames      | ds_negative_frames.json: /dataset/frames      | render $W/ds_negative_frames.json -o $W/out
crop negative size           | crop_negative.json: /output/crop/size         | render $W/crop_negative.json -o $W/out
crop unknown key             | crop_unknown.json: /output/crop/pad           | render $W/crop_unknown.json -o $W/out
crop negative margin         | crop_margin.json: /output/crop/margin         | render $W/crop_margin.json -o $W/out
EOT
)

run_case() {  # name fragment command...; asserts exit 2, one stderr line with fragment, no output
  local name=$1 fragment=$2 cmd=$3
  cases=$((cases + 1))
  rm -rf "$W/out" "$W/out.csv" "$W/out.glb" "$O/frames"
  eval "\"$bin\" $cmd" >"$W/stdout" 2>"$W/stderr" </dev/null
  local rc=$? lines why=""
  lines=$(wc -l <"$W/stderr")
  [ "$rc" -eq 2 ] || why="exit code $rc, expected 2"
  [ -z "$why" ] && [ "$lines" -ne 1 ] && why="$lines lines on stderr, expected 1"
  [ -z "$why" ] && ! grep -qF -- "$fragment" "$W/stderr" && why="stderr lacks '$fragment'"
  # Safe to print (issue 18): no control byte but the final newline, valid UTF-8, a short line.
  [ -z "$why" ] && LC_ALL=C grep -q $'[\x01-\x09\x0b-\x1f\x7f]' "$W/stderr" && why="raw control bytes on stderr"
  [ -z "$why" ] && ! iconv -f UTF-8 -t UTF-8 "$W/stderr" >/dev/null 2>&1 && why="stderr is not valid UTF-8"
  [ -z "$why" ] && [ "$(wc -c <"$W/stderr")" -gt 1600 ] && why="stderr line longer than 1600 bytes"
  if [ -z "$why" ] && { [ -e "$W/out.csv" ] || [ -e "$W/out.glb" ] || [ -e "$O/frames" ] ||
                        { [ -d "$W/out" ] && [ -n "$(ls -A "$W/out")" ]; }; }; then
    why="output written"
  fi
  if [ -n "$why" ]; then
    failures=$((failures + 1))
    echo "FAIL: $name: $why"
    echo "  command: gesturetrace $cmd"
    sed 's/^/  stderr: /' "$W/stderr" | head -5
  else
    echo "ok: $name: $(cat "$W/stderr")"
  fi
}

while IFS= read -r line; do
  [ -z "$line" ] && continue
  name=$(echo "${line%%|*}" | sed 's/ *$//')
  rest=${line#*|}
  fragment=$(echo "${rest%%|*}" | sed 's/^ *//; s/ *$//')
  cmd=$(echo "${rest#*|}" | sed 's/^ *//')
  run_case "$name" "$fragment" "$cmd"
done <<<"$cases_table"

# --- full disk --------------------------------------------------------------------------------
# A tmpfs too small for one frame (root only): the frame fails (exit 1, README "Exit codes"), its
# message names the frame file, and neither a final-named frame nor a temporary is left behind.
if [ "$(id -u)" -eq 0 ] && mkdir -p "$W/full" && mount -t tmpfs -o size=64k tmpfs "$W/full" 2>/dev/null; then
  mounted="$W/full"
  cases=$((cases + 1))
  "$bin" render "$W/good.json" -o "$W/full/frames" --frames 1 --resolution 320x240 --format exr \
    >"$W/stdout" 2>"$W/stderr" </dev/null
  rc=$?
  left=$(find "$W/full/frames" -name 'frame.*' -o -name '.*.tmp.*' 2>/dev/null | grep -v labels || true)
  if [ "$rc" -ne 1 ] || ! grep -q "frame 1 failed: .*frame.0001.exr" "$W/stderr" || [ -n "$left" ]; then
    failures=$((failures + 1))
    echo "FAIL: full disk: exit $rc, files left: [$left]"
    sed 's/^/  stderr: /' "$W/stderr" | head -5
  else
    echo "ok: full disk (tmpfs 64k): exit 1, $(grep failed "$W/stderr")"
  fi
  umount "$W/full" && mounted=""
else
  echo "skip: full-disk tmpfs case (needs root and mount)"
fi

echo "bad_input: $cases cases, $failures failed"
[ "$failures" -eq 0 ]
