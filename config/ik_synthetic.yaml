# Inverse kinematics of the built-in synthetic subject's walking trial (scripts/demo.sh): two
# gait cycles written by rea_synth (1 mm noise per axis), with the model rea_scale calibrated
# from the synthetic static trial. rea_synth also writes the true coordinates
# (walk_truth.mot), which rea_compare_mot compares with this run's walk_ik.mot.
# Run: rea_scale --config config/scale_synthetic.yaml
#      rea_ik --config config/ik_synthetic.yaml
ik:
  model: ../out/demo/synthetic/subject.urdf
  marker_set: ../out/demo/synthetic/subject_markers.yaml
  weights: {default: 1}
  joint_limits: true
  best_case:
    right_foot: [R.Heel, R.Midfoot.Sup, R.Midfoot.Lat, R.Toe.Tip, R.Toe.Lat, R.Toe.Med]
    left_foot: [L.Heel, L.Midfoot.Sup, L.Midfoot.Lat, L.Toe.Tip, L.Toe.Lat, L.Toe.Med]
  output: {dir: ../out/demo/synthetic/ik, name: walk}
trial:
  markers: ../out/demo/synthetic/walk.trc          # no force data: the whole trial is the window
  lab_frame: {up: Y, forward: X}
