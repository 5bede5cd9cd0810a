# A Plug-in-Gait-style lower-body + trunk marker set on the bodies of the shipped 1BJM model
# (rea_1bjm.urdf: male 1.70 m 69 kg). Offsets in m in the body frames (X forward, Y up,
# Z right; each body's frame at its proximal joint centre). Rough starting values for a lab
# whose subjects wear this set; rea_scale re-measures every offset from the static trial.
#  * No medial markers: the knee and ankle centres come from LKNE/RKNE and LANK/RANK moved
#    medially by half the knee and ankle widths (the scale config's width_m), so these markers
#    sit half a typical width (knee 0.10 m, ankle 0.07 m) lateral of this model's joints.
#  * No sacral marker: the pelvis frame uses the PSIS midpoint.
#  * LTOE/RTOE on the 2nd metatarsal head, at the heel marker's height (rea_scale reads the
#    heel -> toe marker line as the foot's long axis, so they are kept on the foot's midline).
#  * No arm markers: the arms keep the height-based lengths and are not tracked.
model: rea_1bjm.urdf
markers:
  LASI: {body: pelvis, offset: [0.0189, 0.0283, -0.1209], group: pelvis}
  RASI: {body: pelvis, offset: [0.0189, 0.0283, 0.1209], group: pelvis}
  LPSI: {body: pelvis, offset: [-0.1480, 0.0400, -0.0450], group: pelvis}
  RPSI: {body: pelvis, offset: [-0.1480, 0.0400, 0.0450], group: pelvis}
  LTHI: {body: femur_l, offset: [0.0050, -0.2200, -0.0700], group: thigh}
  RTHI: {body: femur_r, offset: [0.0050, -0.2200, 0.0700], group: thigh}
  LKNE: {body: femur_l, offset: [-0.0047, -0.4122, -0.0500], group: thigh}
  RKNE: {body: femur_r, offset: [-0.0047, -0.4122, 0.0500], group: thigh}
  LTIB: {body: tibia_l, offset: [0.0050, -0.2200, -0.0550], group: shank}
  RTIB: {body: tibia_r, offset: [0.0050, -0.2200, 0.0550], group: shank}
  LANK: {body: tibia_l, offset: [0.0, -0.4299, -0.0350], group: shank}
  RANK: {body: tibia_r, offset: [0.0, -0.4299, 0.0350], group: shank}
  LHEE: {body: calcn_l, offset: [-0.0189, 0.0283, 0.0], group: foot}
  RHEE: {body: calcn_r, offset: [-0.0189, 0.0283, 0.0], group: foot}
  LTOE: {body: calcn_l, offset: [0.1300, 0.0283, 0.0], group: foot}
  RTOE: {body: calcn_r, offset: [0.1300, 0.0283, 0.0], group: foot}
  C7: {body: torso, offset: [-0.0600, 0.4400, 0.0], group: trunk}
  T10: {body: torso, offset: [-0.1050, 0.2200, 0.0], group: trunk}
  CLAV: {body: torso, offset: [0.0600, 0.3800, 0.0], group: trunk}
  STRN: {body: torso, offset: [0.1000, 0.2200, 0.0], group: trunk}
  LSHO: {body: torso, offset: [-0.0283, 0.3967, -0.1417], group: trunk}
  RSHO: {body: torso, offset: [-0.0283, 0.3967, 0.1417], group: trunk}
