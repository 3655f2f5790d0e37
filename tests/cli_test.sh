#!/usr/bin/env bash
# End-to-end test of `semroad world`: outputs, the Khronos glTF validator, determinism, errors.
# usage: cli_test.sh SEMROAD_BINARY SOURCE_DIR WORK_DIR NODE
set -euo pipefail
semroad=$1 src=$2 work=$3 node=$4
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }

for scenario in town_loop hills seasons; do
  "$semroad" world "$src/scenarios/$scenario.yaml" --out "$work/$scenario" > "$work/$scenario.log" 2>&1 \
    || { cat "$work/$scenario.log"; fail "semroad world $scenario"; }
  for f in world.glb topview.png ground_truth/entities.json ground_truth/lanes.json ground_truth/roads.json; do
    [ -s "$work/$scenario/$f" ] || fail "$scenario: $f missing or empty"
  done
  "$node" "$src/tools/gltf_validator/validate.js" "$work/$scenario/world.glb" || fail "$scenario: glTF validator"
done

# The same scenario twice gives byte-identical outputs.
"$semroad" world "$src/scenarios/town_loop.yaml" --out "$work/again" > /dev/null 2>&1
diff -r "$work/town_loop" "$work/again" > /dev/null || fail "two runs of town_loop differ"

# Datasets: written, read back by the core's reader, byte-identical from run to run (sensors of
# every drive without frames; then rendered frames, labels and instance images of a short drive).
"$semroad" simulate "$src/scenarios/town_loop.yaml" --out "$work/sim_a" --frames none > /dev/null 2>&1 || fail "simulate"
"$semroad" simulate "$src/scenarios/town_loop.yaml" --out "$work/sim_b" --frames none > /dev/null 2>&1 || fail "simulate again"
diff -r "$work/sim_a" "$work/sim_b" > /dev/null || fail "two simulations of town_loop differ"
for run in a b; do
  "$semroad" simulate "$src/scenarios/town_loop.yaml" --out "$work/frames_$run" --drives loc_summer \
    --max-seconds 1.5 > "$work/frames_$run.log" 2>&1 || { cat "$work/frames_$run.log"; fail "simulate with frames"; }
done
diff -r "$work/frames_a" "$work/frames_b" > /dev/null || fail "two renderings of loc_summer differ"
cam0="$work/frames_a/loc_summer/mav0/cam0"
frames=$(($(wc -l < "$cam0/data.csv") - 1))
[ "$frames" -eq 16 ] || fail "expected 16 frames in 1.5 s at 10 Hz, got $frames"
for sub in data instances labels; do
  [ "$(ls "$cam0/$sub" | wc -l)" -eq "$frames" ] || fail "cam0/$sub: not one file per frame"
done
grep -q '"format":"semroad-labels"' "$cam0/labels/$(ls "$cam0/labels" | head -1)" || fail "labels format"
# Perception evaluation with the oracle detector on those frames.
"$semroad" eval-perception "$work/frames_a" --detector oracle --out "$work/eval" > "$work/eval.log" 2>&1 \
  || { cat "$work/eval.log"; fail "eval-perception"; }
for f in results.json table.md error_histogram_poles.png error_histogram_lane_samples.png; do
  [ -s "$work/eval/$f" ] || fail "eval-perception: $f missing"
done
grep -q '"lane_samples"' "$work/eval/results.json" || fail "eval-perception: results.json without lane samples"
"$semroad" eval-perception "$work/frames_a" --detector image --out "$work/eval_image" > "$work/eval_image.log" 2>&1 \
  || { cat "$work/eval_image.log"; fail "eval-perception with the image detector"; }
# The learned detector: the shipped model, or, in a build without libtorch, a clear refusal; a
# model file that is not one is refused by name.
if "$semroad" eval-perception "$work/frames_a" --detector learned --out "$work/eval_learned" \
    > "$work/eval_learned.log" 2>&1; then
  grep -q '"lane_samples"' "$work/eval_learned/results.json" || fail "learned: results.json"
  echo "not a model" > "$work/bad.pt"
  if "$semroad" eval-perception "$work/frames_a" --detector learned --model "$work/bad.pt" \
      --out "$work/eval_bad" 2> "$work/bad.err"; then
    fail "eval-perception with a corrupt model accepted"
  fi
  grep -q "bad.pt: not a readable model" "$work/bad.err" || { cat "$work/bad.err"; fail "corrupt model message"; }
else
  grep -q "built without libtorch" "$work/eval_learned.log" \
    || { cat "$work/eval_learned.log"; fail "eval-perception with the learned detector"; }
fi
if "$semroad" eval-perception "$work/sim_a" --detector oracle --out "$work/eval_none" 2> "$work/eval.err"; then
  fail "eval-perception without labels accepted"
fi
grep -q "no labels for this frame" "$work/eval.err" || { cat "$work/eval.err"; fail "eval-perception error message"; }
# Mapping with the oracle on four rendered seconds of an RTK drive, twice: the same trajectory,
# landmarks and map, judged against the world's ground truth; a dataset without images and a
# missing ground truth are refused.
"$semroad" simulate "$src/scenarios/town_loop.yaml" --out "$work/map_data" --drives map_summer \
  --max-seconds 4 > /dev/null 2>&1 || fail "simulate map_summer"
for run in a b; do
  "$semroad" map "$work/map_data/map_summer" --detector oracle --out "$work/map_$run.smap" --report "$work/map_$run" \
    --truth "$work/town_loop/ground_truth" > "$work/map_$run.log" 2>&1 || { cat "$work/map_$run.log"; fail "map"; }
done
for f in trajectory.tum landmarks.csv report.json summary.md errors.png; do
  [ -s "$work/map_a/$f" ] || fail "map: $f missing"
done
cmp -s "$work/map_a/trajectory.tum" "$work/map_b/trajectory.tum" || fail "two mappings differ (trajectory)"
cmp -s "$work/map_a/landmarks.csv" "$work/map_b/landmarks.csv" || fail "two mappings differ (landmarks)"
cmp -s "$work/map_a.smap" "$work/map_b.smap" || fail "two mappings differ (map file)"
grep -q '"rmse_m"' "$work/map_a/report.json" || fail "map: no trajectory error in report.json"
grep -q '"map_errors"' "$work/map_a/report.json" || fail "map: no errors against the world in report.json"
"$semroad" view "$work/map_a.smap" --out "$work/view" > /dev/null || fail "view"
[ -s "$work/view/topview.png" ] || fail "view: topview.png missing"
"$node" "$src/tools/gltf_validator/validate.js" "$work/view/map.glb" || fail "view: glTF validator"
if "$semroad" view "$work/map_a/report.json" --out "$work/view_none" 2> "$work/view.err"; then
  fail "view of a file that is no map accepted"
fi
grep -q "not a semroad map" "$work/view.err" || { cat "$work/view.err"; fail "view error message"; }
# The paper's initialization of the ground planes (the car barely moves in these 4 s: the
# planes fitted are judged in the unit and rendered tests), and the initial planes reported.
"$semroad" map "$work/map_data/map_summer" --detector oracle --out "$work/map_obs.smap" --report "$work/map_obs" \
  --ground-init observations > "$work/map_obs.log" 2>&1 || { cat "$work/map_obs.log"; fail "map --ground-init"; }
grep -q '"initial_ground_planes"' "$work/map_obs/report.json" || fail "map: no initial ground planes in report.json"
if "$semroad" map "$work/map_data/map_summer" --out "$work/none.smap" --ground-init guess 2> "$work/init.err"; then
  fail "map with an unknown --ground-init accepted"
fi
grep -q "expected extrinsics or observations" "$work/init.err" || { cat "$work/init.err"; fail "--ground-init error message"; }
if "$semroad" map "$work/map_data/map_summer" --detector oracle --out "$work/none.smap" --truth "$work/nowhere" \
  2> "$work/map_truth.err"; then
  fail "map with a missing ground truth accepted"
fi
grep -q "nowhere/entities.json" "$work/map_truth.err" || { cat "$work/map_truth.err"; fail "map --truth error message"; }
# Localization on that map (the mapping drive itself, oracle detections): every output; a
# truncated map and a dataset without frames are refused, and leave no output folder behind.
"$semroad" localize "$work/map_data/map_summer" --map "$work/map_a.smap" --detector oracle \
  --out "$work/loc" --truth "$work/town_loop/ground_truth" > "$work/loc.log" 2>&1 \
  || { cat "$work/loc.log"; fail "localize"; }
for f in trajectory.tum states.csv stats.json summary.md timeline.png errors.png; do
  [ -s "$work/loc/$f" ] || fail "localize: $f missing"
done
grep -q '"after_first_tight_lock"' "$work/loc/stats.json" || fail "localize: no error in stats.json"
grep -q '"associations"' "$work/loc/stats.json" || fail "localize: no associations judged in stats.json"
if "$semroad" localize "$work/map_data/map_summer" --map "$work/map_a.smap" --out "$work/loc_none" \
  --truth "$work/nowhere" 2> "$work/loc_truth.err"; then
  fail "localize with a missing ground truth accepted"
fi
grep -q "nowhere/entities.json" "$work/loc_truth.err" || { cat "$work/loc_truth.err"; fail "localize --truth error message"; }
head -c $(( $(stat -c %s "$work/map_a.smap") - 10 )) "$work/map_a.smap" > "$work/truncated.smap"
if "$semroad" localize "$work/map_data/map_summer" --map "$work/truncated.smap" --out "$work/loc_none" \
  2> "$work/loc.err"; then
  fail "localize on a truncated map accepted"
fi
grep -q "truncated.smap: truncated" "$work/loc.err" || { cat "$work/loc.err"; fail "localize error message"; }
# The conventional baseline on the same trajectory: its maps over K, byte-identical twice, and
# localization on one (the point features as detector); a trajectory of another drive is refused.
for run in a b; do
  "$semroad" point-map "$work/map_data/map_summer" --trajectory "$work/map_a/trajectory.tum" \
    --out "$work/points_$run" --keep 10,all,all:binary > "$work/points_$run.log" 2>&1 \
    || { cat "$work/points_$run.log"; fail "point-map"; }
done
for f in points_k10.pmap points_all.pmap points_all_binary.pmap summary.md report.json; do
  [ -s "$work/points_a/$f" ] || fail "point-map: $f missing"
done
cmp -s "$work/points_a/points_all.pmap" "$work/points_b/points_all.pmap" || fail "two point maps differ"
"$semroad" localize "$work/map_data/map_summer" --map "$work/points_a/points_all.pmap" \
  --out "$work/loc_points" > "$work/loc_points.log" 2>&1 || { cat "$work/loc_points.log"; fail "localize on a point map"; }
grep -q "point-feature detector" "$work/loc_points.log" || fail "localize on a point map: detector"
grep -q '"feature_points"' "$work/loc_points/stats.json" || fail "localize on a point map: no feature points counted"
awk '{ $1 = $1 + 1000; print }' "$work/map_a/trajectory.tum" > "$work/elsewhere.tum"
if "$semroad" point-map "$work/map_data/map_summer" --trajectory "$work/elsewhere.tum" --out "$work/points_none" \
  2> "$work/points.err"; then
  fail "point-map on another drive's trajectory accepted"
fi
grep -q "elsewhere.tum:1: no frame of" "$work/points.err" || { cat "$work/points.err"; fail "point-map error message"; }
if "$semroad" point-map "$work/map_data/map_summer" --trajectory "$work/map_a/trajectory.tum" --out "$work/points_none" \
  --keep 10,many 2> "$work/keep.err"; then
  fail "point-map with a bad --keep accepted"
fi
grep -q "expected whole numbers" "$work/keep.err" || { cat "$work/keep.err"; fail "--keep error message"; }
if "$semroad" point-map "$work/map_data/map_summer" --trajectory "$work/map_a/trajectory.tum" --out "$work/points_none" \
  --keep all:bits 2> "$work/keep.err"; then
  fail "point-map with an unknown descriptor kind accepted"
fi
grep -q "expected ':binary'" "$work/keep.err" || { cat "$work/keep.err"; fail "--keep kind error message"; }
# semroad run refuses bad bounds and options before it starts (the run itself is CI's
# ci_short step).
if "$semroad" run "$src/scenarios/ci_short.yaml" --out "$work/run_none" --expect "$work/nowhere.yaml" \
  2> "$work/expect.err"; then
  fail "run with a missing bounds file accepted"
fi
grep -q "nowhere.yaml" "$work/expect.err" || { cat "$work/expect.err"; fail "run --expect error message"; }
if "$semroad" run "$src/scenarios/ci_short.yaml" --out "$work/run_none" --keep-frames maybe \
  2> "$work/keep_frames.err"; then
  fail "run with a bad --keep-frames accepted"
fi
grep -q "expected yes or no" "$work/keep_frames.err" || { cat "$work/keep_frames.err"; fail "--keep-frames message"; }
if "$semroad" run "$src/scenarios/ci_short.yaml" --out "$work/run_none" --threads 0 \
  2> "$work/threads.err"; then
  fail "run with --threads 0 accepted"
fi
grep -q "expected a whole number from 1 to 64" "$work/threads.err" || { cat "$work/threads.err"; fail "--threads message"; }
[ ! -e "$work/run_none" ] || fail "a refused run left outputs behind"
mkdir -p "$work/no_frames/mav0"
cp -r "$work/map_data/map_summer/mav0/imu0" "$work/map_data/map_summer/mav0/gnss0" \
  "$work/map_data/map_summer/mav0/georeference.yaml" "$work/no_frames/mav0/"
mkdir -p "$work/no_frames/mav0/cam0"
cp "$work/map_data/map_summer/mav0/cam0/sensor.yaml" "$work/no_frames/mav0/cam0/"
head -1 "$work/map_data/map_summer/mav0/cam0/data.csv" > "$work/no_frames/mav0/cam0/data.csv"
if "$semroad" localize "$work/no_frames" --map "$work/map_a.smap" --out "$work/loc_none" \
  2> "$work/loc_frames.err"; then
  fail "localize without frames accepted"
fi
grep -q "no camera frames" "$work/loc_frames.err" || { cat "$work/loc_frames.err"; fail "localize: frames message"; }
[ ! -e "$work/loc_none" ] || fail "a refused localization left outputs behind"
if "$semroad" map "$work/sim_a/map_summer" --detector oracle --out "$work/none.smap" 2> "$work/map.err"; then
  fail "map without images accepted"
fi
grep -q "cannot read the frame" "$work/map.err" || { cat "$work/map.err"; fail "map error message"; }
"$semroad" render "$src/scenarios/town_loop.yaml" --drive map_summer --time 40 --out "$work/still/f.png" \
  --contact-sheet yes > /dev/null 2>&1 || fail "render"
for f in f.png f_labels.png f.json f_contact_sheet.png; do [ -s "$work/still/$f" ] || fail "render: $f missing"; done
if "$semroad" render "$src/scenarios/town_loop.yaml" --drive nowhere --time 1 --out "$work/x.png" 2> "$work/render.err"; then
  fail "render of an unknown drive accepted"
fi
grep -q "no drive named 'nowhere'" "$work/render.err" || { cat "$work/render.err"; fail "render error message"; }
"$semroad" dataset-info "$work/sim_a/map_summer" > "$work/info.txt" || fail "dataset-info"
grep -q "gnss0: .* (rtk)" "$work/info.txt" || { cat "$work/info.txt"; fail "mapping drive without RTK"; }
"$semroad" dataset-info "$work/sim_a/loc_summer" | grep -q "(consumer)" || fail "localization drive without consumer GPS"
sed -i '5s/,[^,]*,/,oops,/' "$work/sim_a/map_summer/mav0/imu0/data.csv"
if "$semroad" dataset-info "$work/sim_a/map_summer" 2> "$work/info.err"; then fail "corrupt dataset accepted"; fi
grep -q "imu0/data.csv:5: column 'w_RS_S_x \[rad s^-1\]': expected a number, got 'oops'" "$work/info.err" \
  || { cat "$work/info.err"; fail "unexpected dataset error"; }

# Bad input: a non-zero exit and a message naming the file, line and key.
cat > "$work/bad.yaml" <<'YAML'
version: 1
name: bad
world:
  lanes: {per_direction: 7}
routes: []
drives: []
YAML
if "$semroad" world "$work/bad.yaml" --out "$work/bad" 2> "$work/bad.err"; then fail "bad scenario accepted"; fi
grep -q "bad.yaml:4: world.lanes.per_direction: expected an integer in \[1, 4\], got 7" "$work/bad.err" \
  || { cat "$work/bad.err"; fail "unexpected error message"; }
[ ! -e "$work/bad" ] || fail "a refused scenario left outputs behind"
if "$semroad" world "$work/missing.yaml" --out "$work/x" 2> "$work/missing.err"; then fail "missing file accepted"; fi
grep -q "missing.yaml: cannot open" "$work/missing.err" || fail "missing file message"
echo "cli test passed"
