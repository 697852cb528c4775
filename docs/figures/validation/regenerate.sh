#!/usr/bin/env bash
# Regenerate every figure and number of docs/validation.md.
#
# Usage (from anywhere):
#   docs/figures/validation/regenerate.sh [SCRATCH_DIR]
#
# Runs every command of docs/validation.md into SCRATCH_DIR (default: runs/validation of the
# repository, or $AWDCLI_VALIDATION_SCRATCH), then copies the figures into
# docs/figures/validation/ under stable names. Studies run with --jobs 1 (override with
# JOBS=N). `awdcli run` caches every case by the hash of its inputs, so a second call only
# computes what changed; delete SCRATCH_DIR (or set FORCE=1) to recompute everything.
# The wall time of every command is appended to SCRATCH_DIR/wall_times.txt.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)
cd "$ROOT"
AWDCLI=${AWDCLI:-awdcli}
SCRATCH=${1:-${AWDCLI_VALIDATION_SCRATCH:-runs/validation}}
JOBS=${JOBS:-1}
FIG=docs/figures/validation
mkdir -p "$SCRATCH" "$FIG"
FORCE_FLAG=()
if [[ "${FORCE:-0}" == 1 ]]; then FORCE_FLAG=(--force); fi
FAILED=()

timed() {  # LABEL COMMAND...: run a command and record its wall time
    local label=$1; shift
    local t0=$SECONDS rc=0
    "$@" || rc=$?
    echo "$label $((SECONDS - t0)) s rc=$rc" >> "$SCRATCH/wall_times.txt"
    return $rc
}

study() {  # STUDY_FILE: awdcli run into SCRATCH/<stem>
    local stem rc=0
    stem=$(basename "$1" .yaml)
    echo "== awdcli run $1 --out $SCRATCH/$stem --jobs $JOBS" >&2
    timed "$stem" "$AWDCLI" run "$1" --out "$SCRATCH/$stem" --jobs "$JOBS" --quiet \
        "${FORCE_FLAG[@]}" > /dev/null || rc=$?
    if [[ $rc -eq 1 ]]; then
        FAILED+=("$stem")  # some cases failed; each is recorded in summary.csv
    elif [[ $rc -ne 0 ]]; then
        exit "$rc"
    fi
}

rig() {  # NAME RIG_OPTIONS...: awdcli rig into SCRATCH/<name>
    local name=$1; shift
    echo "== awdcli rig $* --out $SCRATCH/$name" >&2
    timed "$name" "$AWDCLI" rig "$@" --out "$SCRATCH/$name" --format json \
        > "$SCRATCH/$name.json"
}

tyre() {  # NAME SWEEP_OPTIONS...: awdcli tyre sweep into SCRATCH/<name>
    local name=$1; shift
    echo "== awdcli tyre sweep $* --out $SCRATCH/$name" >&2
    timed "$name" "$AWDCLI" tyre sweep "$@" --out "$SCRATCH/$name" > /dev/null
}

fig() {  # SOURCE (relative to SCRATCH) TARGET_NAME
    cp "$SCRATCH/$1" "$FIG/$2"
}

# ---- chapter 4: the vehicle on soft soil -------------------------------------------------
study studies/validation/baseline_acceleration.yaml
study studies/thesis/soils.yaml
tyre tyre_clay --soil clay --load 6000 --slip 0:1:0.05
tyre tyre_loam --soil loam --load 6000 --slip 0:1:0.05
tyre tyre_sand --soil sand --load 6000 --slip 0:1:0.05
study studies/thesis/inflation_pressure.yaml
study studies/thesis/centre_diff_lock.yaml
study studies/thesis/weight_distribution.yaml
study studies/validation/weight_distribution_soils.yaml
study studies/validation/driveline_steady_state.yaml
study studies/validation/step_steer_sand.yaml
study studies/validation/lane_change_soils.yaml

# ---- chapter 5: the visco-lock devices on the rig ----------------------------------------
rig rig_vc_models --device vc --profile ramp:100:10 --temperature 26 --compare-models
rig rig_lsd2_models --device lsd2 --profile ramp:100:10 --temperature 26 --compare-models
rig rig_lsd2_short --device lsd2 --profile ramp:100:10 --temperature 26
rig rig_lsd2_long --device lsd2 --temperature 26 --compare-models
rig rig_lsd2_25C --device lsd2 --profile ramp:100:10 --temperature 25
rig rig_lsd2_150C --device lsd2 --profile ramp:100:10 --temperature 150
rig rig_lsd2_25C_shift --device lsd2 --profile ramp:100:10 --temperature 25 --shift-critical-rate
rig rig_lsd2_150C_shift --device lsd2 --profile ramp:100:10 --temperature 150 --shift-critical-rate
rig rig_vc_hump --device vc --profile ramp:100:10,hold:590 --temperature 26 --drive-torque-limit 500

# ---- chapter 6: the devices in the vehicle -----------------------------------------------
study studies/validation/vc_acceleration.yaml
study studies/thesis/layouts_traction.yaml
study studies/thesis/layouts_handling.yaml
study studies/thesis/static_split.yaml
study studies/thesis/static_split_handling.yaml
study studies/thesis/vc_fluid_tuning.yaml
study studies/thesis/vc_fluid_handling.yaml
study studies/thesis/lsd_fluid_tuning.yaml
study studies/thesis/lsd_fluid_handling.yaml
study studies/thesis/locking_combinations.yaml
study studies/thesis/tight_turn.yaml
study studies/thesis/gradeability.yaml

# ---- figures under stable names ----------------------------------------------------------
fig baseline_acceleration/figures/time_history.png            fig4_11_baseline_acceleration.png
fig soils/figures/time_history.png                            fig4_12_soils_time_history.png
fig soils/figures/rating_time_to_50kmh_s.png                  fig4_12_soils_rating.png
fig tyre_clay/tyre_sweep.png                                  fig4_12_tyre_clay.png
fig tyre_loam/tyre_sweep.png                                  fig4_12_tyre_loam.png
fig tyre_sand/tyre_sweep.png                                  fig4_12_tyre_sand.png
fig inflation_pressure/figures/time_history.png               fig4_13_inflation_pressure.png
fig centre_diff_lock/figures/time_history.png                 fig4_14_centre_diff_lock.png
fig weight_distribution/figures/steady_state_gains.png        fig4_15_weight_distribution_sand.png
fig weight_distribution_soils/figures/steady_state_gains__clay.png fig4_16_weight_distribution_clay.png
fig weight_distribution_soils/figures/steady_state_gains__loam.png fig4_16_weight_distribution_loam.png
fig driveline_steady_state/figures/steady_state_gains__clay.png fig4_17_driveline_clay.png
fig driveline_steady_state/figures/steady_state_gains__sand.png fig4_17_driveline_sand.png
fig step_steer_sand/figures/time_history.png                  fig4_18_step_steer_sand.png
fig lane_change_soils/figures/time_history.png                fig4_19_lane_change.png
fig rig_vc_models/rig_models.png                              fig5_7_vc_models.png
fig rig_lsd2_models/rig_models.png                            fig5_7_lsd2_models.png
fig rig_lsd2_short/rig.png                                    fig5_26_lsd2_short.png
fig rig_lsd2_long/rig.png                                     fig5_27_lsd2_long.png
fig rig_lsd2_long/rig_models.png                              fig5_28_lsd2_torque_speed.png
fig rig_lsd2_25C/rig.png                                      fig5_29_lsd2_25C.png
fig rig_lsd2_150C/rig.png                                     fig5_29_lsd2_150C.png
fig rig_vc_hump/rig.png                                       fig5_30_vc_hump.png
fig vc_acceleration/figures/time_history.png                  fig6_5_vc_acceleration.png
fig vc_acceleration/figures/device_history.png                fig6_6_vc_device.png
fig layouts_traction/figures/force_slip__clay.png             fig6_9_force_slip_clay.png
fig layouts_traction/figures/tractive_efficiency__clay.png    fig6_10_tractive_efficiency_clay.png
fig layouts_traction/figures/tractive_efficiency__loam.png    fig6_11_tractive_efficiency_loam.png
fig layouts_traction/figures/drawbar_pull_slip__clay.png      fig6_12_layouts_clay.png
fig layouts_traction/figures/rating_max_drawbar_pull_N.png    fig6_13_layouts_rating.png
fig layouts_handling/figures/handling_diagram.png             fig6_14_layouts_handling.png
fig static_split/figures/drawbar_pull_slip__clay.png          fig6_15_static_split_clay.png
fig static_split/figures/rating_max_drawbar_pull_N.png        fig6_16_static_split_rating.png
fig static_split_handling/figures/handling_diagram__40.0_3.png fig6_17_static_split_40kmh.png
fig static_split_handling/figures/handling_diagram__75.0_4.png fig6_18_static_split_75kmh.png
fig vc_fluid_tuning/figures/drawbar_pull_slip__clay.png       fig6_19_vc_fluids_clay.png
fig vc_fluid_tuning/figures/rating_max_drawbar_pull_N.png     fig6_20_vc_fluids_rating.png
fig vc_fluid_tuning/figures/time_history__clay.png            fig6_21_vc_fluids_clay_time_history.png
fig vc_fluid_tuning/figures/time_history__sand.png            fig6_22_vc_fluids_sand_time_history.png
fig vc_fluid_handling/figures/handling_diagram.png            fig6_23_vc_fluids_handling.png
fig lsd_fluid_tuning/figures/drawbar_pull_slip__clay.png      fig6_24_lsd_fluids_clay.png
fig lsd_fluid_tuning/figures/rating_max_drawbar_pull_N.png    fig6_25_lsd_fluids_rating.png
fig locking_combinations/figures/handling_diagram.png         fig6_26_locking_combinations.png
fig lsd_fluid_handling/figures/handling_diagram.png           fig6_27_lsd_fluids_handling.png
fig tight_turn/figures/time_history__clay.png                 fig6_x_tight_turn_clay.png
fig tight_turn/figures/time_history__loam.png                 fig6_x_tight_turn_loam.png
fig gradeability/figures/rating_max_grade_pct.png             gradeability_rating.png

if [[ ${#FAILED[@]} -gt 0 ]]; then
    echo "warning: studies with failed cases: ${FAILED[*]} (see their summary.csv)" >&2
fi
echo "figures written to $FIG; wall times in $SCRATCH/wall_times.txt" >&2
