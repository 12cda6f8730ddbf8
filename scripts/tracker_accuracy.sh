#!/bin/bash
# The depth tracker's accuracy table of docs/benchmarks.md: the paper's Tables 1-2 with Stage I from
# depth (`--kinematics tracker`, deterministic), every mode, plus the object pose error against the
# ground truth.
#   scripts/tracker_accuracy.sh [WORKDIR]     (default: /tmp/hoi-accuracy, shared with accuracy.sh)
# HOI_KNOWN_OBJECT=1 gives the tracker each sequence's own object mesh (`--object-model`) instead of
# fusing one; HOI_RUN_ARGS adds arguments to every `hoi run`; HOI_SYNTH_SEEDS="1 2 3" runs the
# sequences generated with each sensor-noise seed (`hoi synth --seed S`; seed 1 in WORKDIR/SEQ, the
# others in WORKDIR/seedS/SEQ) and prints means over them, with each seed's pixel error.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
hoi="${HOI:-$here/build/bin/hoi}"
work="${1:-/tmp/hoi-accuracy}"
mkdir -p "$work"
read -r -a run_args <<< "${HOI_RUN_ARGS:-}"
read -r -a seeds <<< "${HOI_SYNTH_SEEDS:-1}"
tag=tracker
if [ "${HOI_KNOWN_OBJECT:-0}" = 1 ]; then tag=known; fi
rows="$(mktemp)"
evaluation="$(mktemp --suffix=.json)"  # per run of the script: two may share WORKDIR
trap 'rm -f "$rows" "$evaluation"' EXIT
echo "| sequence | mode | px error | tip error mm | PCK AUC | implausible | object mm | object deg | kinematic ms (median) | px per seed |"
echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
for seq in movebox rotatebottle handletoy; do
  for mode in bl cso cso+fri full; do
    : > "$rows"
    for seed in "${seeds[@]}"; do
      folder="$work/$seq"
      [ "$seed" = 1 ] || folder="$work/seed$seed/$seq"
      [ -f "$folder/sequence.json" ] || "$hoi" synth --scenario "$seq" --seed "$seed" --out "$folder" > /dev/null
      out="$folder/../${seq}_${mode}_${tag}.json"
      known=()
      [ "$tag" = known ] && known=(--object-model "$folder/object.ply")
      "$hoi" run "$folder" --kinematics tracker --mode "$mode" "${known[@]}" "${run_args[@]}" --out "$out" > /dev/null
      "$hoi" eval --sequence "$folder" --results "$out" --json "$evaluation" > /dev/null
      python3 - "$out" "$evaluation" "$mode" >> "$rows" <<'PY'
import json, sys
run = json.load(open(sys.argv[1]))['frames']
m = json.load(open(sys.argv[2]))['modes'][sys.argv[3]]
kin = sorted(f['timings_ms']['kinematic'] for f in run)
print(m['mean_px_error'], m['mean_tip_error_mm'], m['pck_auc'], m['implausible_ratio'], m['object_translation_error_mm'],
      m['object_rotation_error_deg'], kin[len(kin) // 2])
PY
    done
    python3 - "$rows" "$seq" "$mode" <<'PY'
import statistics as s, sys
rows = [[float(v) for v in line.split()] for line in open(sys.argv[1])]
mean = [s.mean(column) for column in zip(*rows)]
print(f"| {sys.argv[2]} | {sys.argv[3]} | {mean[0]:.2f} | {mean[1]:.2f} | {mean[2]:.3f} | {100 * mean[3]:.1f} % | "
      f"{mean[4]:.1f} | {mean[5]:.2f} | {mean[6]:.1f} | " + " / ".join(f"{r[0]:.2f}" for r in rows) + " |")
PY
  done
done
