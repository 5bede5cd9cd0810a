# Static calibration of a trial from another lab (tests/fixtures/lab2/): a Plug-in-Gait-style
# marker set (models/pig_markers.yaml: lateral knee and ankle markers only, PSIS instead of a
# sacral marker, no arm markers), a Z-up lab (forward = lab Y), C3D with "Lab2:" label prefixes.
# The trial is synthetic (scripts/make_lab_fixture.py: rea_synth's subject, male 1.78 m 80 kg,
# rotated into the lab and written as C3D), so the generating model's lengths are known.
# Run: rea_scale --config config/scale_lab2.yaml
# Relative paths resolve against this file's directory.
scale:
  static_trial: ../tests/fixtures/lab2/static.c3d
  marker_set: ../models/pig_markers.yaml
  subject: {mass_kg: 80.0, height_m: 1.78, sex: male, name: lab2_subject}
  back_model: 1bjm
  lab_frame: {up: Z, forward: Y}
  frames: {start: 0.0, end: 0.49}               # the whole 50-frame static trial
  landmarks:
    pelvis: {right_asis: RASI, left_asis: LASI, right_psis: RPSI, left_psis: LPSI}
    hip_regression: harrington2007
    knee_r: {lateral: RKNE, width_m: 0.10}      # knee and ankle widths measured with calipers
    knee_l: {lateral: LKNE, width_m: 0.10}
    ankle_r: {lateral: RANK, width_m: 0.07}
    ankle_l: {lateral: LANK, width_m: 0.07}
    foot_r: {heel: RHEE, toe: RTOE}
    foot_l: {heel: LHEE, toe: LTOE}
  # The pelvis markers weigh like the joint centres: the hip centres alone leave the pelvis tilt
  # free, and the torso markers' rough prior offsets (a 1.70 m trunk) would tilt it by ~5 deg
  # through the lumbar joint. No foot-landmark targets: those put the model's toe tip at the toe
  # marker, and a Plug-in-Gait toe marker sits on the 2nd metatarsal head (with weight 10 the
  # static foot turned 13 deg about the subtalar axis).
  fit:
    marker_weight: 1.0
    joint_centre_weight: 100.0
    foot_landmark_weight: 0.0
    markers: {LASI: 100.0, RASI: 100.0, LPSI: 100.0, RPSI: 100.0}
  output:
    urdf: ../out/lab2/subject.urdf
    markers: ../out/lab2/subject_markers.yaml
    report: ../out/lab2/subject_scale.txt
