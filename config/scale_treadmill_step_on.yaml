# Calibration without a static trial: the shared treadmill-step-on trial (an instrumented
# treadmill; the subject straddles the belts, feet on the side rails, for the first ~11 s, steps
# on at about 11.7 s and then stands on the belts), from a standing span found in it. A
# 47-marker Vicon set with anatomical markers (models/vicon47_markers.yaml): lateral knee and
# ankle markers only, medial and lateral elbow and wrist markers. Lab: Y up, the subject faces
# lab -Z (toe minus heel), right = lab +X.
# Run: rea_scale --config config/scale_treadmill_step_on.yaml
# Relative paths resolve against this file's directory.
# Subject: no mass or height stated.
#  * Mass from the belts: prep::plateMass over the span (12.5-20 s, standing on both belts).
#  * Height from the markers (docs/scale-without-static.md): THEAD (top of head) 1.721 m above the
#    belt surface (y = 0: the plates' centre of pressure lies at y = 0) while standing on the
#    belts, plus ~10 mm for the marker's base and hair: 1.73 m.
scale:
  motion_trial:
    markers: ../../shared/data/treadmill-step-on/markers.trc
    # Two still spans: the straddle before step-on (0-10.9 s, feet on the side rails a metre
    # apart) and standing on the belts (16.9-20.0 s in 12.5-20 s). The straddle's abducted legs
    # and sliding trochanter skin do not carry over to the motion: rea_ik over the step-on
    # (config/ik_treadmill_step_on.yaml, 11-14 s) tracks with 15.2 mm RMS calibrated on the
    # straddle, 12.6 mm on the belts (docs/scale-without-static.md), so the span searched
    # starts after step-on.
    frames: {start: 12.5, end: 20.0}
    standing: auto
    forces: {mot: ../../shared/data/treadmill-step-on/grf.mot, loads: {R_: calcn_r, L_: calcn_l}}
  marker_set: ../models/vicon47_markers.yaml
  subject: {mass_kg: force_plates, height_m: 1.73, sex: male, name: treadmill_step_on}
  back_model: 1bjm
  lab_frame: {up: Y, forward: -Z}
  landmarks:
    pelvis: {right_asis: RASIS, left_asis: LASIS, right_psis: RPSIS, left_psis: LPSIS}
    hip_regression: harrington2007
    knee_r: {lateral: RLEK, width_m: 0.10}    # no medial markers, no caliper widths: typical
    knee_l: {lateral: LLEK, width_m: 0.10}    # adult widths (anthropometry.md)
    ankle_r: {lateral: RLM, width_m: 0.07}
    ankle_l: {lateral: LLM, width_m: 0.07}
    foot_r: {heel: RHEE, toe: RTOE}
    foot_l: {heel: LHEE, toe: LTOE}
    shoulder_r: {acromion: RSHO}
    shoulder_l: {acromion: LSHO}
    elbow_r: {lateral: RLEE, medial: RMEE}
    elbow_l: {lateral: LLEE, medial: LMEE}
    wrist_r: {lateral: RLW, medial: RMW}
    wrist_l: {lateral: LLW, medial: LMW}
    head: {top: THEAD}
  # Pelvis markers weighted like the joint centres (the hip centres alone leave pelvis tilt
  # free), as in config/scale_lab2.yaml.
  fit:
    marker_weight: 1.0
    joint_centre_weight: 100.0
    foot_landmark_weight: 10.0
    markers: {LASIS: 100.0, RASIS: 100.0, LPSIS: 100.0, RPSIS: 100.0}
  output:
    urdf: ../out/treadmill_step_on/subject.urdf
    markers: ../out/treadmill_step_on/subject_markers.yaml
    report: ../out/treadmill_step_on/subject_scale.txt
