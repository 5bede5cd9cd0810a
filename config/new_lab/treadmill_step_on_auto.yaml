# treadmill_step_on_auto: config/new_lab.yaml with this trial's files, axes and window (scripts/new-lab-table.sh).
rea:
  model: ../../out/treadmill_step_on/subject.urdf
  marker_set: ../../out/treadmill_step_on/subject_markers.yaml
  # No initial_motion: the REA solves the window's inverse kinematics itself, lower body first.
  ik_weights: {default: 1, groups: {foot: 10, pelvis: 5, shank: 3, thigh: 1.5, arm: 0.5, trunk: 0.5}}
  mods: 1234
  integrator: {type: rk4, substeps: 3}
  # Plates and markers disagree by millimetres and a few degrees in most labs: one rigid
  # transform per plate fitted to the motion (offset, free moment, and a tilt where it helps the
  # original REA's fit; refused, with the reason, beyond its limits).
  load_registration: {mode: least_squares}
  output: {dir: ../../out/new_lab/treadmill_step_on_auto, name: treadmill_step_on_auto}
trial:
  markers: ../../../shared/data/treadmill-step-on/markers.trc
  forces: {mot: ../../../shared/data/treadmill-step-on/grf.mot, loads: {R_: calcn_r, L_: calcn_l}}
  lab_frame: {up: Y, forward: -Z}
  filter: {markers_hz: 6, forces_hz: 6, order: 4}
  window: auto   # the default config's own: the cycle it picks is in docs/results/new-lab.md
  resample_forces: markers
