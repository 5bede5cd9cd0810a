# The enhanced REA on a trial from another lab (tests/fixtures/lab2/, README "A trial from another
# lab"): a Plug-in-Gait marker set in a C3D file, a Z-up lab, four walkway force plates named by
# number, the subject model rea_scale calibrated from that lab's static trial and rea_ik's motion.
# The plates' loads are shaped like a lab's (double-hump vertical force), not derived from the
# motion, so as on real data the REA has inconsistencies to absorb.
# Run: rea_scale --config config/scale_lab2.yaml; rea_ik --config config/ik_lab2.yaml;
#      rea_calibrate --config config/rea_lab2.yaml
rea:
  model: ../out/lab2/subject.urdf
  marker_set: ../out/lab2/subject_markers.yaml
  initial_motion: ../out/lab2/ik/walk_ik.mot
  mods: 1234
  integrator: {type: rk4, substeps: 3}
  solver: {max_iterations: 40}
  output: {dir: ../out/rea/lab2, name: walk}
trial:
  markers: ../tests/fixtures/lab2/walk.c3d
  forces: {c3d_plates: {1: calcn_l, 2: calcn_r, 3: calcn_l, 4: calcn_r}}
  lab_frame: {up: Z, forward: Y}
  filter: {markers_hz: 6, forces_hz: 6, order: 4}
  cop_threshold_n: 20
  window: {gait_cycle: right}
  resample_forces: markers   # measured-style plates: every load sample an RK4 step boundary
