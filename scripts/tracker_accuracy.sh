#!/bin/bash
# The depth tracker's accuracy table of docs/benchmarks.md: the paper's Tables 1-2 with Stage I from
# depth (`--kinematics tracker`, deterministic), every mode, plus the object pose error against the
# ground truth.
#   scripts/tracker_accuracy.sh [WORKDIR]     (default: /tmp/hoi-accuracy, shared with accuracy.sh)
# HOI_KNOWN_OBJECT=1 gives the tracker each sequence's own object mesh (`--object-model`) instead of
# fusing one; HOI_RUN_ARGS adds arguments to every `hoi run`.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
hoi="${HOI:-$here/build/bin/hoi}"
work="${1:-/tmp/hoi-accuracy}"
mkdir -p "$work"
read -r -a run_args <<< "${HOI_RUN_ARGS:-}"
tag=tracker
if [ "${HOI_KNOWN_OBJECT:-0}" = 1 ]; then tag=known; fi
echo "| sequence | mode | px error | tip error mm | PCK AUC | implausible | object mm | object deg | kinematic ms (median) |"
echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"
for seq in movebox rotatebottle handletoy; do
  [ -f "$work/$seq/sequence.json" ] || "$hoi" synth --scenario "$seq" --out "$work/$seq" > /dev/null
  for mode in bl cso cso+fri full; do
    out="$work/${seq}_${mode}_${tag}.json"
    known=()
    [ "$tag" = known ] && known=(--object-model "$work/$seq/object.ply")
    "$hoi" run "$work/$seq" --kinematics tracker --mode "$mode" "${known[@]}" "${run_args[@]}" --out "$out" > /dev/null
    "$hoi" eval --sequence "$work/$seq" --results "$out" --json "$work/eval_tracker.json" > /dev/null
    python3 - "$work/$seq/ground_truth.json" "$out" "$work/eval_tracker.json" "$seq" "$mode" <<'PY'
import json, math, sys
truth = {f['index']: f for f in json.load(open(sys.argv[1]))['frames']}
run = json.load(open(sys.argv[2]))['frames']
m = json.load(open(sys.argv[3]))['modes'][sys.argv[5]]
mm = deg = 0.0
for f in run:
    W, G = f['object_pose'], truth[f['index']]['object_pose']
    mm += 1000 * math.sqrt(sum((W[i][3] - G[i][3]) ** 2 for i in range(3)))
    trace = sum(W[k][i] * G[k][i] for i in range(3) for k in range(3))
    deg += math.degrees(math.acos(max(-1.0, min(1.0, (trace - 1) / 2))))
kin = sorted(f['timings_ms']['kinematic'] for f in run)
print(f"| {sys.argv[4]} | {sys.argv[5]} | {m['mean_px_error']:.2f} | {m['mean_tip_error_mm']:.2f} | {m['pck_auc']:.3f} | "
      f"{100 * m['implausible_ratio']:.1f} % | {mm / len(run):.1f} | {deg / len(run):.2f} | {kin[len(kin) // 2]:.1f} |")
PY
  done
done
