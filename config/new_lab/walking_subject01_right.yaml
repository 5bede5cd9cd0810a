# walking_subject01_right: config/new_lab.yaml with this trial's files, axes and window (scripts/new-lab-table.sh).
rea:
  model: ../../out/scale/subject01_motion.urdf
  marker_set: ../../out/scale/subject01_motion_markers.yaml
  # No initial_motion: the REA solves the window's inverse kinematics itself, lower body first.
  ik_weights: {default: 1, groups: {foot: 10, pelvis: 5, shank: 3, thigh: 1.5, arm: 0.5, trunk: 0.5}}
  mods: 1234
  integrator: {type: rk4, substeps: 3}
  # Plates and markers disagree by millimetres and a few degrees in most labs: one rigid
  # transform per plate fitted to the motion (offset, free moment, and a tilt where it helps the
  # original REA's fit; refused, with the reason, beyond its limits).
  load_registration: {mode: least_squares}
  output: {dir: ../../out/new_lab/walking_subject01_right, name: walking_subject01_right}
trial:
  markers: ../../../shared/data/walking-subject01/subject01_walk1.trc
  forces: {mot: ../../../shared/data/walking-subject01/subject01_walk1_grf.mot, external_loads: ../../../shared/data/walking-subject01/subject01_walk1_grf.xml}
  lab_frame: {up: Y, forward: X}
  filter: {markers_hz: 6, forces_hz: 6, order: 4}
  window: {start: 0.618, end: 1.853}
  resample_forces: markers
