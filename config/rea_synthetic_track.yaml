# The REA (Mods 1-3) on the synthetic subject's second trial (another speed and cycle length)
# with the model rea_calibrate calibrated on the first (scripts/demo.sh).
# Run: rea_calibrate --config config/rea_synthetic_calibrate.yaml
#      rea_track --config config/rea_synthetic_track.yaml
rea:
  model: ../out/demo/rea_calibrate/walk_calib_calibrated.urdf
  marker_set: ../out/demo/rea_calibrate/walk_calib_calibrated_markers.yaml
  ik_weights: {default: 1}
  mods: 123
  integrator: {type: rk4, substeps: 2}
  solver: {max_iterations: 40}
  output: {dir: ../out/demo/rea_track, name: walk_track}
trial:
  markers: ../out/demo/rea_subject/walk_track.trc
  forces:
    mot: ../out/demo/rea_subject/walk_track_grf.mot
    external_loads: ../out/demo/rea_subject/walk_track_grf.xml
  window: {gait_cycle: right}
  resample_forces: markers   # every force sample an RK4 step boundary
