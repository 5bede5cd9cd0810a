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
  # The loads stay at the plates' 1000 Hz (no resample_forces): rea_synth's loads are smooth,
  # so RK4 loses nothing to samples inside its steps, while sampling them onto the marker frames
  # would cost consistency (the REA with the true model, Mods 1-3, noise-free: 0.00 mm as is,
  # 0.73 mm with resample_forces: markers).
