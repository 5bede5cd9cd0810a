# The "new lab" default: the REA config a lab writes for its own trial, from the README alone.
# Every trial in docs/results/new-lab.md runs from this file; its copies in config/new_lab/ differ
# from it only in the files, the lab's axes and the window (a test checks that). The subject's
# mass and height go to rea_scale, which writes the model named here (from a static trial, or
# from the motion trial itself: docs/scale-without-static.md).
# Everything else is the program's defaults: Mods 1-4 with the paper's weights, the initial
# state solved first to its own convergence, the enhanced solve over a growing horizon
# (docs/algorithm.md), unmeasured stances given estimated loads, joint limits as a soft bound.
# Run: rea_calibrate --config config/new_lab.yaml   (after filling in the <...> fields)
rea:
  model: <rea_scale's subject.urdf>
  marker_set: <rea_scale's subject_markers.yaml>
  # No initial_motion: the REA solves the window's inverse kinematics itself, lower body first.
  ik_weights: {default: 1, groups: {foot: 10, pelvis: 5, shank: 3, thigh: 1.5, arm: 0.5, trunk: 0.5}}
  mods: 1234
  integrator: {type: rk4, substeps: 3}
  # Plates and markers disagree by millimetres and a few degrees in most labs: one rigid
  # transform per plate fitted to the motion (offset, free moment, and a tilt where it helps the
  # original REA's fit; refused, with the reason, beyond its limits).
  load_registration: {mode: least_squares}
  output: {dir: <output folder>, name: <trial name>}
trial:
  markers: <trial.trc>
  forces: {mot: <trial_grf.mot>, loads: auto}   # or external_loads: <ExternalLoads.xml>
  lab_frame: {up: Y, forward: X}                # the lab's vertical and walking direction
  filter: {markers_hz: 6, forces_hz: 6, order: 4}
  window: auto                                  # or {start: s, end: s}
  resample_forces: markers
