# Calibration without a static trial: the shared stair-descent trial (4.5 s down a staircase,
# two force plates in two steps). Plug-in-Gait markers plus thigh, shank, upper-arm, forearm and
# pelvis clusters (models/pig_clusters_markers.yaml): lateral knee and ankle markers only, one
# lateral elbow marker, a toe marker on the 2nd metatarsal head. No still span (the subject
# walks throughout): the multi-frame fit over the whole trial.
# Run: rea_scale --config config/scale_stair_descent.yaml
# Relative paths resolve against this file's directory.
# Subject: no mass, height or sex stated.
#  * Mass from the plates (prep::plateMass): the plates are named by plate, not by foot, so
#    `loads: auto` puts each contact on the foot over its centre of pressure; the stances on
#    the unmeasured steps (left foot until 1.34 s and from 3.47 s, right until 0.48 s and from
#    4.19 s) are left out: 63.7 kg from the 2129 samples of 1.34-3.47 s.
#  * Height from the leg (docs/scale-without-static.md): thigh + shank of the calibration
#    (means of both sides: 0.4523 + 0.4365 m, each a median over the frames; they do not depend
#    on the height given) over de Leva's male (422.2 + 440.3) / 1741 mm: 1.79 m.
#  * The file's column header says "Times" where io::readTrc expects "Time": until the reader
#    accepts it, rea_scale stops at line 4 of markers.trc (docs/scale-without-static.md has the
#    figures measured on a copy with that one word changed).
#  * Sex: male assumed (de Leva's male tables; the female ones differ by a few % per segment).
scale:
  motion_trial:
    markers: ../../shared/data/stair-descent/markers.trc
    standing: auto            # none found: the report says so
    forces: {mot: ../../shared/data/stair-descent/grf.mot, loads: auto}
  marker_set: ../models/pig_clusters_markers.yaml
  subject: {mass_kg: force_plates, height_m: 1.79, sex: male, name: stair_descent}
  back_model: 1bjm
  lab_frame: {up: Y, forward: X}
  landmarks:
    pelvis: {right_asis: RASI, left_asis: LASI, right_psis: RPSI, left_psis: LPSI}
    hip_regression: harrington2007
    knee_r: {lateral: RKNE, width_m: 0.10}    # no caliper widths recorded: typical adult widths
    knee_l: {lateral: LKNE, width_m: 0.10}
    ankle_r: {lateral: RANK, width_m: 0.07}
    ankle_l: {lateral: LANK, width_m: 0.07}
    foot_r: {heel: RHEE, toe: RTOE}
    foot_l: {heel: LHEE, toe: LTOE}
    shoulder_r: {acromion: RSHO}
    shoulder_l: {acromion: LSHO}
    elbow_r: {lateral: RELB, width_m: 0.07}
    elbow_l: {lateral: LELB, width_m: 0.07}
    wrist_r: {lateral: RWRA, medial: RWRB}    # radial and ulnar styloid
    wrist_l: {lateral: LWRA, medial: LWRB}
  # Pelvis markers weighted like the joint centres, as in config/scale_lab2.yaml. The toe marker
  # sits on the metatarsal head, not the toe tip, so the foot landmarks get a low weight (1, not
  # the default 10); not 0 as in scale_lab2.yaml, because with every offset fitted over the
  # frames the heel and toe targets are what holds the foot's pitch (without them the pose/offset
  # alternation drifts instead of converging).
  fit:
    marker_weight: 1.0
    joint_centre_weight: 100.0
    foot_landmark_weight: 1.0
    markers: {LASI: 100.0, RASI: 100.0, LPSI: 100.0, RPSI: 100.0}
  output:
    urdf: ../out/stair_descent/subject.urdf
    markers: ../out/stair_descent/subject_markers.yaml
    report: ../out/stair_descent/subject_scale.txt
