#!/usr/bin/env bash
# Regenerate every number and figure of studies/LOG.md (several hours on a quiet 2-core machine).
#   bash studies/reproduce.sh [RUNS_DIR]
# Its robustness sweeps set version 3's [robustness] keys, which config version 4 made a named plan
# (docs/robustness.md): run it from a checkout of 6ca9f8b (`git checkout 6ca9f8b && pip install -e .`),
# where every flag below is a key. The headline runs of docs/results.md have their commands there.
set -euo pipefail
runs=${1:-runs}
mkdir -p "$runs"

# Runs made before a default changed name the old value: the NumPy loop (before the presets took
# the compiled one), the first oscillator (before the oscillator presets took the five model-B
# mechanisms and the planted start), the first joint damping.
# Every run before the presets took the hard floor names MuJoCo's soft one (soft); the runs made
# before the compiled loop came before it too.
soft=(--set sim.contact_timeconst=0.02 --set sim.touch_margin=0)
numpy=(--set 'sim.loop="python"' "${soft[@]}")
osc=controller.oscillator
first=(--set "$osc.drive=\"torque\"" --set "$osc.thigh_angle=\"relative\"" --set "$osc.posture=false"
       --set "$osc.phase_reset=false" --set "$osc.placement=false" --set sim.planted_start=false "${numpy[@]}")

# the paper's budget: population 200, 600 + 300 generations, seed 1, both experiments side by side
old=(--set sim.joint_damping=0.002 "${numpy[@]}")  # the first damping default
bipedevo run --preset paper-nn --seed 1 --out "$runs/paper-nn-seed1" --workers 1 --quiet "${old[@]}" &
bipedevo run --preset paper-oscillator --seed 1 --out "$runs/paper-oscillator-seed1" --workers 1 --quiet \
    "${old[@]}" "${first[@]}" &
wait

# a reduced budget for more seeds: population 100, 200 + 100 generations
reduced=(--set phase1.population=100 --set phase1.generations=200 --set phase2.population=100
         --set phase2.generations=100 --workers 1 --quiet "${old[@]}")
for seed in 1 2 3 4 5; do
  bipedevo run --preset paper-nn --seed "$seed" --out "$runs/reduced-paper-nn-seed$seed" "${reduced[@]}" &
  bipedevo run --preset paper-oscillator --seed "$seed" --out "$runs/reduced-paper-oscillator-seed$seed" \
      "${reduced[@]}" "${first[@]}" &
  wait
done

# with the current defaults (joint damping 0.02, the compiled loop): the quick presets' five seeds
# (one run at a time, for their wall times), and both experiments at the paper's budget
for seed in 0 1 2 3 4; do
  bipedevo run --preset quick --seed "$seed" --out "$runs/quick-seed$seed" --quiet "${soft[@]}"
done
bipedevo sweep --preset quick-oscillator --seeds 0-4 --out "$runs/quick-oscillator" --quiet "${soft[@]}"
bipedevo run --preset paper-nn --seed 1 --out "$runs/paper-nn-seed1-compiled" --quiet "${soft[@]}"
for seed in 0 1 2 3 4; do
  bipedevo run --preset paper-oscillator --seed "$seed" --out "$runs/paper-oscillator-seed$seed-compiled" \
      --quiet "${soft[@]}"
done
# the same with the NumPy loop (the "before" of the compiled loop's wall time), and the first
# oscillator at the current damping
bipedevo run --preset paper-nn --seed 1 --out "$runs/current-paper-nn-seed1" --quiet "${numpy[@]}"
bipedevo run --preset paper-oscillator --seed 1 --out "$runs/current-paper-oscillator-seed1" --quiet "${first[@]}"

# model B: the oscillator mechanisms, phase 1 of quick-oscillator on seeds 0-4 ("What made model B
# walk"; the variants of that table, one sweep each, from the first oscillator)
all5=(--set "$osc.drive=\"servo\"" --set "$osc.thigh_angle=\"absolute\"" --set "$osc.posture=true"
      --set "$osc.phase_reset=true" --set "$osc.placement=true")
p1=(--preset quick-oscillator --seeds 0-4 --set phase2.generations=0 --quiet "${first[@]}")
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
bipedevo sweep "${p1[@]}" --out "$runs/modelb-all5-bits5" "${all5[@]}" --set "$osc.param_bits=5"
bipedevo sweep "${p1[@]}" --out "$runs/modelb-all5-planted" "${all5[@]}" --set sim.planted_start=true
bipedevo sweep "${p1[@]/0-4/5-9}" --out "$runs/modelb-all5-planted-5to9" "${all5[@]}" --set sim.planted_start=true
for range in "-1.0,1.0" "-0.2,0.2"; do
  bipedevo sweep "${p1[@]/0-4/0-9}" --out "$runs/modelb-all5-planted-speed$range" "${all5[@]}" \
      --set sim.planted_start=true --set "genome.forward_speed_range=[$range]" --set 'sim.loop="compiled"'
done

for dir in "$runs"/paper-*-seed[0-9] "$runs"/paper-*-compiled "$runs"/reduced-* "$runs"/quick-seed* "$runs"/current-*; do
  bipedevo summary "$dir" --json > "$dir.summary.json"
done
for sweep in "$runs"/modelb-*; do bipedevo summary "$sweep"; done
bipedevo report "$runs/paper-nn-seed1"
bipedevo report "$runs/paper-oscillator-seed1"
bipedevo report "$runs/current-paper-nn-seed1"
# the shipped walker and docs/results/quick-*.png: quick seed 0 as run with the NumPy loop
bipedevo run --preset quick --seed 0 --out "$runs/quick-seed0-numpy" --quiet "${numpy[@]}"
bipedevo report "$runs/quick-seed0-numpy"
bipedevo report "$runs/paper-nn-seed1-compiled"          # docs/results/current-nn-*
bipedevo report "$runs/paper-oscillator-seed1-compiled"  # docs/results/paper-oscillator-*
bipedevo report "$runs/quick-oscillator/seed-0"          # docs/results/quick-oscillator-*
for dir in "$runs"/quick-seed[0-4] "$runs"/quick-oscillator/seed-[0-4] "$runs"/paper-*-compiled; do
  bipedevo gait "$dir"; bipedevo robustness "$dir"     # "The two gaits side by side", "Robustness"
done
python studies/tools/results_table.py "$runs"

# the hard floor (the presets since the robustness issue): the quick presets' five seeds, the quick
# preset under perturbation at the same budget, and the robustness suite on every preferred robot
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-hard" --quiet
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-hard-robust" --quiet \
    --set robustness.episodes=2 --set robustness.finest_timestep_divisor=2
# three perturbed episodes at every timestep divisor with a floor step: the worst of each objective
# (stopped at phase-1 generation 73, none walking), then the mean distance with phase 2's worst
robust3=(--set robustness.episodes=3 --set 'robustness.timesteps="cycled"' --set robustness.floor_step=0.005)
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-worst" --quiet "${robust3[@]}" \
    --set 'robustness.combine="worst"'
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-k3" --quiet "${robust3[@]}" \
    --set 'robustness.combine="worst-in-phase-2"'
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-push" --quiet "${robust3[@]}" \
    --set 'robustness.combine="worst-in-phase-2"' --set 'robustness.pushes="alternating"'
# the same with the network's balance inputs (docs/controllers.md; studies/LOG.md, "Balance inputs")
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-balance" --quiet "${robust3[@]}" \
    --set 'robustness.combine="worst-in-phase-2"' --set 'robustness.pushes="alternating"' \
    --set 'controller.network.inputs="paper+balance"'
# six perturbed episodes, and the preferred robot chosen again by validation for these sweeps
# (studies/LOG.md, "Choosing the preferred robot"; about 3 hours here for the K = 6 sweep)
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-k6" --quiet \
    --set robustness.episodes=6 --set 'robustness.timesteps="cycled"' --set robustness.floor_step=0.005 \
    --set 'robustness.combine="worst-in-phase-2"' --set 'robustness.pushes="alternating"'
# one perturbation per episode, as in the suite, the preferred robot chosen by validation
# (studies/LOG.md, "One perturbation per episode"; `timesteps` is the K = 6 sweep's, unused by "one")
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-one" --quiet \
    --set robustness.episodes=9 --set 'robustness.factors="one"' --set robustness.floor_step=0.005 \
    --set 'robustness.timesteps="cycled"' --set 'robustness.combine="worst-in-phase-2"' \
    --set 'robustness.pushes="alternating"' --set 'robustness.preferred="validated"'
# each perturbation at the end of its range, 18 episodes (each kind twice), in phase 2 only
# (studies/LOG.md, "At the ends of the ranges, in phase 2")
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-bounds" --quiet \
    --set robustness.episodes=18 --set 'robustness.factors="one"' --set 'robustness.magnitudes="bounds"' \
    --set robustness.phase1=false --set 'robustness.combine="worst-in-phase-2"' \
    --set robustness.floor_step=0.005 --set 'robustness.preferred="validated"'
# the suite over the one-factor fronts, and when a push stops their walkers
# (studies/LOG.md, "One perturbation per episode" and "When a push stops a walker")
python studies/tools/front_robustness.py "$runs"/quick-robust-one/seed-{0,1,2,3,4}
python studies/tools/perturbation_scan.py "$runs"/quick-robust-one/seed-{0,1,2,3,4}
# the bounds alone: nine one-factor episodes at the ends of their ranges, in both phases
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-bounds-k9" --quiet \
    --set robustness.episodes=9 --set 'robustness.factors="one"' --set 'robustness.magnitudes="bounds"' \
    --set 'robustness.combine="worst-in-phase-2"' --set robustness.floor_step=0.005 \
    --set 'robustness.preferred="validated"'
python studies/tools/front_robustness.py "$runs"/quick-robust-bounds-k9/seed-{0,1,2,3,4}
python studies/tools/perturbation_scan.py --floor-step "$runs"/quick-robust-bounds-k9/seed-{0,1,2,3,4} \
    "$runs"/quick-robust-one/seed-{0,1,2,3,4}
# the same, with each kind twice (18 episodes) in phase 2: phase 1 is the sweep above's, bit for bit
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-bounds-p2k18" --quiet \
    --set robustness.episodes=9 --set robustness.phase2_episodes=18 --set 'robustness.factors="one"' \
    --set 'robustness.magnitudes="bounds"' --set 'robustness.combine="worst-in-phase-2"' \
    --set robustness.floor_step=0.005 --set 'robustness.preferred="validated"'
# nine one-factor episodes at the bounds in phase 2 only, fixed and drawn again each generation
# (studies/LOG.md, "A new draw each generation")
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-bounds-k9-p2" --quiet \
    --set robustness.episodes=9 --set 'robustness.factors="one"' --set 'robustness.magnitudes="bounds"' \
    --set robustness.phase1=false --set 'robustness.combine="worst-in-phase-2"' \
    --set robustness.floor_step=0.005 --set 'robustness.preferred="validated"'
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-redraw-p2" --quiet \
    --set robustness.episodes=9 --set 'robustness.factors="one"' --set 'robustness.magnitudes="bounds"' \
    --set robustness.phase1=false --set 'robustness.combine="worst-in-phase-2"' \
    --set robustness.floor_step=0.005 --set 'robustness.preferred="validated"' \
    --set 'robustness.redraw="generation"'
# the same fixed episodes, a fall costing phase 2's objectives the time it was down
# (studies/LOG.md, "When a fall costs its time")
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-falls-p2" --quiet \
    --set robustness.episodes=9 --set 'robustness.factors="one"' --set 'robustness.magnitudes="bounds"' \
    --set robustness.phase1=false --set 'robustness.combine="worst-in-phase-2"' \
    --set robustness.floor_step=0.005 --set 'robustness.preferred="validated"' \
    --set 'robustness.falls="scaled"'
# the same, phase 2's nine episodes on the pushes and the floor step only, three each
# (studies/LOG.md, "Pushes and steps only")
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-pushes-p2" --quiet \
    --set robustness.episodes=9 --set 'robustness.factors="one"' --set 'robustness.magnitudes="bounds"' \
    --set robustness.phase1=false --set 'robustness.combine="worst-in-phase-2"' \
    --set robustness.floor_step=0.005 --set 'robustness.preferred="validated"' \
    --set 'robustness.falls="scaled"' --set robustness.mass=0 --set robustness.upper_body_mass=0 \
    --set robustness.friction=0 --set robustness.torque_limit=0 --set robustness.noise=0 \
    --set robustness.delay=0 --set robustness.finest_timestep_divisor=1
# the same as the falls sweep, the timestep's and the torque limit's episodes given to a
# second push each way (studies/LOG.md, "Two pushes each way")
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-twopush-p2" --quiet \
    --set robustness.episodes=9 --set 'robustness.factors="one"' --set 'robustness.magnitudes="bounds"' \
    --set robustness.phase1=false --set 'robustness.combine="worst-in-phase-2"' \
    --set robustness.floor_step=0.005 --set 'robustness.preferred="validated"' \
    --set 'robustness.falls="scaled"' --set robustness.torque_limit=0 --set robustness.finest_timestep_divisor=1
# the same as the falls sweep, each push a train of three over the push window
# (studies/LOG.md, "A train of three pushes")
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-train3-p2" --quiet \
    --set robustness.episodes=9 --set 'robustness.factors="one"' --set 'robustness.magnitudes="bounds"' \
    --set robustness.phase1=false --set 'robustness.combine="worst-in-phase-2"' \
    --set robustness.floor_step=0.005 --set 'robustness.preferred="validated"' \
    --set 'robustness.falls="scaled"' --set robustness.push_count=3
# the same as the falls sweep, an 8 mm floor step in evolution (the suite's is 5 mm)
# (studies/LOG.md, "An 8 mm step in evolution")
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-step8-p2" --quiet \
    --set robustness.episodes=9 --set 'robustness.factors="one"' --set 'robustness.magnitudes="bounds"' \
    --set robustness.phase1=false --set 'robustness.combine="worst-in-phase-2"' \
    --set robustness.floor_step=0.008 --set 'robustness.preferred="validated"' \
    --set 'robustness.falls="scaled"'
# the network's foot placement path: first added afterwards to the falls sweep's robots (a probe
# on the suite's pushes), then evolved (studies/LOG.md, "Foot placement in the network")
python studies/tools/placement_probe.py "$runs"/quick-robust-falls-p2/seed-{0,1,2,3,4} --json \
    > "$runs/quick-robust-falls-p2.placement-probe.json"
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-falls-placement-p2" --quiet \
    --set robustness.episodes=9 --set 'robustness.factors="one"' --set 'robustness.magnitudes="bounds"' \
    --set robustness.phase1=false --set 'robustness.combine="worst-in-phase-2"' \
    --set robustness.floor_step=0.005 --set 'robustness.preferred="validated"' \
    --set 'robustness.falls="scaled"' --set controller.network.placement=true
python studies/tools/perturbation_scan.py "$runs"/quick-robust-falls-placement-p2/seed-{0,1,2,3,4} --floor-step
# the same as the falls sweep, a 0.07 N·s full push in evolution (the suite's stays 0.05)
# (studies/LOG.md, "A 0.07 N·s push in evolution")
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-push7-p2" --quiet \
    --set robustness.episodes=9 --set 'robustness.factors="one"' --set 'robustness.magnitudes="bounds"' \
    --set robustness.phase1=false --set 'robustness.combine="worst-in-phase-2"' \
    --set robustness.floor_step=0.005 --set 'robustness.preferred="validated"' \
    --set 'robustness.falls="scaled"' --set robustness.push=0.07
python studies/tools/perturbation_scan.py "$runs"/quick-robust-push7-p2/seed-{0,1,2,3,4} --floor-step
python studies/tools/front_push_grid.py "$runs"/quick-robust-push7-p2/seed-{0,1,2,3,4} --push 0.05
# the same fronts chosen over a grid besides the validation episodes: the run's 0.07 N·s push,
# then 0.05 N·s (studies/LOG.md, "A choice over a grid")
for push in 0 0.05; do
  python studies/tools/validated_preferred.py "$runs"/quick-robust-push7-p2/seed-{0,1,2,3,4} \
      --criterion kept --pushes 20 --steps 8 --push "$push"
done
python studies/tools/validated_preferred.py "$runs"/quick-robust-falls-p2/seed-{2,3} --criterion kept --pushes 20 --steps 8
# feet that drag: the 0.07 N·s sweep's fronts and phase 1 (studies/LOG.md, "Feet that drag"), then
# phase 1 selecting on a two-rise staircase too, fixed (the whole run) and drawn anew each generation
python studies/tools/foot_drag.py "$runs"/quick-robust-push7-p2/seed-{0,1,2,3,4}
python studies/tools/foot_drag.py "$runs"/quick-robust-push7-p2/seed-0 --robot 2:30:13
python studies/tools/foot_drag.py "$runs"/quick-robust-push7-p2/seed-2 --robot 2:28:97
# a staircase sweep's five seeds: the front's foot drag, the front under the suite, and the
# preferred robot's suite beside each run directory
assess_front() {
  python studies/tools/foot_drag.py "$1"/seed-{0,1,2,3,4}
  python studies/tools/front_robustness.py "$1"/seed-{0,1,2,3,4}
  for seed in 0 1 2 3 4; do
    bipedevo robustness "$1/seed-$seed" --json > "$1/seed-$seed.robustness.json"
  done
}
# the choice over a grid of full pushes and floor-step places (studies/LOG.md, "A choice over a grid")
# as KEY=VALUE (what studies/tools/phase2_again.py takes), and as a sweep's --set pairs
grid_choice_keys=('robustness.preferred="validated"' 'robustness.validation_criterion="kept"'
    robustness.validation_pushes=20 robustness.validation_steps=8 robustness.validation_push=0.05)
grid_choice=()
for key in "${grid_choice_keys[@]}"; do grid_choice+=(--set "$key"); done
stairs=(--set robustness.episodes=9 --set 'robustness.factors="one"' --set 'robustness.magnitudes="bounds"'
    --set robustness.phase1=false --set 'robustness.combine="worst-in-phase-2"'
    --set robustness.floor_step=0.005 --set 'robustness.falls="scaled"' --set robustness.push=0.07
    --set robustness.phase1_floor_steps=1 --set robustness.floor_rises=2 "${grid_choice[@]}")
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-stairs-p1" --quiet "${stairs[@]}"
assess_front "$runs/quick-robust-stairs-p1"
# phase 1 only (one phase-2 generation), its staircase drawn anew each generation
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-stairs-redraw-phase1only" --quiet \
    --set robustness.episodes=9 --set 'robustness.factors="one"' --set 'robustness.magnitudes="bounds"' \
    --set robustness.phase1=false --set 'robustness.combine="worst-in-phase-2"' \
    --set robustness.floor_step=0.005 --set 'robustness.preferred="validated"' \
    --set 'robustness.falls="scaled"' --set robustness.push=0.07 \
    --set robustness.phase1_floor_steps=1 --set robustness.floor_rises=2 --set 'robustness.redraw="phase1"' \
    --set phase2.generations=1
for sweep in quick-robust-push7-p2 quick-robust-stairs-p1 quick-robust-stairs-redraw-phase1only; do
  python studies/tools/foot_drag.py "$runs/$sweep"/seed-{0,1,2,3,4} --phase1 8
done
# the staircase drawn anew each phase-1 generation, the whole run (computed as its phase 2 from the
# probe above: python studies/tools/phase2_again.py PROBE/seed-S OUT/seed-S phase2.generations=40
# <the four validation keys> --from-checkpoint, the same config and run id)
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-stairs-redraw-p1" --quiet "${stairs[@]}" \
    --set 'robustness.redraw="phase1"'
assess_front "$runs/quick-robust-stairs-redraw-p1"
# the same with phase 2 ranking the robots short of 0.5 m behind the rest (computed as above, from the
# probe's checkpoint with phase2.min_distance=0.5 besides)
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-stairs-redraw-keep-p1" --quiet "${stairs[@]}" \
    --set 'robustness.redraw="phase1"' --set phase2.min_distance=0.5
assess_front "$runs/quick-robust-stairs-redraw-keep-p1"
# the same with the 0.5 m asked of every one of phase 2's episodes: its distance the worst episode's
# (phase2_combine; computed as above, with 'robustness.phase2_combine="worst"' besides)
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-stairs-redraw-worst-p1" --quiet "${stairs[@]}" \
    --set 'robustness.redraw="phase1"' --set phase2.min_distance=0.5 --set 'robustness.phase2_combine="worst"'
assess_front "$runs/quick-robust-stairs-redraw-worst-p1"
# the mean floor with phase 2's episodes drawn anew each generation too (redraw = "generation": phase 1
# the same as with "phase1"; computed as above, with 'robustness.redraw="generation"' besides)
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-stairs-redraw-keep-gen-p1" --quiet "${stairs[@]}" \
    --set 'robustness.redraw="generation"' --set phase2.min_distance=0.5
assess_front "$runs/quick-robust-stairs-redraw-keep-gen-p1"
# phase 1 on the worst of its nominal episode and the drawn staircase (phase 2 the mean floor's):
# a probe of phase 1, stopped at its end (studies/LOG.md, "Phase 1 on the worst distance")
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-stairs-redraw-p1worst-phase1only" --quiet \
    "${stairs[@]}" --set 'robustness.redraw="phase1"' --set 'robustness.combine="worst"' \
    --set 'robustness.phase2_combine="worst-in-phase-2"' --set phase2.generations=0
python studies/tools/foot_drag.py "$runs"/quick-robust-stairs-redraw-p1worst-phase1only/seed-{0,1,2,3,4} --phase1 8
# the mean floor with five hidden neurons, its own phase 1 (computed as above: a phase-1 probe with
# controller.network.hidden=5, then phase 2 from its checkpoint with phase2.min_distance=0.5 besides),
# and the paper's evaluation with the same network beside it (studies/LOG.md, "Five hidden neurons")
h5_keep=(--set 'robustness.redraw="phase1"' --set phase2.min_distance=0.5 --set controller.network.hidden=5)
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-stairs-redraw-h5-keep-p1" --quiet "${stairs[@]}" \
    "${h5_keep[@]}"
assess_front "$runs/quick-robust-stairs-redraw-h5-keep-p1"
python studies/tools/front_push_grid.py "$runs"/quick-robust-stairs-redraw-h5-keep-p1/seed-{0,1,2,3,4} \
    "$runs"/quick-robust-stairs-redraw-keep-p1/seed-{0,1,2,3,4} --push 0.05 --json
# the same with evolution's push times skewed early in the push window (computed as above, phase 2
# from the five-hidden probe's checkpoint with robustness.push_skew=2.0 besides; studies/LOG.md,
# "Pushes in the start-up")
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-stairs-redraw-h5-skew2-p1" --quiet "${stairs[@]}" \
    "${h5_keep[@]}" --set robustness.push_skew=2.0
assess_front "$runs/quick-robust-stairs-redraw-h5-skew2-p1"
python studies/tools/front_push_grid.py "$runs"/quick-robust-stairs-redraw-h5-skew2-p1/seed-{0,1,2,3,4} \
    "$runs"/quick-robust-stairs-redraw-h5-keep-p1/seed-{0,1,2,3,4} --push 0.05 --json
python studies/tools/perturbation_scan.py "$runs"/quick-robust-stairs-redraw-h5-{keep,skew2}-p1/seed-{0,1,2,3,4} \
    --times 0.5 3.0 0.025 --json
# a one-seed probe: phase 2 of the five-hidden sweep with each push a train of four over 0.5-2.0 s
python studies/tools/phase2_again.py "$runs/quick-robust-stairs-redraw-h5-phase1only/seed-3" \
    "$runs/quick-robust-stairs-redraw-h5-startup4-p1/seed-3" phase2.generations=40 "${grid_choice_keys[@]}" \
    phase2.min_distance=0.5 'robustness.push_window=[0.5, 2.0]' robustness.push_count=4 --from-checkpoint
bipedevo robustness "$runs/quick-robust-stairs-redraw-h5-startup4-p1/seed-3" --json \
    > "$runs/quick-robust-stairs-redraw-h5-startup4-p1/seed-3.robustness.json"
python studies/tools/perturbation_scan.py "$runs/quick-robust-stairs-redraw-h5-startup4-p1/seed-3" --times 0.5 3.0 0.025
# the five-hidden sweep with evolution's pushes by the robot's step, a train of two half a step apart, then of three a
# third of a step apart (computed as above, phase 2 from the five-hidden probe's checkpoint with
# 'robustness.push_timing="gait"' and robustness.push_count=2 or 3 besides; studies/LOG.md, "Pushes by the step")
for n in 2 3; do
    bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-stairs-redraw-h5-gait$n-p1" --quiet \
        "${stairs[@]}" "${h5_keep[@]}" --set 'robustness.push_timing="gait"' --set robustness.push_count=$n
    assess_front "$runs/quick-robust-stairs-redraw-h5-gait$n-p1"
    python studies/tools/front_push_grid.py "$runs"/quick-robust-stairs-redraw-h5-gait$n-p1/seed-{0,1,2,3,4} \
        "$runs"/quick-robust-stairs-redraw-h5-keep-p1/seed-{0,1,2,3,4} --push 0.05 --json
    python studies/tools/perturbation_scan.py "$runs"/quick-robust-stairs-redraw-h5-gait$n-p1/seed-{0,1,2,3,4} \
        --times 0.5 3.0 0.025 --json
done
python studies/tools/perturbation_scan.py "$runs"/quick-robust-stairs-redraw-h5-{keep,gait2,gait3}-p1/seed-{0,1,2,3,4} \
    --times 0.5 2.5 0.25 --phases 0.05 --json
# the preferred robot chosen by the weakest kind of perturbation, from the front and from the final
# population (robustness.validation_criterion = "weakest", validation_pool = "population"): four
# choices from one validation of each run, and each chosen walker's full push every 25 ms
# (studies/LOG.md, "The weakest perturbation in the choice")
for sweep in keep gait3; do
    python studies/tools/choice_rules.py "$runs"/quick-robust-stairs-redraw-h5-$sweep-p1/seed-{0,1,2,3,4} --json
    python studies/tools/perturbation_scan.py "$runs"/quick-robust-stairs-redraw-h5-$sweep-p1/seed-{0,1,2,3,4} \
        --times 0.5 2.5 0.025 --json
done
# six full-push episodes more in phase 2 (robustness.push_episodes = 6: 8 of its 16 episodes push;
# computed as above, phase 2 from the five-hidden probe's checkpoint with robustness.push_episodes=6
# besides; studies/LOG.md, "More of phase 2 on the push"), its four choices, and the full push every
# 25 ms for the run's own choice and the weakest kind's from the population (--robot ID)
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-stairs-redraw-h5-push6-p1" --quiet \
    "${stairs[@]}" "${h5_keep[@]}" --set robustness.push_episodes=6
assess_front "$runs/quick-robust-stairs-redraw-h5-push6-p1"
python studies/tools/choice_rules.py "$runs"/quick-robust-stairs-redraw-h5-push6-p1/seed-{0,1,2,3,4} --json
python studies/tools/perturbation_scan.py "$runs"/quick-robust-stairs-redraw-h5-push6-p1/seed-{0,1,2,3,4} \
    --times 0.5 2.5 0.025 --json
# a two-seed probe with twelve (seeds 0 and 1)
bipedevo sweep --preset quick --seeds 0,1 --out "$runs/quick-robust-stairs-redraw-h5-push12-p1" --quiet \
    "${stairs[@]}" "${h5_keep[@]}" --set robustness.push_episodes=12
python studies/tools/choice_rules.py "$runs"/quick-robust-stairs-redraw-h5-push12-p1/seed-{0,1} --json
# the two together: six full-push episodes more, pushes by the step in trains of three
# (robustness.push_episodes = 6, push_timing = "gait", push_count = 3; studies/LOG.md, "More of phase 2
# on the push"), its four choices, and the full push every 25 ms for three of them (--robot ID)
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-stairs-redraw-h5-gait3-push6-p1" --quiet \
    "${stairs[@]}" "${h5_keep[@]}" --set robustness.push_episodes=6 --set 'robustness.push_timing="gait"' \
    --set robustness.push_count=3
assess_front "$runs/quick-robust-stairs-redraw-h5-gait3-push6-p1"
python studies/tools/choice_rules.py "$runs"/quick-robust-stairs-redraw-h5-gait3-push6-p1/seed-{0,1,2,3,4} --json
python studies/tools/perturbation_scan.py "$runs"/quick-robust-stairs-redraw-h5-gait3-push6-p1/seed-{0,1,2,3,4} \
    --times 0.5 2.5 0.025 --json
# six full-push episodes more, phase 2 seeded with phase 1's 100 best distinct robots instead of the
# paper's 20 (phase2.seeds_from_phase1 = 100; studies/LOG.md, "More of phase 2 on the push")
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-stairs-redraw-h5-push6-seeds100-p1" --quiet \
    "${stairs[@]}" "${h5_keep[@]}" --set robustness.push_episodes=6 --set phase2.seeds_from_phase1=100
assess_front "$runs/quick-robust-stairs-redraw-h5-push6-seeds100-p1"
python studies/tools/choice_rules.py "$runs"/quick-robust-stairs-redraw-h5-push6-seeds100-p1/seed-{0,1,2,3,4} --json
python studies/tools/perturbation_scan.py "$runs"/quick-robust-stairs-redraw-h5-push6-seeds100-p1/seed-{0,1,2,3,4} \
    --times 0.5 2.5 0.025 --json
# the seeding alone: phase 2 seeded with phase 1's 100 best, no push episodes more (one factor against
# the five-hidden sweep; studies/LOG.md, "More of phase 2 on the push")
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-stairs-redraw-h5-seeds100-p1" --quiet \
    "${stairs[@]}" "${h5_keep[@]}" --set phase2.seeds_from_phase1=100
assess_front "$runs/quick-robust-stairs-redraw-h5-seeds100-p1"
python studies/tools/choice_rules.py "$runs"/quick-robust-stairs-redraw-h5-seeds100-p1/seed-{0,1,2,3,4} --json
# phase 1 with two full-push episodes beside its staircase (robustness.phase1_push_episodes = 2;
# studies/LOG.md, "Pushes in phase 1"), phase 1 alone (seeds 0 and 1 first, then 2-4 into a sweep of
# their own), then phase 2 from its checkpoint with six full-push episodes more, seeded by phase 1's 100
# best (the keys of the seeded-by-100 sweep above)
bipedevo sweep --preset quick --seeds 0,1 --out "$runs/quick-robust-stairs-redraw-h5-p1push2-phase1only" --quiet \
    "${stairs[@]}" "${h5_keep[@]}" --set robustness.phase1_push_episodes=2 --set phase2.generations=0
bipedevo sweep --preset quick --seeds 2-4 --out "$runs/quick-robust-stairs-redraw-h5-p1push2-phase1only-234" --quiet \
    "${stairs[@]}" "${h5_keep[@]}" --set robustness.phase1_push_episodes=2 --set phase2.generations=0
for seed in 0 1 2 3 4; do
  phase1="$runs/quick-robust-stairs-redraw-h5-p1push2-phase1only"
  if [ "$seed" -ge 2 ]; then phase1="$phase1-234"; fi
  python studies/tools/phase2_again.py "$phase1/seed-$seed" \
      "$runs/quick-robust-stairs-redraw-h5-p1push2-push6-seeds100-p1/seed-$seed" phase2.generations=40 \
      robustness.push_episodes=6 phase2.seeds_from_phase1=100 --from-checkpoint
done
assess_front "$runs/quick-robust-stairs-redraw-h5-p1push2-push6-seeds100-p1"
python studies/tools/choice_rules.py "$runs"/quick-robust-stairs-redraw-h5-p1push2-push6-seeds100-p1/seed-{0,1,2,3,4} --json
# phase 2 from the checkpoints of a phase-1-only sweep $1 into $2: six full-push episodes more, seeded
# by phase 1's 100 best (as above), and any KEY=VALUE after $2 besides; then its suites, the four
# choices and each preferred walker's push scans
seeded_phase2() {
  local from=$1 into=$2
  shift 2
  for seed in 0 1 2 3 4; do
    python studies/tools/phase2_again.py "$from/seed-$seed" "$into/seed-$seed" phase2.generations=40 \
        robustness.push_episodes=6 phase2.seeds_from_phase1=100 "$@" --from-checkpoint
  done
  assess_front "$into"
  python studies/tools/choice_rules.py "$into"/seed-{0,1,2,3,4} --json
  python studies/tools/perturbation_scan.py "$into"/seed-{0,1,2,3,4} --times 0.5 2.5 0.025 --json
}
# the same two push episodes from phase 1's generation 50 on (robustness.phase1_push_from = 50), the
# staircase from generation 0 (studies/LOG.md, "Pushes after phase 1's walkers"), phase 1 alone, then
# phase 2 from its checkpoint as above
# phase 1 alone into $1 (the five-hidden keys, two full-push episodes from its generation 50 on, and
# any --set KEY=VALUE after $1 besides), then the foot drag of its last generation's walkers
phase1_pushed_from50() {
  local into=$1
  shift
  bipedevo sweep --preset quick --seeds 0-4 --out "$into" --quiet "${stairs[@]}" "${h5_keep[@]}" \
      --set robustness.phase1_push_episodes=2 --set robustness.phase1_push_from=50 "$@" \
      --set phase2.generations=0
  python studies/tools/foot_drag.py "$into"/seed-{0,1,2,3,4} --phase1 8
}
from50=quick-robust-stairs-redraw-h5-p1push2from50
phase1_pushed_from50 "$runs/$from50-phase1only"
seeded_phase2 "$runs/$from50-phase1only" "$runs/$from50-push6-seeds100-p1"
# a probe, phase 1 alone: three staircases an episode beside those pushes (seeds 3 and 4)
bipedevo sweep --preset quick --seeds 3,4 --out "$runs/quick-robust-stairs3-redraw-h5-p1push2from50-phase1only" \
    --quiet "${stairs[@]}" "${h5_keep[@]}" --set robustness.phase1_floor_steps=3 \
    --set robustness.phase1_push_episodes=2 --set robustness.phase1_push_from=50 --set phase2.generations=0
python studies/tools/foot_drag.py "$runs"/quick-robust-stairs3-redraw-h5-p1push2from50-phase1only/seed-{3,4} --phase1 8
# three staircases an episode from generation 50 on, when the pushes join (the staircase half of phase 1's
# mean again; robustness.phase1_pushed_floor_steps = 3; studies/LOG.md, "The staircase's share kept beside
# the pushes"), phase 1 alone, then phase 2 from its checkpoint as above
stairs3from50=quick-robust-stairs-redraw-h5-stairs3from50-p1push2from50
phase1_pushed_from50 "$runs/$stairs3from50-phase1only" --set robustness.phase1_pushed_floor_steps=3
seeded_phase2 "$runs/$stairs3from50-phase1only" "$runs/$stairs3from50-push6-seeds100-p1"
# its phase 2 again, the 0.5 m asked of every episode (robustness.phase2_combine = "worst": phase 2's
# distance its worst episode's, against phase2.min_distance; studies/LOG.md, "Every episode's distance
# beside the pushes")
seeded_phase2 "$runs/$stairs3from50-phase1only" "$runs/$stairs3from50-push6-seeds100-worst-p1" \
    'robustness.phase2_combine="worst"'
# and on another stream: the same keys and episodes, phase 2's operators drawn afresh from [seed, 2]
# (studies/LOG.md, "The same configuration on another stream")
seeded_phase2 "$runs/$stairs3from50-phase1only" "$runs/$stairs3from50-push6-seeds100-fresh-p1" --fresh-stream
# the same keys with the network's foot placement path (controller.network.placement = true: two genes
# more, so phase 1 of its own, its pushes from generation 50 selecting the gains; studies/LOG.md,
# "Foot placement beside phase 1's pushes"), phase 1 alone, then phase 2 from its checkpoint as above
placement=quick-robust-stairs-redraw-h5-stairs3from50-p1push2from50-placement
phase1_pushed_from50 "$runs/$placement-phase1only" --set robustness.phase1_pushed_floor_steps=3 \
    --set controller.network.placement=true
seeded_phase2 "$runs/$placement-phase1only" "$runs/$placement-push6-seeds100-p1"
# its fronts chosen again over twice the validation (64 fresh episodes, the grid at 40 times and 16 places)
python studies/tools/validated_preferred.py "$runs/$placement-push6-seeds100-p1"/seed-{0,1,2,3,4} --episodes 64 \
    --criterion kept --pushes 40 --steps 16 --push 0.05 --json
# (its suite in the loop over the default-evaluation sweeps below)
# the same evaluation on the oscillator (model B, quick-oscillator: servo, phase reset, foot placement),
# the network keys (hidden neurons, placement) left out, one sweep whole (studies/LOG.md, "The oscillator
# under the same evaluation"; its default-evaluation side, quick-oscillator-signed, further below)
osc_robust=quick-oscillator-robust-stairs3from50-p1push2from50-push6-seeds100
osc_robust_keys=("${stairs[@]}" --set 'robustness.redraw="phase1"' --set phase2.min_distance=0.5
    --set robustness.phase1_push_episodes=2 --set robustness.phase1_push_from=50
    --set robustness.phase1_pushed_floor_steps=3 --set robustness.push_episodes=6 --set phase2.seeds_from_phase1=100)
bipedevo sweep --preset quick-oscillator --seeds 0-4 --out "$runs/$osc_robust" --quiet "${osc_robust_keys[@]}"
python studies/tools/foot_drag.py "$runs/$osc_robust"/seed-{0,1,2,3,4} --phase1 8
assess_front "$runs/$osc_robust"
python studies/tools/choice_rules.py "$runs/$osc_robust"/seed-{0,1,2,3,4} --json
python studies/tools/perturbation_scan.py "$runs/$osc_robust"/seed-{0,1,2,3,4} --times 0.5 2.5 0.025 --json
# and the push that changes model B's speed as much as 0.05 N·s changes model A's (0.284 m/s: 0.335 N·s on 1.18 kg)
python studies/tools/perturbation_scan.py "$runs/$osc_robust"/seed-{0,1,2,3,4} --impulse 0.335 --impulse=-0.335 --times 0.5 2.5 0.025 --json
# its preferred robots with a touch threshold on the phase reset (the same genes; the default sweep's below)
python studies/tools/touch_threshold.py "$runs/$osc_robust"/seed-{0,1,2,3,4} --json
# a probe: seeds 1 and 4 evolved with that threshold
bipedevo sweep --preset quick-oscillator --seeds 1,4 --out "$runs/$osc_robust-touch005-probe" --quiet \
    "${osc_robust_keys[@]}" --set controller.oscillator.touch_threshold=0.05
python studies/tools/foot_drag.py "$runs/$osc_robust-touch005-probe"/seed-{1,4} --phase1 8
python studies/tools/front_robustness.py "$runs/$osc_robust-touch005-probe"/seed-{1,4}
for seed in 1 4; do
  bipedevo robustness "$runs/$osc_robust-touch005-probe/seed-$seed" --json \
      > "$runs/$osc_robust-touch005-probe/seed-$seed.robustness.json"
done
# the five seeds evolved with that threshold, one sweep whole ("Evolved with the touch threshold"; the
# default evaluation with it, quick-oscillator-signed-touch005, beside quick-oscillator-signed below)
bipedevo sweep --preset quick-oscillator --seeds 0-4 --out "$runs/$osc_robust-touch005" --quiet \
    "${osc_robust_keys[@]}" --set controller.oscillator.touch_threshold=0.05
python studies/tools/foot_drag.py "$runs/$osc_robust-touch005"/seed-{0,1,2,3,4} --phase1 8
assess_front "$runs/$osc_robust-touch005"
python studies/tools/choice_rules.py "$runs/$osc_robust-touch005"/seed-{0,1,2,3,4} --json
python studies/tools/perturbation_scan.py "$runs/$osc_robust-touch005"/seed-{0,1,2,3,4} --times 0.5 2.5 0.025 --json
python studies/tools/perturbation_scan.py "$runs/$osc_robust-touch005"/seed-{0,1,2,3,4} --impulse 0.335 --impulse=-0.335 \
    --times 0.5 2.5 0.025 --json
# the same sweep with the choice from the final population fixed before it, on fresh seeds 5-9
# ("Chosen from the final population, on fresh seeds")
pool_seeds=(5 6 7 8 9)
bipedevo sweep --preset quick-oscillator --seeds 5-9 --out "$runs/$osc_robust-touch005-pool" --quiet \
    "${osc_robust_keys[@]}" --set controller.oscillator.touch_threshold=0.05 --set 'robustness.validation_pool="population"'
python studies/tools/foot_drag.py "${pool_seeds[@]/#/$runs/$osc_robust-touch005-pool/seed-}" --phase1 8
for seed in "${pool_seeds[@]}"; do
  run_dir="$runs/$osc_robust-touch005-pool/seed-$seed"
  bipedevo robustness "$run_dir" --json > "$run_dir.robustness.json"
  paper=$(python -c "import json, sys; print(json.load(open(sys.argv[1]))['validation']['movability_choice'])" \
      "$run_dir/summary.json")
  bipedevo robustness "$run_dir" --robot "$paper" --json > "$run_dir.paper.robustness.json"
done
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-hard-h5" --quiet --set controller.network.hidden=5
# a probe: phase 1 alone on two staircases of four rises an episode (seeds 1 and 3), seed 1's phase 2 from it
stairs4x2=(--set robustness.episodes=9 --set 'robustness.factors="one"' --set 'robustness.magnitudes="bounds"'
    --set robustness.phase1=false --set 'robustness.combine="worst-in-phase-2"'
    --set robustness.floor_step=0.005 --set 'robustness.falls="scaled"' --set robustness.push=0.07
    --set robustness.phase1_floor_steps=2 --set robustness.floor_rises=4 --set 'robustness.redraw="phase1"')
bipedevo sweep --preset quick --seeds 1,3 --out "$runs/quick-robust-stairs4x2-redraw-phase1only" --quiet \
    "${stairs4x2[@]}" --set phase2.generations=0
python studies/tools/foot_drag.py "$runs"/quick-robust-stairs4x2-redraw-phase1only/seed-{1,3} --phase1 8
python studies/tools/phase2_again.py "$runs/quick-robust-stairs4x2-redraw-phase1only/seed-1" \
    "$runs/quick-robust-stairs4x2-redraw-p1/seed-1" phase2.generations=40 \
    "${grid_choice_keys[@]}" --from-checkpoint
bipedevo robustness "$runs/quick-robust-stairs4x2-redraw-p1/seed-1" --json \
    > "$runs/quick-robust-stairs4x2-redraw-p1/seed-1.robustness.json"
python studies/tools/front_robustness.py "$runs/quick-robust-stairs4x2-redraw-p1/seed-1"
python studies/tools/foot_drag.py "$runs/quick-robust-stairs4x2-redraw-p1/seed-1"
# flat first: the paper's phase 1 for 30 generations, then two drawn four-rise staircases an episode
# (the whole sweep; computed as its phase 2 from the phase-1 probe's checkpoint, as above)
from30=("${stairs4x2[@]}" --set robustness.phase1_floor_from=30)
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-stairs4x2-from30-phase1only" --quiet \
    "${from30[@]}" --set phase2.generations=0
python studies/tools/foot_drag.py "$runs"/quick-robust-stairs4x2-from30-phase1only/seed-{0,1,2,3,4} --phase1 8
bipedevo sweep --preset quick --seeds 0-4 --out "$runs/quick-robust-stairs4x2-from30-p1" --quiet \
    "${from30[@]}" "${grid_choice[@]}"
assess_front "$runs/quick-robust-stairs4x2-from30-p1"
for flags in "--episodes 64" "--criterion kept"; do
  # shellcheck disable=SC2086  # two words of flags each
  python studies/tools/validated_preferred.py "$runs"/quick-robust-falls-placement-p2/seed-{0,1,2,3,4} $flags
done
python studies/tools/front_robustness.py "$runs"/quick-robust-bounds-k9-p2/seed-{0,1,2,3,4} \
    "$runs"/quick-robust-redraw-p2/seed-{0,1,2,3,4} "$runs"/quick-robust-falls-p2/seed-{0,1,2,3,4} \
    "$runs"/quick-robust-pushes-p2/seed-{0,1,2,3,4} "$runs"/quick-robust-twopush-p2/seed-{0,1,2,3,4} \
    "$runs"/quick-robust-train3-p2/seed-{0,1,2,3,4} "$runs"/quick-robust-step8-p2/seed-{0,1,2,3,4} \
    "$runs"/quick-robust-falls-placement-p2/seed-{0,1,2,3,4} "$runs"/quick-robust-push7-p2/seed-{0,1,2,3,4}
python studies/tools/front_push_grid.py "$runs"/quick-robust-falls-p2/seed-{0,1,2,3,4} \
    "$runs"/quick-robust-pushes-p2/seed-{0,1,2,3,4} "$runs"/quick-robust-twopush-p2/seed-{0,1,2,3,4} \
    "$runs"/quick-robust-train3-p2/seed-{0,1,2,3,4} "$runs"/quick-robust-falls-placement-p2/seed-{0,1,2,3,4}
for push in 0.02 0.03 0.04; do
  python studies/tools/front_push_grid.py "$runs"/quick-robust-falls-p2/seed-{0,1,2,3,4} --push "$push"
done
for sweep in quick-robust-k3 quick-robust-push quick-robust-balance quick-robust-k6 quick-robust-one \
    quick-robust-bounds quick-robust-bounds-k9 quick-robust-bounds-p2k18 quick-robust-bounds-k9-p2 \
    quick-robust-redraw-p2 quick-robust-falls-p2 quick-robust-pushes-p2 quick-robust-twopush-p2 \
    quick-robust-train3-p2 quick-robust-step8-p2 quick-robust-falls-placement-p2 quick-robust-push7-p2; do
  for seed in 0 1 2 3 4; do
    python studies/tools/touch_check.py "$runs/$sweep/seed-$seed"
    python studies/tools/validated_preferred.py "$runs/$sweep/seed-$seed" --json > "$runs/$sweep/seed-$seed.validated.json"
  done
done
# the validated choice counting the distance kept, on the falls sweep's fronts
# (studies/LOG.md, "Counting the distance kept")
for episodes in 24 64; do
  python studies/tools/validated_preferred.py "$runs"/quick-robust-falls-p2/seed-{0,1,2,3,4} --criterion kept \
      --episodes "$episodes" --json > "$runs/quick-robust-falls-p2.kept$episodes.json"
done
# the oscillator presets scored absolute step lengths until they took signed ones (docs/paper.md, "a step")
absolute=(--set 'sim.step_length="absolute"')
bipedevo sweep --preset quick-oscillator --seeds 0-4 --out "$runs/quick-oscillator-hard" --quiet "${absolute[@]}"
bipedevo sweep --preset quick-oscillator --seeds 0-4 --out "$runs/quick-oscillator-signed" --quiet
bipedevo sweep --preset quick-oscillator --seeds 0-4 --out "$runs/quick-oscillator-signed-touch005" --quiet \
    --set controller.oscillator.touch_threshold=0.05
for sweep in quick-hard quick-hard-robust quick-robust-k3 quick-robust-push quick-robust-balance quick-robust-k6 \
    quick-robust-one quick-oscillator-hard quick-oscillator-signed quick-oscillator-signed-touch005 quick-hard-h5; do
  for seed in 0 1 2 3 4; do
    bipedevo robustness "$runs/$sweep/seed-$seed" --json > "$runs/$sweep/seed-$seed.robustness.json"
  done
done
python studies/tools/touch_threshold.py "$runs"/quick-oscillator-signed/seed-{0,1,2,3,4} --json
bipedevo run --preset paper-nn --seed 1 --out "$runs/paper-nn-seed1-hard" --quiet
# the oscillator at the paper's budget on the hard floor (studies/LOG.md, "The hard floor")
# with absolute step lengths (seeds 0 and 1), then the presets' signed ones: seeds 0 and 1 as phase 2
# of the former replayed with the other key (bit for bit the command's, an hour less each), seed 2 on
# whole (docs/results/paper-oscillator-signed-* are its report)
for seed in 0 1; do
  bipedevo run --preset paper-oscillator --seed "$seed" --out "$runs/paper-oscillator-seed$seed-hard" --quiet \
      "${absolute[@]}"
  python studies/tools/phase2_again.py "$runs/paper-oscillator-seed$seed-hard" \
      "$runs/paper-oscillator-signed-seed$seed" 'sim.step_length="signed"'
done
for seed in 2 3; do
  bipedevo run --preset paper-oscillator --seed "$seed" --out "$runs/paper-oscillator-signed-seed$seed" --quiet
done
bipedevo report "$runs/paper-oscillator-signed-seed2"
for run in paper-oscillator-seed0-hard paper-oscillator-seed1-hard paper-oscillator-signed-seed{0,1,2,3}; do
  bipedevo gait "$runs/$run"
  bipedevo robustness "$runs/$run" --json > "$runs/$run.robustness.json"
  python studies/tools/deepest_landing.py "$runs/$run"
  python studies/tools/rescore_signed_steps.py "$runs/$run"
done
python studies/tools/landing_depth.py; python studies/tools/landing_depth.py --model A  # docs/paper.md, "the floor"
