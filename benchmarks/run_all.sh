#!/usr/bin/env bash
# Regenerate every committed benchmark result (benchmarks/results/*.json) on the current code,
# then the README tables quoted from them. One command per result, the settings the committed
# figures use; tests/test_benchmark_results.py names the stale ones.
#
#   benchmarks/run_all.sh                 # everything (about an hour on 2 idle cores)
#   benchmarks/run_all.sh sim_step dit    # only these
#   QUICK=1 benchmarks/run_all.sh         # tiny settings into $OUT (default /tmp/hoiforge-bench-quick):
#                                         # checks every benchmark runs; commits nothing
#
# dit reads generate_demos episodes (100 per task) of box_lift and push_button under
# $DIT_ARTIFACTS (default: the repo's artifacts/, quick: $OUT/artifacts); missing ones are
# generated first with the stages (about 15 min per task at the default profile).
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PY:-python}
export MUJOCO_GL=${MUJOCO_GL:-egl} HF_HUB_OFFLINE=1 TOKENIZERS_PARALLELISM=false
DIT_TASKS=(box_lift push_button)
if [[ -n "${QUICK:-}" ]]; then
  OUT=${OUT:-/tmp/hoiforge-bench-quick}
  mkdir -p "$OUT"
  DIT_ARTIFACTS=${DIT_ARTIFACTS:-$OUT/artifacts}
fi
DIT_ARTIFACTS=${DIT_ARTIFACTS:-artifacts}

out() {  # --out for a quick run (never over the committed results)
  [[ -n "${QUICK:-}" ]] && echo "--out $OUT/$1.json"
  return 0
}

dit_episodes() {
  local profile=default
  [[ -n "${QUICK:-}" ]] && profile=smoke
  for task in "${DIT_TASKS[@]}"; do
    if ! ls "$DIT_ARTIFACTS/$task/generate_demos/episodes/"*.mcap >/dev/null 2>&1; then
      for stage in source_demo annotate_skills generate_demos; do
        $PY -m stages.$stage task=$task profile=$profile artifacts_root="$DIT_ARTIFACTS"
      done
    fi
  done
}

run() {
  local name=$1
  local t0=$SECONDS
  echo "== $name"
  case $name in
    # ~1 min: 30 paired blocks of 3 simulated s (env API vs raw mj_step)
    sim_step) $PY benchmarks/sim_step.py ${QUICK:+--blocks 6 --seconds 0.5} $(out sim_step) ;;
    # ~2 min: 20000 configurations per task, MuJoCo's verdicts as ground truth
    collision) $PY benchmarks/collision.py ${QUICK:+--configs 2000} $(out collision) ;;
    # ~5 min: 9 scripts x 20 seeds, each episode paired with its raw replay
    locomotion) $PY benchmarks/locomotion.py ${QUICK:+--seeds 1 --scripts walk_0.25,carry_box} $(out locomotion) ;;
    # ~2 min: 18 reachable palm targets in physics
    reach) $PY benchmarks/reach.py ${QUICK:+--per-band 1} $(out reach) ;;
    # ~3 min: every task's scripted demo and its annotation
    source_demos) $PY benchmarks/source_demos.py ${QUICK:+--tasks box_lift} $(out source_demos) ;;
    # ~25 min: 20 generation trials per task (9 tasks), each paired with its bare replay
    generate)
      if [[ -n "${QUICK:-}" ]]; then
        $PY benchmarks/generate.py --tasks box_lift --trials 2 --profile smoke $(out generate)
      else
        $PY benchmarks/generate.py --trials 20
      fi ;;
    # ~15 min (plus episodes): key-action vs dense DiT, 2000 training steps each; then ~16 min:
    # the default profile's train_dit stage on box_lift (3000 steps) as default_run, same file
    dit)
      dit_episodes
      if [[ -n "${QUICK:-}" ]]; then
        $PY benchmarks/dit.py --profile smoke --steps 20 --tasks box_lift --artifacts-root "$DIT_ARTIFACTS" $(out dit)
        $PY benchmarks/dit.py --default-run --profile smoke --artifacts-root "$DIT_ARTIFACTS" $(out dit)
      else
        $PY benchmarks/dit.py --tasks "${DIT_TASKS[@]}" --artifacts-root "$DIT_ARTIFACTS"
        $PY benchmarks/dit.py --default-run --artifacts-root "$DIT_ARTIFACTS"
      fi ;;
    # ~10 min on one idle core: tracker env vs raw physics, distillation + 6 DAgger rounds + 40
    # PPO iterations on 30 box_lift demos, tracking of held-out demos, tracker vs whole-body
    # controller; reads $TRACKER_ARTIFACTS/box_lift/generate_demos/episodes (default: $DIT_ARTIFACTS)
    tracker)
      dit_episodes
      if [[ -n "${QUICK:-}" ]]; then
        $PY benchmarks/tracker.py --clips 3 --iterations 2 --epochs 1 --eval-clips 1 --dagger-rounds 1 \
          --artifacts-root "${TRACKER_ARTIFACTS:-$DIT_ARTIFACTS}" $(out tracker)
      else
        $PY benchmarks/tracker.py --artifacts-root "${TRACKER_ARTIFACTS:-$DIT_ARTIFACTS}"
      fi ;;
    *)  # no entry here: the command its committed result records, else the script's defaults
      if [[ ! -f benchmarks/$name.py ]]; then echo "unknown benchmark '$name'" >&2; exit 2; fi
      local recorded
      recorded=$($PY -c "import json, sys; print(json.load(open(sys.argv[1]))['provenance']['command'])" \
        "benchmarks/results/$name.json" 2>/dev/null || true)
      recorded=${recorded:-python benchmarks/$name.py}
      echo "(no entry for $name in run_all.sh: running \`$recorded\`)"
      # into the committed result (a recorded --out may point elsewhere; the last one wins)
      local dest="--out benchmarks/results/$name.json"
      [[ -n "${QUICK:-}" ]] && dest=$(out "$name")
      eval "$PY ${recorded#python } $dest" ;;
  esac
  echo "== $name: $((SECONDS - t0)) s"
}

ALL=(sim_step collision locomotion reach source_demos generate dit tracker)
for f in benchmarks/results/*.json; do  # results of benchmarks added since (see the fallback above)
  stem=$(basename "$f" .json)
  [[ " ${ALL[*]} " == *" $stem "* ]] || ALL+=("$stem")
done
if [[ $# -eq 0 ]]; then set -- "${ALL[@]}"; fi
for name in "$@"; do
  run "$name"
done
if [[ -z "${QUICK:-}" ]]; then
  $PY benchmarks/tables.py  # the README tables quoted from the new results
fi
