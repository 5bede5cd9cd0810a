# Inverse kinematics of the shared treadmill-step-on trial with the model rea_scale calibrated from
# the motion trial itself (config/scale_treadmill_step_on.yaml).
# The trial holds no gait cycle (the subject straddles the belts, steps on and stands): the
# window is the step-on.
# The force file has no ExternalLoads XML: trial.forces names its column groups (loads:
# docs/trial-data.md). The window is explicit, from the data README's contact table.
# Run: rea_scale --config config/scale_treadmill_step_on.yaml
#      rea_ik --config config/ik_treadmill_step_on.yaml
ik:
  model: ../out/treadmill_step_on/subject.urdf
  marker_set: ../out/treadmill_step_on/subject_markers.yaml
  # Lower body over upper body, as in the other IK configs.
  weights: {default: 1, groups: {foot: 10, pelvis: 5, shank: 3, thigh: 1.5, arm: 0.5, trunk: 0.5}}
  joint_limits: true
  best_case:                       # free-body reference: each foot's three markers
    right_foot: [RHEE, RTOE, RMT5]
    left_foot: [LHEE, LTOE, LMT5]
  output: {dir: ../out/treadmill_step_on/ik, name: treadmill_step_on}
trial:
  markers: ../../shared/data/treadmill-step-on/markers.trc
  forces: {mot: ../../shared/data/treadmill-step-on/grf.mot, loads: {R_: calcn_r, L_: calcn_l}}
  lab_frame: {up: Y, forward: -Z}
  filter: {markers_hz: 6, forces_hz: 6, order: 4}
  # The step onto the belts (left belt loaded from 11.71 s, right from 12.33 s) and the settling.
  window: {start: 11.0, end: 14.0}
