# rea_track (Mods 1-3) on a third running cycle of subject02 (right heel strikes 2.483 -> 3.183 s)
# with the model rea_calibrate calibrated on the two cycles before it
# (config/rea_running_subject02_two_cycles.yaml). IK of the window is solved here.
# Run: rea_track --config config/rea_track_running_subject02.yaml
rea:
  model: ../out/rea/running_two_cycles/subject02_calibrated.urdf
  marker_set: ../out/rea/running_two_cycles/subject02_calibrated_markers.yaml
  ik_weights: {default: 1, groups: {foot: 10, pelvis: 5, shank: 3, thigh: 1.5, arm: 0.5, trunk: 0.5}}
  mods: 123
  integrator: {type: rk4, substeps: 3}
  solver: {max_iterations: 40, projected_line_search: false}
  output: {dir: ../out/rea/running_track, name: subject02_cycle3}
trial:
  markers: ../../shared/data/running-subject02/subject02_running.trc
  forces:
    mot: ../../shared/data/running-subject02/subject02_running_grf.mot
    external_loads: ../../shared/data/running-subject02/External_Loads.xml
  lab_frame: {up: Y, forward: X}
  filter: {markers_hz: 8, forces_hz: 8, order: 4}
  cop_threshold_n: 20
  window: {start: 2.483, end: 3.183}
  resample_forces: markers
