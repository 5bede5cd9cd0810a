# Inverse kinematics of the trial from another lab (tests/fixtures/lab2/walk.c3d): Z-up lab
# walking along +Y, "Lab2:"-prefixed Plug-in-Gait-style markers, four walkway force plates of
# type 2 (one stance each: left, right, left, right), one right gait cycle from the plates.
# Run: rea_scale --config config/scale_lab2.yaml
#      rea_ik --config config/ik_lab2.yaml
# The truth (rea_synth's coordinates) is tests/fixtures/lab2/walk_truth.mot:
#      rea_compare_mot tests/fixtures/lab2/walk_truth.mot out/lab2/ik/walk_ik.mot
ik:
  model: ../out/lab2/subject.urdf
  marker_set: ../out/lab2/subject_markers.yaml
  weights: {default: 1, groups: {foot: 10, pelvis: 5, shank: 3, thigh: 1.5, trunk: 0.5}}
  joint_limits: true
  # No best_case: a Plug-in-Gait foot carries two markers (heel, toe), a free body needs three.
  output: {dir: ../out/lab2/ik, name: walk}
trial:
  markers: ../tests/fixtures/lab2/walk.c3d
  forces: {c3d_plates: {1: calcn_l, 2: calcn_r, 3: calcn_l, 4: calcn_r}}
  lab_frame: {up: Z, forward: Y}
  filter: {markers_hz: 6, forces_hz: 6, order: 4}
  cop_threshold_n: 20
  window: {gait_cycle: right}
