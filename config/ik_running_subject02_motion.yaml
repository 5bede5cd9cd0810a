# Inverse kinematics of OpenSim example subject02 (Hamner et al. 2010), treadmill running, one
# gait cycle from the second right heel strike, with the model rea_scale calibrated from the
# motion trial (config/scale_running_subject02_motion.yaml) instead of the static one. L.Bicep
# is missing throughout and is dropped with a warning.
# Run: rea_scale --config config/scale_running_subject02_motion.yaml
#      rea_ik --config config/ik_running_subject02_motion.yaml
ik:
  model: ../out/scale/subject02_motion.urdf
  marker_set: ../out/scale/subject02_motion_markers.yaml
  # Lower body over upper body, as the REA papers weight markers; skin-mounted thigh markers
  # (largest soft-tissue motion) below the shank, pelvis and feet.
  weights: {default: 1, groups: {foot: 10, pelvis: 5, shank: 3, thigh: 1.5, arm: 0.5, trunk: 0.5}}
  joint_limits: true
  # The same refinement as config/ik_running_subject02.yaml, so that the two models are compared
  # with the same IK; the report's first table is without it.
  refine_offsets:
    markers: [R.Acromium, L.Acromium, R.Bicep, L.Bicep, R.Elbow, L.Elbow, R.Wrist.Med, L.Wrist.Med,
              R.Wrist.Lat, L.Wrist.Lat, R.Temple, L.Temple, Top.Head]
    iterations: 3
  best_case:                       # free-body reference (paper: REA hindfoot within 1 mm of it)
    right_hindfoot: [R.Heel, R.Midfoot.Sup, R.Midfoot.Lat]
    left_hindfoot: [L.Heel, L.Midfoot.Sup, L.Midfoot.Lat]
    right_foot: [R.Heel, R.Midfoot.Sup, R.Midfoot.Lat, R.Toe.Tip, R.Toe.Lat, R.Toe.Med]
    left_foot: [L.Heel, L.Midfoot.Sup, L.Midfoot.Lat, L.Toe.Tip, L.Toe.Lat, L.Toe.Med]
  output: {dir: ../out/ik, name: subject02_running_motion}
trial:
  markers: ../../shared/data/running-subject02/subject02_running.trc
  forces:
    mot: ../../shared/data/running-subject02/subject02_running_grf.mot
    external_loads: ../../shared/data/running-subject02/External_Loads.xml
  lab_frame: {up: Y, forward: X}
  filter: {markers_hz: 8, forces_hz: 8, order: 4}
  cop_threshold_n: 20
  window: {start: 1.117, end: 1.783}
