# opencap_walking: config/new_lab.yaml with this trial's files, axes and window (scripts/new-lab-table.sh).
rea:
  model: ../../out/opencap_walking/subject.urdf
  marker_set: ../../out/opencap_walking/subject_markers.yaml
  # No initial_motion: the REA solves the window's inverse kinematics itself, lower body first.
  ik_weights: {default: 1, groups: {foot: 10, pelvis: 5, shank: 3, thigh: 1.5, arm: 0.5, trunk: 0.5}}
  mods: 1234
  integrator: {type: rk4, substeps: 3}
  # Plates and markers disagree by millimetres and a few degrees in most labs: one rigid
  # transform per plate fitted to the motion (offset, free moment, and a tilt where it helps the
  # original REA's fit; refused, with the reason, beyond its limits).
  load_registration: {mode: least_squares}
  output: {dir: ../../out/new_lab/opencap_walking, name: opencap_walking}
trial:
  markers: ../../../shared/data/opencap-walking/walking1.trc
  forces: {mot: ../../../shared/data/opencap-walking/walking1_grf.mot, loads: {R_: calcn_r, L_: calcn_l}}
  lab_frame: {up: Y, forward: X}
  filter: {markers_hz: 6, forces_hz: 6, order: 4}
  window: {start: 0.031, end: 1.107}
  resample_forces: markers
