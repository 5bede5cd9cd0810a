# Calibration of OpenSim example subject01 (treadmill walking) from its motion trial instead of
# the static one, to compare with config/scale_walking_subject01.yaml
# (docs/scale-without-static.md).
# The motion trial has no knee, ankle or medial markers: the knee and ankle centres are
# functional (the hinge axis of the shank's markers relative to the thigh's, of the foot's
# relative to the shank's). The elbow, with one lateral marker and flexed in gait, is placed by
# a typical width.
# Run: rea_scale --config config/scale_walking_subject01_motion.yaml
#      rea_ik --config config/ik_walking_subject01_motion.yaml
# Relative paths resolve against this file's directory.
scale:
  motion_trial:
    markers: ../../shared/data/walking-subject01/subject01_walk1.trc
    # The whole trial: two strides, the IK cycle 0.618-1.853 s among them (no other full one).
    frames: {start: 0.0, end: 2.5}
  marker_set: ../models/rea_1bjm_markers.yaml   # prior marker -> body mapping and offsets
  subject: {mass_kg: 72.6, height_m: 1.803, sex: male, name: subject01}   # as the static config
  back_model: 1bjm
  lab_frame: {up: Y, forward: X}
  landmarks:
    pelvis: {right_asis: R.ASIS, left_asis: L.ASIS, sacrum: V.Sacral}
    hip_regression: harrington2007
    knee_r: {functional: true}
    knee_l: {functional: true}
    ankle_r: {functional: true}
    ankle_l: {functional: true}
    foot_r: {heel: R.Heel, toe: R.Toe.Tip}
    foot_l: {heel: L.Heel, toe: L.Toe.Tip}
    shoulder_r: {acromion: R.Acromium}
    shoulder_l: {acromion: L.Acromium}
    elbow_r: {lateral: R.Elbow, width_m: 0.07}
    elbow_l: {lateral: L.Elbow, width_m: 0.07}
    wrist_r: {lateral: R.Wrist.Lat, medial: R.Wrist.Med}
    wrist_l: {lateral: L.Wrist.Lat, medial: L.Wrist.Med}
    head: {top: Top.Head}
  fit: {marker_weight: 1.0, joint_centre_weight: 100.0, foot_landmark_weight: 10.0}
  output:
    urdf: ../out/scale/subject01_motion.urdf
    markers: ../out/scale/subject01_motion_markers.yaml
    report: ../out/scale/subject01_motion_scale.txt
