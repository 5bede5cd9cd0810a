# The enhanced REA (Mods 1-4) on one running cycle of OpenSim example subject02 (right heel
# strike 1.117 s to 1.783 s), starting from rea_scale's model and rea_ik's result.
# Run: rea_scale --config config/scale_running_subject02.yaml
#      rea_ik --config config/ik_running_subject02.yaml
#      rea_calibrate --config config/rea_running_subject02.yaml            (--mods 0: original REA)
rea:
  model: ../out/scale/subject02.urdf
  marker_set: ../out/ik/subject02_running_ik_markers_refined.yaml
  initial_motion: ../out/ik/subject02_running_ik.mot
  mods: 1234
  # Mod 1's weights are chosen by hand for the data, as the paper chose its own ("tracked
  # hindfoot markers as closely as possible without degrading the tracking of other segment
  # markers"): with its calibration weights the original REA kept this cycle's shank (12.9 vs
  # 13.8 mm) and trunk; shank 2.5 and trunk 0.5 (paper: 1.2, 0.2) bring every segment below
  # the original REA's, the hindfoot still within 1 mm of its best case.
  weights: {roles: {shank: 2.5, trunk: 0.5}}
  integrator: {type: rk4, substeps: 3}   # forces at the marker rate (60 Hz): on the step grid
  # Without Ceres's projected line search after each bounded step: the same 24.7 mm on the
  # walking cycle in 40 iterations, in 38 s instead of 88 s.
  solver: {max_iterations: 40, projected_line_search: false}
  output: {dir: ../out/rea/running, name: subject02_running}
trial:
  markers: ../../shared/data/running-subject02/subject02_running.trc
  forces:
    mot: ../../shared/data/running-subject02/subject02_running_grf.mot
    external_loads: ../../shared/data/running-subject02/External_Loads.xml
  lab_frame: {up: Y, forward: X}
  filter: {markers_hz: 8, forces_hz: 8, order: 4}
  cop_threshold_n: 20
  window: {start: 1.117, end: 1.783}
  resample_forces: markers
