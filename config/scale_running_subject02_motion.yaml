# Calibration of OpenSim example subject02 (Hamner et al. 2010, treadmill running) from its
# motion trial instead of the static one, to compare with config/scale_running_subject02.yaml
# (docs/scale-without-static.md).
# The motion trial has no knee, ankle or medial markers: the knee and ankle centres are
# functional (the hinge axis of the shank's markers relative to the thigh's, of the foot's
# relative to the shank's). The elbow, with one lateral marker and flexed in gait, is placed by
# a typical width.
# Run: rea_scale --config config/scale_running_subject02_motion.yaml
#      rea_ik --config config/ik_running_subject02_motion.yaml
# Relative paths resolve against this file's directory.
scale:
  motion_trial:
    markers: ../../shared/data/running-subject02/subject02_running.trc
    frames: {start: 2.5, end: 5.0}     # four strides, not the IK cycle 1.117-1.783 s
  marker_set: ../models/rea_1bjm_markers.yaml   # prior marker -> body mapping and offsets
  subject: {mass_kg: 65.9, height_m: 1.83, sex: male, name: subject02}    # as the static config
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
    urdf: ../out/scale/subject02_motion.urdf
    markers: ../out/scale/subject02_motion_markers.yaml
    report: ../out/scale/subject02_motion_scale.txt
