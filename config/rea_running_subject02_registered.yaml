# config/rea_running_subject02.yaml with the loads registered to the markers
# (rea.load_registration: mean_residuals; see config/rea_walking_subject01_registered.yaml).
# The enhanced REA (Mods 1-4) on one running cycle of OpenSim example subject02 (right heel
# strike 1.117 s to 1.783 s), starting from rea_scale's model and rea_ik's result.
# Run: rea_scale --config config/scale_running_subject02.yaml
#      rea_ik --config config/ik_running_subject02.yaml
#      rea_calibrate --config config/rea_running_subject02_registered.yaml (--mods 0: original REA)
rea:
  model: ../out/scale/subject02.urdf
  marker_set: ../out/ik/subject02_running_ik_markers_refined.yaml
  initial_motion: ../out/ik/subject02_running_ik.mot
  mods: 1234
  integrator: {type: rk4, substeps: 3}   # forces at the marker rate (60 Hz): on the step grid
  # Without Ceres's projected line search after each bounded step: the same 24.7 mm on the
  # walking cycle in 40 iterations, in 38 s instead of 88 s.
  solver: {max_iterations: 40, projected_line_search: false}
  load_registration: {mode: mean_residuals, max_cop_mm: 30, max_free_moment_Nm: 10}
  output: {dir: ../out/rea/running_registered, name: subject02_running}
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
