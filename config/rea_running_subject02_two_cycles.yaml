# The enhanced REA (Mods 1-4) calibrating ONE model on two consecutive running cycles of OpenSim
# example subject02 (right heel strikes 1.117 -> 1.783 -> 2.483 s): each cycle has its own
# initial state, tracked curves and gains, the joint and inertial parameters are shared
# (rea/elim/run.hpp, runReaTrials). The IK of each window is solved here (no initial_motion),
# with rea_ik's weights and its refined marker offsets.
# Run: rea_scale --config config/scale_running_subject02.yaml
#      rea_ik --config config/ik_running_subject02.yaml        (the refined marker set)
#      rea_calibrate --config config/rea_running_subject02_two_cycles.yaml
#      rea_track --config config/rea_track_running_subject02.yaml   (a third cycle)
rea:
  model: ../out/scale/subject02.urdf
  marker_set: ../out/ik/subject02_running_ik_markers_refined.yaml
  ik_weights: {default: 1, groups: {foot: 10, pelvis: 5, shank: 3, thigh: 1.5, arm: 0.5, trunk: 0.5}}
  mods: 1234
  integrator: {type: rk4, substeps: 3}   # forces at the marker rate (60 Hz): on the step grid
  solver: {max_iterations: 40, projected_line_search: false}
  output: {dir: ../out/rea/running_two_cycles, name: subject02}
trials:
  - name: cycle1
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
  - name: cycle2
    trial:
      markers: ../../shared/data/running-subject02/subject02_running.trc
      forces:
        mot: ../../shared/data/running-subject02/subject02_running_grf.mot
        external_loads: ../../shared/data/running-subject02/External_Loads.xml
      lab_frame: {up: Y, forward: X}
      filter: {markers_hz: 8, forces_hz: 8, order: 4}
      cop_threshold_n: 20
      window: {start: 1.783, end: 2.483}
      resample_forces: markers
