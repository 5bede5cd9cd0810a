# Static calibration of OpenSim example subject02 (Hamner et al. 2010 running pipeline).
# Run: rea_scale --config config/scale_running_subject02.yaml
# Relative paths resolve against this file's directory.
scale:
  static_trial: ../../shared/data/running-subject02/subject02_static.trc
  marker_set: ../models/rea_1bjm_markers.yaml   # prior marker -> body mapping and offsets
  subject: {mass_kg: 65.9, height_m: 1.83, sex: male, name: subject02}    # Setup_Scale.xml
  back_model: 1bjm
  lab_frame: {up: Y, forward: X}
  frames: {start: 0.0, end: 4.983}              # Setup_Scale.xml time_range
  landmarks:
    pelvis: {right_asis: R.ASIS, left_asis: L.ASIS, sacrum: V.Sacral}
    hip_regression: harrington2007
    knee_r: {lateral: R.Knee.Lat, medial: R.Knee.Med}
    knee_l: {lateral: L.Knee.Lat, medial: L.Knee.Med}
    ankle_r: {lateral: R.Ankle.Lat, medial: R.Ankle.Med}
    ankle_l: {lateral: L.Ankle.Lat, medial: L.Ankle.Med}
    foot_r: {heel: R.Heel, toe: R.Toe.Tip}
    foot_l: {heel: L.Heel, toe: L.Toe.Tip}
    shoulder_r: {acromion: R.Acromium}
    shoulder_l: {acromion: L.Acromium}
    elbow_r: {lateral: R.Elbow}
    elbow_l: {lateral: L.Elbow}
    wrist_r: {lateral: R.Wrist.Lat, medial: R.Wrist.Med}
    wrist_l: {lateral: L.Wrist.Lat, medial: L.Wrist.Med}
    head: {top: Top.Head}
  fit: {marker_weight: 1.0, joint_centre_weight: 100.0, foot_landmark_weight: 10.0}
  output:
    urdf: ../out/scale/subject02.urdf
    markers: ../out/scale/subject02_markers.yaml
    report: ../out/scale/subject02_scale.txt
  # OpenSim's scaled model of this subject, for orientation in the report: thigh = femur-to-
  # tibia offset at knee 0 and shank = tibia-to-talus offset (reference/anthropometry.md §3, S2);
  # knee/ankle widths = Knee.Lat-Knee.Med and Ankle.Lat-Ankle.Med marker distances and pelvis
  # width = ASIS distance in subject02_registered.osim; hip separation = 2 x hip_r z (§3).
  reference:
    source: OpenSim subject02_scaled/registered.osim
    thigh_r: 0.4186
    thigh_l: 0.4186
    shank_r: 0.4771
    shank_l: 0.4771
    knee_width_r: 0.1285
    knee_width_l: 0.1222
    ankle_width_r: 0.0865
    ankle_width_l: 0.0921
    pelvis_width: 0.2534
    hip_separation: 0.1654
