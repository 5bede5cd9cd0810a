# stair_descent_auto: config/new_lab.yaml with this trial's files, axes and window (scripts/new-lab-table.sh).
rea:
  model: ../../out/stair_descent/subject.urdf
  marker_set: ../../out/stair_descent/subject_markers.yaml
  # No initial_motion: the REA solves the window's inverse kinematics itself, lower body first.
  ik_weights: {default: 1, groups: {foot: 10, pelvis: 5, shank: 3, thigh: 1.5, arm: 0.5, trunk: 0.5}}
  mods: 1234
  integrator: {type: rk4, substeps: 3}
  # Plates and markers disagree by millimetres and a few degrees in most labs: one rigid
  # transform per plate fitted to the motion (offset, free moment, and a tilt where it helps the
  # original REA's fit; refused, with the reason, beyond its limits).
  load_registration: {mode: least_squares}
  output: {dir: ../../out/new_lab/stair_descent_auto, name: stair_descent_auto}
trial:
  markers: ../../../shared/data/stair-descent/markers.trc
  forces: {mot: ../../../shared/data/stair-descent/grf.mot, loads: auto}
  lab_frame: {up: Y, forward: X}
  filter: {markers_hz: 6, forces_hz: 6, order: 4}
  window: auto   # the default config's own: the cycle it picks is in docs/results/new-lab.md
  resample_forces: markers
