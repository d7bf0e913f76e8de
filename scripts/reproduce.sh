#!/usr/bin/env bash
# Regenerate every number and figure of docs/results.md (about an hour on a quiet 2-core machine).
#   bash scripts/reproduce.sh [RUNS_DIR]
set -euo pipefail
runs=${1:-runs}
mkdir -p "$runs"

# the paper's budget: population 200, 600 + 300 generations, seed 1, both experiments side by side
old=(--set sim.joint_damping=0.002)  # the runs of docs/results.md's tables: the first damping default
bipedevo run --preset paper-nn --seed 1 --out "$runs/paper-nn-seed1" --workers 1 --quiet "${old[@]}" &
bipedevo run --preset paper-oscillator --seed 1 --out "$runs/paper-oscillator-seed1" --workers 1 --quiet "${old[@]}" &
wait

# a reduced budget for more seeds: population 100, 200 + 100 generations
reduced=(--set phase1.population=100 --set phase1.generations=200 --set phase2.population=100
         --set phase2.generations=100 --workers 1 --quiet "${old[@]}")
for seed in 1 2 3 4 5; do
  bipedevo run --preset paper-nn --seed "$seed" --out "$runs/reduced-paper-nn-seed$seed" "${reduced[@]}" &
  bipedevo run --preset paper-oscillator --seed "$seed" --out "$runs/reduced-paper-oscillator-seed$seed" \
      "${reduced[@]}" &
  wait
done

# with the current defaults (joint damping 0.02): the quick preset's five seeds, and both experiments
# at the paper's budget
# (one sweep: each seed bit-identical to `bipedevo run --preset quick --seed S`)
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick" --quiet
for seed in 0 1 2 3 4; do ln -sfn "quick/seed-$seed" "$runs/quick-seed$seed"; done
bipedevo run --preset paper-nn --seed 1 --out "$runs/current-paper-nn-seed1" --quiet
bipedevo run --preset paper-oscillator --seed 1 --out "$runs/current-paper-oscillator-seed1" --quiet

# model B: the oscillator mechanisms, phase 1 of quick-oscillator on seeds 0-4 ("What we tried to
# make model B walk"; the variants of that table, one sweep each)
osc=controller.oscillator
all5=(--set "$osc.drive=\"servo\"" --set "$osc.thigh_angle=\"absolute\"" --set "$osc.posture=true"
      --set "$osc.phase_reset=true" --set "$osc.placement=true")
p1=(--preset quick-oscillator --seeds 0-4 --set phase2.generations=0 --quiet)
bipedevo sweep "${p1[@]}" --out "$runs/modelb-first"
bipedevo sweep "${p1[@]}" --out "$runs/modelb-posture" --set "$osc.posture=true"
bipedevo sweep "${p1[@]}" --out "$runs/modelb-all5" "${all5[@]}"
bipedevo sweep "${p1[@]}" --out "$runs/modelb-all5-calm" "${all5[@]}" --set genome.pitch_range=0.1 \
    --set genome.pitch_rate_range=0.5 --set genome.joint_rate_range=0.5
bipedevo sweep "${p1[@]}" --out "$runs/modelb-all5-fb1" "${all5[@]}" --set "$osc.feedback_range=[-1.0,1.0]"
bipedevo sweep "${p1[@]}" --out "$runs/modelb-all5-pop200" "${all5[@]}" --set phase1.population=200
bipedevo sweep "${p1[@]}" --out "$runs/modelb-all5-servo-ranges" "${all5[@]}" \
    --set "$osc.amplitude_range=[0.0,0.6]" --set "$osc.servo_kp_range=[1.0,6.0]"
bipedevo sweep "${p1[@]}" --out "$runs/modelb-all5-mut005" "${all5[@]}" --set phase1.mutation_rate=0.005

for dir in "$runs"/paper-*-seed1 "$runs"/reduced-* "$runs"/quick-seed* "$runs"/current-*; do
  bipedevo summary "$dir" --json > "$dir.summary.json"
done
for sweep in "$runs"/modelb-*; do bipedevo summary "$sweep"; done
bipedevo report "$runs/paper-nn-seed1"
bipedevo report "$runs/paper-oscillator-seed1"
bipedevo report "$runs/current-paper-nn-seed1"
bipedevo report "$runs/quick-seed0"  # docs/results/quick-*.png
python scripts/results_table.py "$runs"
