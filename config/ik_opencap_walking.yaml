# Inverse kinematics of the shared opencap-walking trial with the model rea_scale calibrated from
# the motion trial itself (config/scale_opencap_walking.yaml).
# One gait cycle, the trial's only complete one.
# The force file has no ExternalLoads XML: trial.forces names its column groups (loads:
# docs/trial-data.md). The window is explicit, from the data README's contact table.
# Run: rea_scale --config config/scale_opencap_walking.yaml
#      rea_ik --config config/ik_opencap_walking.yaml
ik:
  model: ../out/opencap_walking/subject.urdf
  marker_set: ../out/opencap_walking/subject_markers.yaml
  # Lower body over upper body, as in the other IK configs.
  weights: {default: 1, groups: {foot: 10, pelvis: 5, shank: 3, thigh: 1.5, arm: 0.5, trunk: 0.5}}
  joint_limits: true
  best_case:                       # free-body reference: each foot's three markers
    right_foot: [r_calc, r_5meta, r_toe]
    left_foot: [L_calc, L_5meta, L_toe]
  output: {dir: ../out/opencap_walking/ik, name: opencap_walking}
trial:
  markers: ../../shared/data/opencap-walking/walking1.trc
  forces:
    mot: ../../shared/data/opencap-walking/walking1_grf.mot
    loads: {R_: calcn_r, L_: calcn_l}
  lab_frame: {up: Y, forward: X}
  filter: {markers_hz: 6, forces_hz: 6, order: 4}
  # Right heel strike to right heel strike (plates: right 0.031-0.787, 1.107-1.359 s).
  window: {start: 0.031, end: 1.107}
