# A Vicon full-body protocol with anatomical markers (the shared trial treadmill-step-on/
# markers.trc, 47 markers, no dots in the names) on the bodies of the shipped 1BJM model
# (rea_1bjm.urdf: male 1.70 m 69 kg). Offsets in m in the body frames (X forward, Y up, Z right;
# each body's frame at its proximal joint centre). Rough starting values: measured once on that
# trial's standing frames (0-10 s) with rea_scale's landmark rules (hip centres by Harrington
# et al. 2007 from the ASIS and PSIS, knee and ankle centres half a 0.10 m / 0.07 m width medial
# of the lateral markers, elbow and wrist centres midway between their two markers), scaled to
# this model's 1.70 m from an assumed 1.75 m subject, medians over the frames, rounded to the
# millimetre. rea_scale re-measures every offset from the subject's trial.
#  * Pelvis: LASIS/RASIS, LPSIS/RPSIS and SACR (between the PSIS): the scale config uses the
#    PSIS midpoint; SACR is tracked like any pelvis marker.
#  * Thigh: LGTRO (greater trochanter, on the femur although it sits near the hip: it rides on
#    the femur), FLTHI (front of the thigh), LLEK (lateral femoral epicondyle). Shank: LATI
#    (anterior tibia), LLM (lateral malleolus). No medial knee or ankle markers: the scale
#    config gives the widths (width_m).
#  * Foot: LHEE (posterior heel), LMT5 (fifth metatarsal head, lateral and below the heel-toe
#    line), LTOE (toe, on the heel-toe line), all on calcn (the model's one foot body).
#  * Arm: LDELT (deltoid), LLEE / LMEE (lateral / medial humeral epicondyle) on the humerus;
#    LFRM (forearm), LLW / LMW (lateral / medial wrist styloid) and LFIN (hand; the model's
#    forearm body carries the hand) on ulna.
#  * Trunk and head, all on torso (the head is rigid on it): LHEAD, RHEAD, THEAD (top), FHEAD
#    (front), C7, T10, BBAC (back, right of the spine), STRN, XYPH (xiphoid), NAVE (navel: on
#    the abdomen, moves with the trunk), LSHO / RSHO (acromion).
model: rea_1bjm.urdf
markers:
  LHEAD: {body: torso, offset: [-0.027, 0.556, -0.083], group: trunk}
  THEAD: {body: torso, offset: [-0.045, 0.615, 0.001], group: trunk}
  RHEAD: {body: torso, offset: [-0.067, 0.551, 0.077], group: trunk}
  FHEAD: {body: torso, offset: [0.021, 0.583, -0.027], group: trunk}
  C7: {body: torso, offset: [-0.124, 0.352, -0.003], group: trunk}
  T10: {body: torso, offset: [-0.112, 0.055, 0.002], group: trunk}
  SACR: {body: pelvis, offset: [-0.208, -0.027, 0.002], group: pelvis}
  NAVE: {body: torso, offset: [0.119, -0.001, -0.003], group: trunk}
  XYPH: {body: torso, offset: [0.080, 0.119, 0.006], group: trunk}
  STRN: {body: torso, offset: [-0.000, 0.303, -0.002], group: trunk}
  BBAC: {body: torso, offset: [-0.172, 0.190, 0.072], group: trunk}
  RSHO: {body: torso, offset: [-0.076, 0.316, 0.142], group: trunk}
  LSHO: {body: torso, offset: [-0.065, 0.318, -0.151], group: trunk}
  RDELT: {body: humerus_r, offset: [-0.005, -0.088, 0.043], group: arm}
  LDELT: {body: humerus_l, offset: [-0.002, -0.086, -0.039], group: arm}
  RLEE: {body: humerus_r, offset: [0.013, -0.283, 0.039], group: arm}
  LLEE: {body: humerus_l, offset: [0.031, -0.264, -0.033], group: arm}
  RMEE: {body: humerus_r, offset: [-0.013, -0.293, -0.039], group: arm}
  LMEE: {body: humerus_l, offset: [-0.031, -0.278, 0.033], group: arm}
  RFRM: {body: ulna_r, offset: [0.044, -0.094, 0.023], group: arm}
  LFRM: {body: ulna_l, offset: [0.026, -0.171, -0.008], group: arm}
  RMW: {body: ulna_r, offset: [0.027, -0.237, -0.024], group: arm}
  LMW: {body: ulna_l, offset: [0.013, -0.224, 0.032], group: arm}
  RLW: {body: ulna_r, offset: [-0.027, -0.234, 0.024], group: arm}
  LLW: {body: ulna_l, offset: [-0.013, -0.233, -0.032], group: arm}
  RFIN: {body: ulna_r, offset: [-0.006, -0.357, 0.004], group: arm}
  LFIN: {body: ulna_l, offset: [-0.003, -0.351, 0.014], group: arm}
  RASIS: {body: pelvis, offset: [-0.014, 0.025, 0.127], group: pelvis}
  LASIS: {body: pelvis, offset: [-0.014, 0.025, -0.127], group: pelvis}
  RPSIS: {body: pelvis, offset: [-0.194, 0.031, 0.039], group: pelvis}
  LPSIS: {body: pelvis, offset: [-0.193, 0.018, -0.035], group: pelvis}
  RGTRO: {body: femur_r, offset: [-0.031, -0.041, 0.091], group: thigh}
  LGTRO: {body: femur_l, offset: [-0.035, -0.048, -0.084], group: thigh}
  FRTHI: {body: femur_r, offset: [0.066, -0.148, 0.038], group: thigh}
  FLTHI: {body: femur_l, offset: [0.069, -0.296, 0.014], group: thigh}
  RLEK: {body: femur_r, offset: [0.000, -0.435, 0.044], group: thigh}
  LLEK: {body: femur_l, offset: [-0.000, -0.434, -0.043], group: thigh}
  RATI: {body: tibia_r, offset: [0.042, -0.256, 0.011], group: shank}
  LATI: {body: tibia_l, offset: [0.035, -0.133, 0.003], group: shank}
  RLM: {body: tibia_r, offset: [-0.000, -0.418, 0.029], group: shank}
  LLM: {body: tibia_l, offset: [0.000, -0.418, -0.028], group: shank}
  RHEE: {body: calcn_r, offset: [-0.008, -0.000, -0.006], group: foot}
  LHEE: {body: calcn_l, offset: [-0.013, -0.006, 0.002], group: foot}
  RTOE: {body: calcn_r, offset: [0.228, -0.000, -0.006], group: foot}
  LTOE: {body: calcn_l, offset: [0.228, -0.006, 0.002], group: foot}
  RMT5: {body: calcn_r, offset: [0.171, -0.013, 0.070], group: foot}
  LMT5: {body: calcn_l, offset: [0.170, -0.020, -0.075], group: foot}
