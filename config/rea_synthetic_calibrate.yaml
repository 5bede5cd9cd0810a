# The enhanced REA (Mods 1-4) on the built-in synthetic subject (scripts/demo.sh): one gait
# cycle of rea_synth's calibration trial, starting from the NOMINAL model (rea_model's de Leva
# subject); rea_synth's true model differs from it by up to 5 % in masses and inertias, 3 mm in
# centres of mass and 3 mm / 3 deg in the lower-body joints. Marker noise 1 mm per axis.
# Run: rea_model ... --out out/demo/subject_1bjm.urdf; rea_synth --rea out/demo/rea_subject ...
#      rea_calibrate --config config/rea_synthetic_calibrate.yaml
rea:
  model: ../out/demo/subject_1bjm.urdf
  marker_set: ../out/demo/rea_subject/markers.yaml
  ik_weights: {default: 1}          # no initial_motion: IK of this trial is solved here
  mods: 1234
  integrator: {type: rk4, substeps: 2}
  solver: {max_iterations: 40}
  output: {dir: ../out/demo/rea_calibrate, name: walk_calib}
trial:
  markers: ../out/demo/rea_subject/walk_calib.trc
  forces:
    mot: ../out/demo/rea_subject/walk_calib_grf.mot
    external_loads: ../out/demo/rea_subject/walk_calib_grf.xml
  window: {gait_cycle: right}
  # The loads stay at the plates' 1000 Hz (no resample_forces): rea_synth's loads are smooth,
  # so RK4 loses nothing to samples inside its steps, while sampling them onto the marker frames
  # would cost consistency (the REA with the true model, Mods 1-3, noise-free: 0.00 mm as is,
  # 0.73 mm with resample_forces: markers).
