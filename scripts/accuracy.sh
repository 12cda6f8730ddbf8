#!/bin/bash
# The accuracy table of docs/benchmarks.md: the paper's Tables 1-2 on the generated benchmark with
# perturbed-gt kinematics, every mode, averaged over perturbation seeds.
#   scripts/accuracy.sh [WORKDIR] [SEEDS...]     (defaults: /tmp/hoi-accuracy, seeds 1 2 3)
# Generates movebox, rotatebottle and handletoy once (seed 1, sr300 noise), runs the four modes for
# every seed and prints one markdown row per sequence and mode: mean and per-seed values; then the
# physical accuracy (object pose error, residuals, penetration, slide of loaded contacts; `hoi eval`)
# averaged the same way, with the ground truth's own penetration and slide. Each run's evaluation is
# kept beside it (WORKDIR/SEQ_MODE_SEED.eval.json).
# HOI_RUN_ARGS adds arguments to every `hoi run`, e.g. HOI_RUN_ARGS='--set perturb.joints_seen_by_spheres=false'.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
hoi="${HOI:-$here/build/bin/hoi}"
work="${1:-/tmp/hoi-accuracy}"
shift || true
seeds=("$@")
read -r -a run_args <<< "${HOI_RUN_ARGS:-}"
[ ${#seeds[@]} -eq 0 ] && seeds=(1 2 3)
mkdir -p "$work"
echo "| sequence | mode | px error | tip error mm | PCK AUC | implausible | px per seed |"
echo "| --- | --- | --- | --- | --- | --- | --- |"
for seq in movebox rotatebottle handletoy; do
  [ -f "$work/$seq/sequence.json" ] || "$hoi" synth --scenario "$seq" --out "$work/$seq" > /dev/null
  for mode in bl cso cso+fri full; do
    px=(); mm=(); auc=(); imp=()
    for seed in "${seeds[@]}"; do
      out="$work/${seq}_${mode}_${seed}.json"
      evaluation="$work/${seq}_${mode}_${seed}.eval.json"
      "$hoi" run "$work/$seq" --kinematics perturbed-gt --mode "$mode" --set perturb.seed="$seed" "${run_args[@]}" --out "$out" > /dev/null
      "$hoi" eval --sequence "$work/$seq" --results "$out" --json "$evaluation" > /dev/null
      read -r p m a i < <(python3 -c "
import json; m = json.load(open('$evaluation'))['modes']['$mode']
print(m['mean_px_error'], m['mean_tip_error_mm'], m['pck_auc'], m['implausible_ratio'])")
      px+=("$p"); mm+=("$m"); auc+=("$a"); imp+=("$i")
    done
    python3 -c "
import statistics as s
px=[$(IFS=,; echo "${px[*]}")]; mm=[$(IFS=,; echo "${mm[*]}")]; auc=[$(IFS=,; echo "${auc[*]}")]; imp=[$(IFS=,; echo "${imp[*]}")]
print(f'| $seq | $mode | {s.mean(px):.2f} | {s.mean(mm):.2f} | {s.mean(auc):.3f} | {100*s.mean(imp):.1f} % | ' + ' / '.join(f'{v:.2f}' for v in px) + ' |')"
  done
done
echo
python3 - "$work" "${seeds[@]}" <<'PY'
import json, statistics as s, sys
work, seeds = sys.argv[1], sys.argv[2:]
print('| sequence | mode | object mm | object deg | residual N | residual N m | penetration mm (max) | loaded slide mm |')
print('| --- | --- | --- | --- | --- | --- | --- | --- |')
for seq in ['movebox', 'rotatebottle', 'handletoy']:
    runs = {mode: [json.load(open(f'{work}/{seq}_{mode}_{seed}.eval.json')) for seed in seeds]
            for mode in ['bl', 'cso', 'cso+fri', 'full']}
    for mode, evaluations in runs.items():
        m = [e['modes'][mode] for e in evaluations]
        mean = lambda key, digits: 'n/a' if m[0][key] is None else f'{s.mean(x[key] for x in m):.{digits}f}'
        largest = max(x['max_penetration_mm'] or 0.0 for x in m)
        print(f"| {seq} | {mode} | {mean('object_translation_error_mm', 2)} | {mean('object_rotation_error_deg', 2)} | "
              f"{mean('median_residual_force_n', 3)} | {mean('median_residual_torque_nm', 4)} | "
              f"{mean('mean_penetration_mm', 2)} ({largest:.1f}) | {mean('mean_loaded_slide_mm', 2)} |")
    g = runs['bl'][0]['ground_truth']
    penetration = 'n/a' if g['mean_penetration_mm'] is None else f"{g['mean_penetration_mm']:.2f} ({g['max_penetration_mm']:.1f})"
    slide = 'n/a' if g['mean_loaded_slide_mm'] is None else f"{g['mean_loaded_slide_mm']:.2f}"
    print(f'| {seq} | ground truth | | | | | {penetration} | {slide} |')
PY
