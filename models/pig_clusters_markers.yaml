# Plug-in-Gait full-body markers plus technical clusters (the shared trial stair-descent/
# markers.trc, 61 markers) on the bodies of the shipped 1BJM model (rea_1bjm.urdf: male 1.70 m
# 69 kg). Offsets in m in the body frames (X forward, Y up, Z right; each body's frame at its
# proximal joint centre). Rough starting values: measured once on that trial with rea_scale's
# landmark rules (hip centres by Harrington et al. 2007 from the ASIS and PSIS, knee and ankle
# centres half a 0.10 m / 0.07 m width medial of LKNE/LANK, elbow centre 0.035 m medial of LELB,
# wrist centre midway between LWRA and LWRB), scaled to this model's 1.70 m from an assumed
# 1.75 m subject, medians over the frames, rounded to the millimetre. rea_scale re-measures
# every offset from the subject's trial.
#  * Pelvis: LASI/RASI, LPSI/RPSI, SACR, and a three-marker cluster Pelvis1-3 over the right
#    iliac crest. The scale config uses the PSIS midpoint.
#  * Thigh: LTHI (Plug-in-Gait wand), LTHI2, LTHI3 (cluster), LKNE (lateral epicondyle). Shank:
#    LTIB, LTIB2, LTIB3, LANK (lateral malleolus). No medial markers: the scale config gives the
#    knee and ankle widths (width_m), as Plug-in-Gait's caliper measurements would.
#  * Foot: LHEE (posterior heel), LLatFoot (lateral midfoot, fifth metatarsal), LTOE (2nd
#    metatarsal head, on the heel-toe line), all on calcn (the model's one foot body). As in
#    pig_markers.yaml the toe marker is not the toe tip: the scale config sets
#    foot_landmark_weight: 0.
#  * Arm: LUA1-3 (upper-arm cluster) and LELB (lateral epicondyle) on the humerus; LLA1-3
#    (forearm cluster), LWRA / LWRB (radial / ulnar styloid) and LFIN (hand; the model's forearm
#    body carries the hand) on ulna.
#  * Trunk and head, all on torso: LFHD, RFHD, LBHD, RBHD, C7, T10, CLAV, STRN, RBAK (right
#    scapula, Plug-in-Gait's asymmetry marker), LSHO / RSHO (acromion).
model: rea_1bjm.urdf
markers:
  LFHD: {body: torso, offset: [0.136, 0.509, -0.045], group: trunk}
  RFHD: {body: torso, offset: [0.140, 0.508, 0.101], group: trunk}
  LBHD: {body: torso, offset: [-0.007, 0.516, -0.042], group: trunk}
  RBHD: {body: torso, offset: [-0.012, 0.515, 0.087], group: trunk}
  C7: {body: torso, offset: [-0.100, 0.387, 0.020], group: trunk}
  T10: {body: torso, offset: [-0.150, 0.135, 0.012], group: trunk}
  CLAV: {body: torso, offset: [0.040, 0.319, 0.015], group: trunk}
  STRN: {body: torso, offset: [0.088, 0.171, 0.008], group: trunk}
  RBAK: {body: torso, offset: [-0.162, 0.295, 0.097], group: trunk}
  RSHO: {body: torso, offset: [-0.043, 0.334, 0.218], group: trunk}
  LSHO: {body: torso, offset: [-0.045, 0.344, -0.180], group: trunk}
  RUA1: {body: humerus_r, offset: [0.015, -0.127, -0.010], group: arm}
  LUA1: {body: humerus_l, offset: [0.028, -0.120, 0.004], group: arm}
  RUA2: {body: humerus_r, offset: [-0.049, -0.131, 0.013], group: arm}
  LUA2: {body: humerus_l, offset: [-0.033, -0.130, -0.023], group: arm}
  RUA3: {body: humerus_r, offset: [-0.012, -0.176, 0.016], group: arm}
  LUA3: {body: humerus_l, offset: [0.007, -0.163, -0.023], group: arm}
  RELB: {body: humerus_r, offset: [0.000, -0.294, 0.034], group: arm}
  LELB: {body: humerus_l, offset: [-0.000, -0.298, -0.034], group: arm}
  RLA1: {body: ulna_r, offset: [0.030, -0.087, 0.031], group: arm}
  LLA1: {body: ulna_l, offset: [0.040, -0.121, -0.030], group: arm}
  RLA2: {body: ulna_r, offset: [-0.037, -0.081, 0.041], group: arm}
  LLA2: {body: ulna_l, offset: [-0.027, -0.113, -0.041], group: arm}
  RLA3: {body: ulna_r, offset: [-0.009, -0.129, 0.039], group: arm}
  LLA3: {body: ulna_l, offset: [0.005, -0.164, -0.042], group: arm}
  RWRA: {body: ulna_r, offset: [0.024, -0.259, -0.029], group: arm}
  LWRA: {body: ulna_l, offset: [0.030, -0.265, 0.023], group: arm}
  RWRB: {body: ulna_r, offset: [-0.024, -0.266, 0.029], group: arm}
  LWRB: {body: ulna_l, offset: [-0.030, -0.257, -0.023], group: arm}
  RFIN: {body: ulna_r, offset: [0.016, -0.337, 0.021], group: arm}
  LFIN: {body: ulna_l, offset: [-0.001, -0.337, -0.024], group: arm}
  RASI: {body: pelvis, offset: [-0.013, 0.009, 0.102], group: pelvis}
  LASI: {body: pelvis, offset: [-0.013, 0.009, -0.102], group: pelvis}
  SACR: {body: pelvis, offset: [-0.197, -0.003, 0.004], group: pelvis}
  RPSI: {body: pelvis, offset: [-0.194, 0.009, 0.047], group: pelvis}
  LPSI: {body: pelvis, offset: [-0.198, 0.009, -0.046], group: pelvis}
  Pelvis1: {body: pelvis, offset: [-0.057, 0.013, 0.149], group: pelvis}
  Pelvis2: {body: pelvis, offset: [-0.126, -0.003, 0.156], group: pelvis}
  Pelvis3: {body: pelvis, offset: [-0.072, -0.043, 0.174], group: pelvis}
  RTHI: {body: femur_r, offset: [0.052, -0.153, 0.088], group: thigh}
  LTHI: {body: femur_l, offset: [0.046, -0.224, -0.089], group: thigh}
  RTHI2: {body: femur_r, offset: [-0.057, -0.166, 0.089], group: thigh}
  LTHI2: {body: femur_l, offset: [-0.057, -0.240, -0.080], group: thigh}
  RTHI3: {body: femur_r, offset: [0.005, -0.232, 0.093], group: thigh}
  LTHI3: {body: femur_l, offset: [0.005, -0.305, -0.080], group: thigh}
  RKNE: {body: femur_r, offset: [0.000, -0.439, 0.049], group: thigh}
  LKNE: {body: femur_l, offset: [0.000, -0.439, -0.048], group: thigh}
  RTIB: {body: tibia_r, offset: [0.032, -0.220, 0.045], group: shank}
  LTIB: {body: tibia_l, offset: [0.011, -0.225, -0.062], group: shank}
  RTIB2: {body: tibia_r, offset: [-0.037, -0.219, 0.054], group: shank}
  LTIB2: {body: tibia_l, offset: [-0.054, -0.233, -0.044], group: shank}
  RTIB3: {body: tibia_r, offset: [-0.006, -0.270, 0.050], group: shank}
  LTIB3: {body: tibia_l, offset: [-0.015, -0.273, -0.050], group: shank}
  RANK: {body: tibia_r, offset: [0.000, -0.426, 0.034], group: shank}
  LANK: {body: tibia_l, offset: [0.000, -0.427, -0.034], group: shank}
  RHEE: {body: calcn_r, offset: [0.004, 0.021, -0.015], group: foot}
  LHEE: {body: calcn_l, offset: [0.004, 0.014, 0.009], group: foot}
  RTOE: {body: calcn_r, offset: [0.201, 0.021, -0.015], group: foot}
  LTOE: {body: calcn_l, offset: [0.200, 0.014, 0.009], group: foot}
  RLatFoot: {body: calcn_r, offset: [0.115, 0.004, 0.018], group: foot}
  LLatFoot: {body: calcn_l, offset: [0.120, 0.004, -0.027], group: foot}
