# Calibration without a static trial: the shared opencap-walking trial (overground walking, one
# stride, OpenCap validation session; Uhlrich et al. 2023). The lab's motion-capture set
# (models/opencap_markers.yaml): lateral knee and ankle markers only (r_knee, r_ankle), thigh
# and shank clusters, medial and lateral elbow and wrist markers, and the lab's hip-joint-centre
# points R_HJC / L_HJC. No still span (walking throughout): the multi-frame fit over the stride,
# the knee and ankle centres functional (no standing search is needed for those).
# Run: rea_scale --config config/scale_opencap_walking.yaml
# Relative paths resolve against this file's directory.
scale:
  motion_trial:
    markers: ../../shared/data/opencap-walking/walking1.trc
    frames: {start: 0.0, end: 1.35}   # the whole stride
    max_frames: 60
    forces:
      mot: ../../shared/data/opencap-walking/walking1_grf.mot
      loads: {R_: calcn_r, L_: calcn_l}
  marker_set: ../models/opencap_markers.yaml
  subject: {mass_kg: 75.7, height_m: 1.85, sex: male, name: opencap_walking}   # the data's README
  back_model: 1bjm
  lab_frame: {up: Y, forward: X}
  landmarks:
    pelvis: {right_asis: r.ASIS, left_asis: L.ASIS, right_psis: r.PSIS, left_psis: L.PSIS}
    # The lab's hip centres. Its R_HJC_reg / L_HJC_reg lie 40-45 mm from these (hip separation
    # 0.167 m against 0.207 m); docs/scale-without-static.md compares the choices.
    hip_r: {marker: R_HJC}
    hip_l: {marker: L_HJC}
    # No medial markers and no caliper widths. Functional knees and ankles (the clusters' hinge
    # axes) track the stride better than the lateral markers moved by typical widths
    # ({lateral: r_knee, width_m: 0.10}, {lateral: r_ankle, width_m: 0.07}): rea_ik RMS over the
    # cycle 6.4 mm against 7.6 mm, legs 6.4 against 8.1 mm (docs/scale-without-static.md).
    knee_r: {functional: true}
    knee_l: {functional: true}
    ankle_r: {functional: true}
    ankle_l: {functional: true}
    foot_r: {heel: r_calc, toe: r_toe}
    foot_l: {heel: L_calc, toe: L_toe}
    shoulder_r: {acromion: R_Shoulder}
    shoulder_l: {acromion: L_Shoulder}
    elbow_r: {lateral: R_elbow_lat, medial: R_elbow_med}
    elbow_l: {lateral: L_elbow_lat, medial: L_elbow_med}
    wrist_r: {lateral: R_wrist_radius, medial: R_wrist_ulna}
    wrist_l: {lateral: L_wrist_radius, medial: L_wrist_ulna}
  fit:
    marker_weight: 1.0
    joint_centre_weight: 100.0
    foot_landmark_weight: 10.0
    markers: {r.ASIS: 100.0, L.ASIS: 100.0, r.PSIS: 100.0, L.PSIS: 100.0}
  output:
    urdf: ../out/opencap_walking/subject.urdf
    markers: ../out/opencap_walking/subject_markers.yaml
    report: ../out/opencap_walking/subject_scale.txt
