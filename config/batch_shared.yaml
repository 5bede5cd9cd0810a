# A batch over both shared trials (OpenSim example data in ../shared/data, never copied here):
# subject01 (treadmill walking) scaled from its static trial, IK, and the enhanced REA on one
# gait cycle with the loads registered per foot; subject02 (treadmill running) scaled, IK on
# three consecutive cycles, the enhanced REA calibrated on the first and the calibrated model
# tracking the other two (Mods 1-3). Each step's base run config is the shipped one for that
# trial; the manifest sets the subject, the files and the windows, and rea-batch wires every
# step's inputs to the previous steps' outputs.
#   scripts/rea-batch.sh config/batch_shared.yaml [--jobs 2]
# Outputs in out/batch/shared/ (<subject>/{scale,ik/<trial>,calibrate,track/<trial>},
# logs/, batch.json).
output_dir: ../out/batch/shared
subjects:
  - name: subject01
    mass_kg: 72.6
    height_m: 1.803
    sex: male
    marker_set: ../models/rea_1bjm_markers.yaml
    lab_frame: {up: Y, forward: X}
    static: ../../shared/data/walking-subject01/subject01_static.trc
    configs:
      scale: scale_walking_subject01.yaml
      ik: ik_walking_subject01.yaml
      calibrate: rea_walking_subject01_registered.yaml
    trials:
      - name: walk1
        task: walking
        trial:
          markers: ../../shared/data/walking-subject01/subject01_walk1.trc
          forces:
            mot: ../../shared/data/walking-subject01/subject01_walk1_grf.mot
            external_loads: ../../shared/data/walking-subject01/subject01_walk1_grf.xml
          window: {gait_cycle: right}
  - name: subject02
    mass_kg: 65.9
    height_m: 1.83
    sex: male
    marker_set: ../models/rea_1bjm_markers.yaml
    lab_frame: {up: Y, forward: X}
    static: ../../shared/data/running-subject02/subject02_static.trc
    configs:
      scale: scale_running_subject02.yaml
      ik: ik_running_subject02.yaml
      calibrate: rea_running_subject02.yaml
      track: rea_track_running_subject02.yaml
    calibrate: [cycle1]
    trials:
      - {name: cycle1, task: running, trial: {markers: ../../shared/data/running-subject02/subject02_running.trc, forces: {mot: ../../shared/data/running-subject02/subject02_running_grf.mot, external_loads: ../../shared/data/running-subject02/External_Loads.xml}, window: {start: 1.117, end: 1.783}}}
      - {name: cycle2, task: running, trial: {markers: ../../shared/data/running-subject02/subject02_running.trc, forces: {mot: ../../shared/data/running-subject02/subject02_running_grf.mot, external_loads: ../../shared/data/running-subject02/External_Loads.xml}, window: {start: 1.783, end: 2.483}}}
      - {name: cycle3, task: running, trial: {markers: ../../shared/data/running-subject02/subject02_running.trc, forces: {mot: ../../shared/data/running-subject02/subject02_running_grf.mot, external_loads: ../../shared/data/running-subject02/External_Loads.xml}, window: {start: 2.483, end: 3.183}}}
