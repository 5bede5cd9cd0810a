# The OpenCap validation-session motion-capture protocol (Uhlrich et al. 2023; the shared trial
# opencap-walking/walking1.trc, 51 markers) on the bodies of the shipped 1BJM model
# (rea_1bjm.urdf: male 1.70 m 69 kg). Offsets in m in the body frames (X forward, Y up, Z right;
# each body's frame at its proximal joint centre). Rough starting values: measured once on that
# trial with rea_scale's landmark rules (hip centres from R_HJC/L_HJC, knee and ankle centres
# half a 0.10 m / 0.07 m width medial of r_knee / r_ankle, elbow and wrist centres midway between
# their two markers), scaled to this model's 1.70 m, medians over the frames, rounded to the
# millimetre; the trunk markers set by hand (the walking trunk leans forward of the pelvis).
# rea_scale re-measures every offset from the subject's trial.
#  * No medial knee or ankle markers (removed after the lab's static trial): r_knee and r_ankle
#    are the lateral epicondyle and malleolus; the scale config gives the widths (width_m).
#  * Thigh and shank clusters: five markers on the right thigh (r_thigh1-5), four on the left
#    (L_thigh1-4); four on the right shank (r_shank_antsup, r_sh2-4), three on the left
#    (L_shank_antsup, L_sh2-3). The two sides are not mirror images.
#  * Foot: r_calc (posterior heel), r_5meta (lateral, fifth metatarsal head, below the heel-toe
#    line), r_toe (tip of the shoe, on the heel-toe line), all on calcn (the model's one foot
#    body). rea_scale's foot landmarks: heel r_calc, toe r_toe.
#  * R_HJC / L_HJC and R_HJC_reg / L_HJC_reg are virtual points the lab computed from the
#    pelvis markers (each stays within 2 mm of rigid with r.ASIS, L.ASIS, r.PSIS, L.PSIS over
#    the trial): not in this set, because tracking them would count the pelvis markers twice.
#    The scale config uses R_HJC / L_HJC as the hip centres (hip_r: {marker: R_HJC}); the _reg
#    pair (a regression 40-45 mm from them) is left unused and listed so in the report.
#  * Elbow and wrist: lateral and medial epicondyle (R_elbow_lat / R_elbow_med, on the humerus)
#    and radial and ulnar styloid (R_wrist_radius / R_wrist_ulna, on the forearm+hand body ulna).
#  * Trunk: C7, R_Shoulder / L_Shoulder (acromion), R_Sternum / L_Sternum (either side of the
#    sternum, upper chest), all on torso.
model: rea_1bjm.urdf
markers:
  r.ASIS: {body: pelvis, offset: [0.000, 0.047, 0.115], group: pelvis}
  L.ASIS: {body: pelvis, offset: [0.000, 0.047, -0.118], group: pelvis}
  r.PSIS: {body: pelvis, offset: [-0.167, 0.044, 0.053], group: pelvis}
  L.PSIS: {body: pelvis, offset: [-0.170, 0.050, -0.049], group: pelvis}
  C7: {body: torso, offset: [-0.080, 0.440, 0.000], group: trunk}
  R_Shoulder: {body: torso, offset: [-0.030, 0.400, 0.155], group: trunk}
  L_Shoulder: {body: torso, offset: [-0.030, 0.400, -0.155], group: trunk}
  R_Sternum: {body: torso, offset: [0.080, 0.360, 0.030], group: trunk}
  L_Sternum: {body: torso, offset: [0.080, 0.360, -0.030], group: trunk}
  r_knee: {body: femur_r, offset: [0.000, -0.389, 0.046], group: thigh}
  r_thigh1: {body: femur_r, offset: [0.064, -0.096, 0.062], group: thigh}
  r_thigh2: {body: femur_r, offset: [0.072, -0.197, 0.055], group: thigh}
  r_thigh3: {body: femur_r, offset: [0.022, -0.222, 0.082], group: thigh}
  r_thigh4: {body: femur_r, offset: [-0.038, -0.106, 0.068], group: thigh}
  r_thigh5: {body: femur_r, offset: [-0.027, -0.209, 0.066], group: thigh}
  r_shank_antsup: {body: tibia_r, offset: [0.039, -0.079, 0.040], group: shank}
  r_sh2: {body: tibia_r, offset: [0.033, -0.179, 0.066], group: shank}
  r_sh3: {body: tibia_r, offset: [-0.018, -0.066, 0.077], group: shank}
  r_sh4: {body: tibia_r, offset: [-0.040, -0.169, 0.086], group: shank}
  r_ankle: {body: tibia_r, offset: [0.000, -0.391, 0.032], group: shank}
  r_calc: {body: calcn_r, offset: [-0.027, -0.002, -0.014], group: foot}
  r_5meta: {body: calcn_r, offset: [0.160, -0.033, 0.047], group: foot}
  r_toe: {body: calcn_r, offset: [0.207, -0.002, -0.014], group: foot}
  L_knee: {body: femur_l, offset: [-0.000, -0.394, -0.046], group: thigh}
  L_thigh1: {body: femur_l, offset: [0.069, -0.127, -0.073], group: thigh}
  L_thigh2: {body: femur_l, offset: [0.078, -0.255, -0.054], group: thigh}
  L_thigh3: {body: femur_l, offset: [-0.031, -0.137, -0.086], group: thigh}
  L_thigh4: {body: femur_l, offset: [-0.025, -0.261, -0.072], group: thigh}
  L_shank_antsup: {body: tibia_l, offset: [0.008, -0.078, -0.070], group: shank}
  L_sh2: {body: tibia_l, offset: [-0.074, -0.079, -0.059], group: shank}
  L_sh3: {body: tibia_l, offset: [-0.060, -0.190, -0.058], group: shank}
  L_ankle: {body: tibia_l, offset: [0.000, -0.389, -0.032], group: shank}
  L_calc: {body: calcn_l, offset: [-0.025, -0.007, 0.021], group: foot}
  L_5meta: {body: calcn_l, offset: [0.157, -0.034, -0.041], group: foot}
  L_toe: {body: calcn_l, offset: [0.205, -0.007, 0.021], group: foot}
  R_humerus: {body: humerus_r, offset: [0.005, -0.114, 0.026], group: arm}
  R_elbow_med: {body: humerus_r, offset: [-0.004, -0.306, -0.039], group: arm}
  R_elbow_lat: {body: humerus_r, offset: [0.004, -0.296, 0.039], group: arm}
  R_forearm: {body: ulna_r, offset: [0.008, -0.165, 0.019], group: arm}
  R_wrist_radius: {body: ulna_r, offset: [0.018, -0.250, -0.011], group: arm}
  R_wrist_ulna: {body: ulna_r, offset: [-0.018, -0.239, 0.011], group: arm}
  L_humerus: {body: humerus_l, offset: [-0.030, -0.082, -0.046], group: arm}
  L_elbow_med: {body: humerus_l, offset: [-0.005, -0.295, 0.038], group: arm}
  L_elbow_lat: {body: humerus_l, offset: [0.005, -0.288, -0.038], group: arm}
  L_forearm: {body: ulna_l, offset: [0.025, -0.079, -0.036], group: arm}
  L_wrist_radius: {body: ulna_l, offset: [0.018, -0.237, 0.007], group: arm}
  L_wrist_ulna: {body: ulna_l, offset: [-0.018, -0.235, -0.007], group: arm}
