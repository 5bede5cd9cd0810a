// de Leva 1996 segment parameters, their trunk and forearm+hand composites, and the OpenSim
// Hamner 2010 generic geometry the full-body generator scales.
#include <cmath>

#include "full_body_detail.hpp"

namespace rea::model::detail {

namespace {

// de Leva 1996 Table 4 (adjusted Zatsiorsky-Seluyanov), male. Columns: mass %, length mm,
// CM % from the first endpoint, r_sag %, r_trans %, r_long %. Reference stature 1741 mm.
// Head and upper trunk use the CERV-based rows so the trunk stacks VERT-CERV-XYPH-OMPH-MIDH;
// the shank uses the KJC-AJC row because the model's shank runs between joint centres.
const DeLevaTable kMale{
    1741.0,
    {6.94, 242.9, 50.02, 30.3, 31.5, 26.1},   // head VERT-CERV
    {15.96, 242.1, 50.66, 50.5, 32.0, 46.5},  // upper trunk CERV-XYPH
    {16.33, 215.5, 45.02, 48.2, 38.3, 46.8},  // middle trunk XYPH-OMPH
    {11.17, 145.7, 61.15, 61.5, 55.1, 58.7},  // lower trunk OMPH-MIDH
    {2.71, 281.7, 57.72, 28.5, 26.9, 15.8},   // upper arm SJC-EJC
    {1.62, 268.9, 45.74, 27.6, 26.5, 12.1},   // forearm EJC-WJC
    {0.61, 86.2, 79.00, 62.8, 51.3, 40.1},    // hand WJC-MET3
    {14.16, 422.2, 40.95, 32.9, 32.9, 14.9},  // thigh HJC-KJC
    {4.33, 440.3, 43.95, 25.1, 24.6, 10.2},   // shank KJC-AJC
    {1.37, 258.1, 44.15, 25.7, 24.5, 12.4},   // foot HEEL-TTIP
};

// de Leva 1996 Table 4, female. Reference stature 1735 mm. Head mass 6.68 % (majority of the
// transcriptions), foot r_long 13.9 %.
const DeLevaTable kFemale{
    1735.0,
    {6.68, 243.7, 48.41, 27.1, 29.5, 26.1},   // head VERT-CERV
    {15.45, 228.0, 50.50, 46.6, 31.4, 44.9},  // upper trunk CERV-XYPH
    {14.65, 205.3, 45.12, 43.3, 35.4, 41.5},  // middle trunk XYPH-OMPH
    {12.47, 181.5, 49.20, 43.3, 40.2, 44.4},  // lower trunk OMPH-MIDH
    {2.55, 275.1, 57.54, 27.8, 26.0, 14.8},   // upper arm SJC-EJC
    {1.38, 264.3, 45.59, 26.1, 25.7, 9.4},    // forearm EJC-WJC
    {0.56, 78.0, 74.74, 53.1, 45.4, 33.5},    // hand WJC-MET3
    {14.78, 368.5, 36.12, 36.9, 36.4, 16.2},  // thigh HJC-KJC
    {4.81, 438.6, 43.52, 26.7, 26.3, 9.2},    // shank KJC-AJC
    {1.29, 228.3, 40.14, 29.9, 27.9, 13.9},   // foot HEEL-TTIP
};

}  // namespace

const DeLevaTable& deLevaTable(Sex sex) { return sex == Sex::Male ? kMale : kFemale; }

double deLevaMassPercentSum(const DeLevaTable& t) {
  const double trunk = t.head.mass_pct + t.upper_trunk.mass_pct + t.mid_trunk.mass_pct + t.low_trunk.mass_pct;
  const double limb = t.upper_arm.mass_pct + t.forearm.mass_pct + t.hand.mass_pct + t.thigh.mass_pct +
                      t.shank.mass_pct + t.foot.mass_pct;
  return trunk + 2.0 * limb;
}

AxialSegment placeRow(const DeLevaRow& row, double start_mm, double direction) {
  const double L = row.length_mm;
  return {row.mass_pct, start_mm + direction * row.cm_pct / 100.0 * L, row.r_sag_pct / 100.0 * L,
          row.r_trans_pct / 100.0 * L, row.r_long_pct / 100.0 * L};
}

AxialSegment combine(const AxialSegment& a, const AxialSegment& b) {
  AxialSegment c;
  c.mass_pct = a.mass_pct + b.mass_pct;
  c.cm_mm = (a.mass_pct * a.cm_mm + b.mass_pct * b.cm_mm) / c.mass_pct;
  const double da = a.cm_mm - c.cm_mm;
  const double db = b.cm_mm - c.cm_mm;
  auto radius = [&](double ra, double rb, bool offsets) {
    const double sa = ra * ra + (offsets ? da * da : 0.0);
    const double sb = rb * rb + (offsets ? db * db : 0.0);
    return std::sqrt((a.mass_pct * sa + b.mass_pct * sb) / c.mass_pct);
  };
  c.r_sag_mm = radius(a.r_sag_mm, b.r_sag_mm, true);
  c.r_trans_mm = radius(a.r_trans_mm, b.r_trans_mm, true);
  c.r_long_mm = radius(a.r_long_mm, b.r_long_mm, false);
  return c;
}

TrunkComposites trunkComposites(const DeLevaTable& t) {
  TrunkComposites c{};
  c.omph_mm = t.low_trunk.length_mm;
  c.xyph_mm = c.omph_mm + t.mid_trunk.length_mm;
  c.cerv_mm = c.xyph_mm + t.upper_trunk.length_mm;
  c.vert_mm = c.cerv_mm + t.head.length_mm;
  // Every row's first endpoint is the upper one, so its CM lies below it (direction -1).
  c.pelvis = placeRow(t.low_trunk, c.omph_mm, -1.0);
  c.lower_torso = placeRow(t.mid_trunk, c.xyph_mm, -1.0);
  c.upper_torso = combine(placeRow(t.upper_trunk, c.cerv_mm, -1.0), placeRow(t.head, c.vert_mm, -1.0));
  c.torso = combine(c.lower_torso, c.upper_torso);
  return c;
}

AxialSegment forearmHandComposite(const DeLevaTable& t) {
  return combine(placeRow(t.forearm, 0.0, 1.0), placeRow(t.hand, t.forearm.length_mm, 1.0));
}

namespace opensim {
// OpenSim Hamner 2010 generic model (FullBodyModel_Hamner2010_v2_0.osim), right side, m.
Eigen::Vector3d hipR() { return {-0.0707, -0.0661, 0.0835}; }
// Knee: tibia origin at knee_angle_r = 0 from the SimmSpline translation functions.
Eigen::Vector3d kneeR() { return {-0.004499856517536013, -0.39582069644835033, 0.0}; }
Eigen::Vector3d ankleR() { return {0.0, -0.43, 0.0}; }
Eigen::Vector3d subtalarR() { return {-0.04877, -0.04195, 0.00792}; }
Eigen::Vector3d lumbar() { return {-0.1007, 0.0815, 0.0}; }
Eigen::Vector3d shoulderR() { return {0.003155, 0.3715, 0.17}; }
Eigen::Vector3d elbowR() { return {0.013144, -0.286273, -0.009595}; }
Eigen::Vector3d radioulnarR() { return {-0.006727, -0.013007, 0.026083}; }
Eigen::Vector3d wristInRadiusR() { return {-0.008797, -0.235841, 0.01361}; }
Eigen::Vector3d wristInUlnaR() { return radioulnarR() + wristInRadiusR(); }
// Generic heel marker: subject02's scaled heel (-0.022, 0.022, 0) divided by its calcn scale
// factor 1.1 (OpenSim Hamner subject02_scaled vs generic mtp_r offset, 0.19668 / 0.1788).
Eigen::Vector3d heelR() { return {-0.02, 0.02, 0.0}; }
// Joint axes (unit, right side), OpenSim Hamner 2010 generic model.
Eigen::Vector3d ankleAxisR() { return {-0.10501355, -0.17402245, 0.97912632}; }
Eigen::Vector3d subtalarAxisR() { return {0.78717961, 0.60474746, -0.12094949}; }
Eigen::Vector3d elbowAxisR() { return {0.22604696, 0.022269, 0.97386183}; }
// Body COMs, OpenSim Hamner 2010 generic model; forearm+hand and foot are the parallel-axis
// composites (ulna+radius+hand in the ulna frame, calcn+toes in the calcn frame) at q = 0.
Eigen::Vector3d pelvisCom() { return {-0.0707, 0.0, 0.0}; }
Eigen::Vector3d torsoCom() { return {-0.03, 0.32, 0.0}; }
Eigen::Vector3d femurCom() { return {0.0, -0.17, 0.0}; }
Eigen::Vector3d tibiaCom() { return {0.0, -0.1867, 0.0}; }
Eigen::Vector3d humerusCom() { return {0.0, -0.164502, 0.0}; }
Eigen::Vector3d forearmHandCom() { return {-0.0067, -0.1790, 0.0203}; }
Eigen::Vector3d footCom() { return {0.1167, 0.0262, -0.0024}; }
// Talus 0.1 kg of talus + calcn + toes = 0.1 + 1.25 + 0.2166 kg (OpenSim Hamner 2010 generic).
double talusFootMassFraction() { return 0.1 / (0.1 + 1.25 + 0.2166); }
}  // namespace opensim

namespace {

// Scale factors of one limb from its segment lengths (m).
LimbScales limbScales(double thigh_m, double shank_m, double upper_arm_m, double forearm_m, double foot_m) {
  LimbScales l{};
  l.thigh_m = thigh_m;
  l.shank_m = shank_m;
  l.upper_arm_m = upper_arm_m;
  l.forearm_m = forearm_m;
  l.foot_m = foot_m;
  l.thigh = thigh_m / opensim::kneeR().norm();
  l.shank = shank_m / opensim::ankleR().norm();
  l.upper_arm = upper_arm_m / opensim::elbowR().norm();
  l.forearm = forearm_m / opensim::wristInUlnaR().norm();
  // The generic model has no heel-to-toe-tip landmark pair (its Toe.Tip marker sits near the
  // MTP joint), so its foot is taken to be the de Leva male foot of a 1.80 m stature.
  const double opensim_foot_m = kMale.foot.length_mm * opensim::kReferenceHeight / kMale.stature_mm;
  l.foot = foot_m / opensim_foot_m;
  return l;
}

LimbScales measuredLimb(const LimbScales& nominal, const SideMeasurements& m) {
  return limbScales(m.thigh_m.value_or(nominal.thigh_m), m.shank_m.value_or(nominal.shank_m),
                    m.upper_arm_m.value_or(nominal.upper_arm_m), m.forearm_m.value_or(nominal.forearm_m),
                    m.foot_m.value_or(nominal.foot_m));
}

}  // namespace

SubjectScales subjectScales(const SubjectSpec& subject) {
  const DeLevaTable& t = deLevaTable(subject.sex);
  SubjectScales s{};
  s.height_scale = subject.height_m / opensim::kReferenceHeight;
  s.metres_per_ref_mm = subject.height_m / t.stature_mm;
  const double k = s.metres_per_ref_mm;
  const LimbScales nominal = limbScales(t.thigh.length_mm * k, t.shank.length_mm * k, t.upper_arm.length_mm * k,
                                        t.forearm.length_mm * k, t.foot.length_mm * k);
  s.right = measuredLimb(nominal, subject.measured.right);
  s.left = measuredLimb(nominal, subject.measured.left);
  return s;
}

}  // namespace rea::model::detail
