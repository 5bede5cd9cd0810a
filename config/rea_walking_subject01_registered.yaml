# config/rea_walking_subject01.yaml with the loads registered to the markers
# (rea.load_registration: least_squares, an extension beyond the paper): before the solve, each
# foot's centre of pressure is shifted by its own horizontal offset and its free moment gets a
# yaw moment proportional to its vertical load, chosen so that the IK motion's mean pelvis
# residual moment vanishes (a mean moment is an angular impulse over the cycle that only a
# drifting posture can absorb) and, among such, its residual moment over the cycle is least
# (each foot's plate its own calibration error). On this trial the means are (11.7, -3.0,
# 7.7) N m, the RMS 20.7 N m before and 14.1 N m after; the registration found is printed and
# written to summary.json (load_registration). mode: mean_residuals (one registration for both
# feet, from the mean alone) leaves 14.5 N m and the enhanced REA at 12.4 mm instead of 10.9.
# The enhanced REA (Mods 1-4) on one gait cycle of OpenSim example subject01, treadmill walking
# (right heel strike 0.618 s to 1.853 s), starting from rea_scale's model and rea_ik's result.
# Run: rea_scale --config config/scale_walking_subject01.yaml
#      rea_ik --config config/ik_walking_subject01.yaml
#      rea_calibrate --config config/rea_walking_subject01_registered.yaml (--mods 0: original REA)
rea:
  model: ../out/scale/subject01.urdf
  # rea_ik re-estimated the acromion, arm and head markers' offsets from this trial.
  marker_set: ../out/ik/subject01_walk1_ik_markers_refined.yaml
  initial_motion: ../out/ik/subject01_walk1_ik.mot
  mods: 1234
  # Mod 1's weights are chosen by hand for the data, as the paper chose its own ("tracked
  # hindfoot markers as closely as possible without degrading the tracking of other segment
  # markers"): its calibration weights (hindfoot 100, thigh 2.8, pelvis 8, ...) left this
  # subject's thigh above the original REA's (13.9 vs 12.7 mm); thigh 8 and pelvis 10 bring
  # every segment below it with all three back models (scripts/rea-models.sh --rea-config this
  # file; with thigh 5 the 2BJM models' thighs stayed above: 12.1 vs 11.5 mm for 2BJM-I), with
  # the hindfoot still within 1 mm of its best case.
  weights: {roles: {thigh: 8, pelvis: 10}}
  integrator: {type: rk4, substeps: 3}   # RK4 vs CVODES markers: 0.003 mm (step halving: 4th order)
  parameters: {hold_total_mass: false}
  # Without Ceres's projected line search after each bounded step: the same 24.7 mm on the
  # walking cycle in 40 iterations, in 38 s instead of 88 s.
  solver: {max_iterations: 40, projected_line_search: false}
  load_registration: {mode: least_squares, max_cop_mm: 30, max_free_moment_Nm: 10}
  output: {dir: ../out/rea/walking_registered, name: subject01_walk1}
trial:
  markers: ../../shared/data/walking-subject01/subject01_walk1.trc
  forces:
    mot: ../../shared/data/walking-subject01/subject01_walk1_grf.mot
    external_loads: ../../shared/data/walking-subject01/subject01_walk1_grf.xml
  lab_frame: {up: Y, forward: X}
  filter: {markers_hz: 6, forces_hz: 6, order: 4}
  cop_threshold_n: 20
  window: {gait_cycle: right}
  # Loads on the marker frames (after the 6 Hz filter): every force sample is then an integrator
  # step boundary, so RK4 integrates the piecewise-linear loads to its full order.
  resample_forces: markers
