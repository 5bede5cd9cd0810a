# Inverse kinematics of the shared stair-descent trial with the model rea_scale calibrated from
# the motion trial itself (config/scale_stair_descent.yaml).
# One right gait cycle down the stairs.
# Like rea_scale, rea_ik stops at line 4 of markers.trc ("Times" where io::readTrc expects
# "Time") until the reader accepts that header.
# The force file has no ExternalLoads XML and names its plates by plate, not by foot:
# loads: auto puts each contact on the foot over it (docs/trial-data.md). The window is explicit,
# from the data README's contact table.
# Run: rea_scale --config config/scale_stair_descent.yaml
#      rea_ik --config config/ik_stair_descent.yaml
ik:
  model: ../out/stair_descent/subject.urdf
  marker_set: ../out/stair_descent/subject_markers.yaml
  # Lower body over upper body, as in the other IK configs.
  weights: {default: 1, groups: {foot: 10, pelvis: 5, shank: 3, thigh: 1.5, arm: 0.5, trunk: 0.5}}
  joint_limits: true
  best_case:                       # free-body reference: each foot's three markers
    right_foot: [RHEE, RTOE, RLatFoot]
    left_foot: [LHEE, LTOE, LLatFoot]
  output: {dir: ../out/stair_descent/ik, name: stair_descent}
trial:
  markers: ../../shared/data/stair-descent/markers.trc
  forces: {mot: ../../shared/data/stair-descent/grf.mot, loads: auto}
  lab_frame: {up: Y, forward: X}
  filter: {markers_hz: 6, forces_hz: 6, order: 4}
  # Right foot strike to right foot strike (plate 1_: 1.108-2.209 and 2.708-3.617 s, both under
  # the right foot).
  window: {start: 1.108, end: 2.708}
