// Full-body model generator: structure, anthropometry and marker set of the generated URDF
// and YAML, checked through urdfdom / yaml-cpp parses of the text (not through the
// generator's own data structures) wherever the information is in the files.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <urdf_parser/urdf_parser.h>
#include <yaml-cpp/yaml.h>

#include "rea/model/full_body_generator.hpp"
#include "rea/model/urdf_loader.hpp"

namespace {

using namespace rea::model;
using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;

Vector3d toEigen(const urdf::Vector3& v) { return {v.x, v.y, v.z}; }

SubjectSpec spec(BackModel back, Sex sex = Sex::Male, double height = 1.70, double mass = 69.0) {
  SubjectSpec s;
  s.height_m = height;
  s.mass_kg = mass;
  s.sex = sex;
  s.back = back;
  return s;
}

urdf::ModelInterfaceSharedPtr parse(const SubjectSpec& s) {
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(generateFullBodyUrdf(s));
  if (!model) throw std::runtime_error("urdfdom rejected the generated URDF");
  return model;
}

Vector3d origin(const urdf::ModelInterface& m, const std::string& joint) {
  return toEigen(m.getJoint(joint)->parent_to_joint_origin_transform.position);
}
Vector3d axis(const urdf::ModelInterface& m, const std::string& joint) { return toEigen(m.getJoint(joint)->axis); }
Vector3d com(const urdf::ModelInterface& m, const std::string& link) {
  return toEigen(m.getLink(link)->inertial->origin.position);
}
double mass(const urdf::ModelInterface& m, const std::string& link) { return m.getLink(link)->inertial->mass; }

const std::vector<BackModel> kBacks{BackModel::OneJoint, BackModel::TwoJointDependent, BackModel::TwoJointIndependent};
const std::vector<Sex> kSexes{Sex::Male, Sex::Female};

// de Leva 1996 Table 4 reference data used as expected values.
struct Expected {
  double stature_mm, thigh_mm, shank_mm, upper_arm_mm, forearm_mm, foot_mm;
};
Expected deLeva(Sex sex) {
  // de Leva 1996 Table 4: stature; thigh HJC-KJC, shank KJC-AJC, upper arm SJC-EJC,
  // forearm EJC-WJC, foot HEEL-TTIP (mm).
  return sex == Sex::Male ? Expected{1741, 422.2, 440.3, 281.7, 268.9, 258.1}
                          : Expected{1735, 368.5, 438.6, 275.1, 264.3, 228.3};
}

// ---------------------------------------------------------------------------- structure

TEST(ModelGenerator, MovableJointCountsPerBackModel) {
  const std::map<BackModel, std::pair<int, int>> expected{{BackModel::OneJoint, {29, 0}},
                                                          {BackModel::TwoJointDependent, {32, 3}},
                                                          {BackModel::TwoJointIndependent, {32, 0}}};
  for (const auto& [back, counts] : expected) {
    const auto m = parse(spec(back));
    int movable = 0, mimic = 0;
    for (const auto& [name, joint] : m->joints_) {
      if (joint->type == urdf::Joint::REVOLUTE || joint->type == urdf::Joint::PRISMATIC) ++movable;
      if (joint->mimic) ++mimic;
      ASSERT_TRUE(joint->limits) << name;
      EXPECT_LT(joint->limits->lower, joint->limits->upper) << name;
    }
    EXPECT_EQ(movable, counts.first) << toString(back);
    EXPECT_EQ(mimic, counts.second) << toString(back);
  }
}

TEST(ModelGenerator, DependentBackMimicsLumbarJoints) {
  const auto m = parse(spec(BackModel::TwoJointDependent));
  for (const char* dof : {"extension", "bending", "rotation"}) {
    const auto joint = m->getJoint(std::string("thoracic_") + dof);
    ASSERT_TRUE(joint && joint->mimic) << dof;
    EXPECT_EQ(joint->mimic->joint_name, std::string("lumbar_") + dof);
    EXPECT_DOUBLE_EQ(joint->mimic->multiplier, 1.0);
    EXPECT_DOUBLE_EQ(joint->mimic->offset, 0.0);
  }
  EXPECT_FALSE(parse(spec(BackModel::TwoJointIndependent))->getJoint("thoracic_extension")->mimic);
}

TEST(ModelGenerator, LinksAreOpenSimBodiesPlusMasslessIntermediates) {
  const std::vector<std::string> bodies{"pelvis",  "femur_r", "tibia_r", "talus_r",   "calcn_r", "femur_l",   "tibia_l",
                                        "talus_l", "calcn_l", "torso",   "humerus_r", "ulna_r",  "humerus_l", "ulna_l"};
  for (BackModel back : kBacks) {
    const auto m = parse(spec(back));
    const bool split = back != BackModel::OneJoint;
    int massive = 0;
    for (const auto& [name, link] : m->links_) {
      if (link->inertial) ++massive;
    }
    EXPECT_EQ(massive, split ? 15 : 14) << toString(back);
    // ground + 5 pelvis + 2 per hip, shoulder and back joint.
    EXPECT_EQ(m->links_.size(), std::size_t(1 + massive + 5 + 8 + (split ? 4 : 2))) << toString(back);
    EXPECT_EQ(m->getRoot()->name, "ground");
    EXPECT_FALSE(m->getRoot()->inertial);
    for (const std::string& b : bodies) EXPECT_TRUE(m->getLink(b) && m->getLink(b)->inertial) << b;
    EXPECT_EQ(split, m->getLink("lower_torso") != nullptr);
    EXPECT_FALSE(m->getLink("hip_r_flexion_link")->inertial);
    EXPECT_FALSE(m->getLink("pelvis_tx_link")->inertial);
  }
}

TEST(ModelGenerator, PelvisChainIsOpenSimGroundPelvisAtTheOrigin) {
  const auto m = parse(spec(BackModel::OneJoint));
  const std::vector<std::pair<std::string, Vector3d>> chain{
      {"pelvis_tx", Vector3d::UnitX()},   {"pelvis_ty", Vector3d::UnitY()},   {"pelvis_tz", Vector3d::UnitZ()},
      {"pelvis_tilt", Vector3d::UnitZ()}, {"pelvis_list", Vector3d::UnitX()}, {"pelvis_rotation", Vector3d::UnitY()}};
  std::string parent = "ground";
  for (std::size_t i = 0; i < chain.size(); ++i) {
    const auto joint = m->getJoint(chain[i].first);
    ASSERT_TRUE(joint) << chain[i].first;
    EXPECT_EQ(joint->type, i < 3 ? urdf::Joint::PRISMATIC : urdf::Joint::REVOLUTE);
    EXPECT_EQ(joint->parent_link_name, parent);
    EXPECT_EQ(origin(*m, chain[i].first).norm(), 0.0);
    EXPECT_EQ(axis(*m, chain[i].first), chain[i].second) << chain[i].first;
    parent = joint->child_link_name;
  }
  EXPECT_EQ(parent, "pelvis");
  EXPECT_DOUBLE_EQ(m->getJoint("pelvis_tx")->limits->upper, 10.0);
}

TEST(ModelGenerator, BallJointsAreZXYChainsWithOpenSimNames) {
  const auto m = parse(spec(BackModel::TwoJointIndependent));
  struct Triple {
    std::vector<std::string> joints;
    double sign;
  };
  const std::vector<Triple> triples{{{"hip_flexion_r", "hip_adduction_r", "hip_rotation_r"}, 1},
                                    {{"hip_flexion_l", "hip_adduction_l", "hip_rotation_l"}, -1},
                                    {{"arm_flex_r", "arm_add_r", "arm_rot_r"}, 1},
                                    {{"arm_flex_l", "arm_add_l", "arm_rot_l"}, -1},
                                    {{"lumbar_extension", "lumbar_bending", "lumbar_rotation"}, 1},
                                    {{"thoracic_extension", "thoracic_bending", "thoracic_rotation"}, 1}};
  for (const Triple& t : triples) {
    EXPECT_EQ(axis(*m, t.joints[0]), Vector3d::UnitZ()) << t.joints[0];
    EXPECT_EQ(axis(*m, t.joints[1]), t.sign * Vector3d::UnitX()) << t.joints[1];
    EXPECT_EQ(axis(*m, t.joints[2]), t.sign * Vector3d::UnitY()) << t.joints[2];
    EXPECT_GT(origin(*m, t.joints[0]).norm(), 0.0);
    EXPECT_EQ(origin(*m, t.joints[1]).norm(), 0.0);
    EXPECT_EQ(origin(*m, t.joints[2]).norm(), 0.0);
    EXPECT_EQ(m->getJoint(t.joints[1])->parent_link_name, m->getJoint(t.joints[0])->child_link_name);
    EXPECT_EQ(m->getJoint(t.joints[2])->parent_link_name, m->getJoint(t.joints[1])->child_link_name);
  }
  for (const char* pin : {"knee_angle_r", "knee_angle_l"}) EXPECT_EQ(axis(*m, pin), Vector3d::UnitZ());
  EXPECT_EQ(m->getJoint("arm_rot_r")->child_link_name, "humerus_r");
  EXPECT_EQ(m->getJoint("arm_flex_r")->parent_link_name, "torso");
  EXPECT_EQ(m->getJoint("elbow_flex_l")->child_link_name, "ulna_l");
}

TEST(ModelGenerator, ProjectLoaderAcceptsEveryVariant) {
  for (BackModel back : kBacks) {
    const Model model = loadUrdfString(generateFullBodyUrdf(spec(back)), toString(back));
    EXPECT_EQ(model.nv(), back == BackModel::OneJoint ? 29 : 32) << toString(back);
    EXPECT_EQ(model.couplings.size(), back == BackModel::TwoJointDependent ? 3u : 0u);
    EXPECT_NEAR(model.totalMass(), 69.0, 69.0 * 1e-9);
  }
}

// ---------------------------------------------------------------------------- inertia

TEST(ModelGenerator, TotalMassEqualsSubjectMass) {
  for (BackModel back : kBacks) {
    for (Sex sex : kSexes) {
      for (double mass_kg : {10.0, 48.3, 69.0, 123.456, 250.0}) {
        const auto m = parse(spec(back, sex, 1.62, mass_kg));
        double total = 0.0;
        for (const auto& [name, link] : m->links_) total += link->inertial ? link->inertial->mass : 0.0;
        EXPECT_NEAR(total, mass_kg, mass_kg * 1e-9) << toString(back) << " " << toString(sex);
      }
    }
  }
}

TEST(ModelGenerator, InertiasArePositiveAndSatisfyTriangleInequalities) {
  for (BackModel back : kBacks) {
    for (Sex sex : kSexes) {
      const auto m = parse(spec(back, sex));
      for (const auto& [name, link] : m->links_) {
        if (!link->inertial) continue;
        const urdf::Inertial& I = *link->inertial;
        EXPECT_GT(I.mass, 0.0) << name;
        EXPECT_GT(I.ixx, 0.0) << name;
        EXPECT_GT(I.iyy, 0.0) << name;
        EXPECT_GT(I.izz, 0.0) << name;
        EXPECT_EQ(I.ixy, 0.0);
        EXPECT_EQ(I.ixz, 0.0);
        EXPECT_EQ(I.iyz, 0.0);
        EXPECT_GE(I.ixx + I.iyy, I.izz) << name;
        EXPECT_GE(I.iyy + I.izz, I.ixx) << name;
        EXPECT_GE(I.izz + I.ixx, I.iyy) << name;
      }
    }
  }
}

TEST(ModelGenerator, MassFractionsAndCompositesMatchDeLeva) {
  // Composites of de Leva 1996 Table 4 rows (mass %, CM mm above MIDH at reference stature):
  // pelvis ~ LPT 11.17 % / 56.6 mm; torso = MPT+UPT+head 39.23 % / 433.7 mm (male).
  const double H = 1.70, M = 69.0;
  const double mm = H / 1741.0;  // one reference-subject millimetre, in subject metres
  const auto m = parse(spec(BackModel::OneJoint, Sex::Male, H, M));
  const Vector3d hip_r = origin(*m, "hip_flexion_r");
  const Vector3d lumbar = origin(*m, "lumbar_extension");
  EXPECT_NEAR(mass(*m, "pelvis") / M, 0.1117, 1e-9);
  EXPECT_NEAR(mass(*m, "torso") / M, 0.3923, 1e-9);
  EXPECT_NEAR(mass(*m, "femur_r") / M, 0.1416, 1e-9);
  EXPECT_NEAR((mass(*m, "talus_r") + mass(*m, "calcn_r")) / M, 0.0137, 1e-9);
  EXPECT_NEAR(mass(*m, "ulna_r") / M, 0.0223, 1e-9);
  EXPECT_NEAR((com(*m, "pelvis").y() - hip_r.y()) / mm, 56.6, 0.1);
  EXPECT_NEAR((com(*m, "torso").y() + lumbar.y() - hip_r.y()) / mm, 433.7, 0.1);
  // Forearm + hand: CM at 67.51 % of EJC-WJC; radii 43.9 / 42.9 / 12.3 % (sag/trans/long).
  const auto d = describeFullBody(spec(BackModel::OneJoint, Sex::Male, H, M));
  const Vector3d wrist = d.landmarks.at("wrist_r").position;
  EXPECT_NEAR(com(*m, "ulna_r").dot(wrist.normalized()) / wrist.norm(), 0.6751, 1e-4);
  const double m_fh = mass(*m, "ulna_r");
  const auto ulna = m->getLink("ulna_r")->inertial;
  EXPECT_NEAR(std::sqrt(ulna->ixx / m_fh) / wrist.norm(), 0.439, 1e-3);
  EXPECT_NEAR(std::sqrt(ulna->izz / m_fh) / wrist.norm(), 0.429, 1e-3);
  EXPECT_NEAR(std::sqrt(ulna->iyy / m_fh) / wrist.norm(), 0.123, 1e-3);
  // Thigh: CM 40.95 % from HJC along the thigh, Ixx = m (0.329 L)^2, Iyy = m (0.149 L)^2.
  const Vector3d knee = origin(*m, "knee_angle_r");
  EXPECT_NEAR(com(*m, "femur_r").dot(knee.normalized()) / knee.norm(), 0.4095, 1e-9);
  const auto femur = m->getLink("femur_r")->inertial;
  EXPECT_NEAR(femur->ixx, femur->mass * std::pow(0.329 * knee.norm(), 2), 1e-12);
  EXPECT_NEAR(femur->iyy, femur->mass * std::pow(0.149 * knee.norm(), 2), 1e-12);
}

TEST(ModelGenerator, FootLongAxisIsXWithDeLevaCentreOfMass) {
  const auto d = describeFullBody(spec(BackModel::OneJoint, Sex::Female, 1.65, 60.0));
  const auto m = parse(spec(BackModel::OneJoint, Sex::Female, 1.65, 60.0));
  const Vector3d heel = d.landmarks.at("heel_r").position;
  const Vector3d toe = d.landmarks.at("toe_tip_r").position;
  const double L = (toe - heel).norm();
  // de Leva 1996 Table 4, female foot: CM 40.14 % from HEEL; r_sag 29.9, r_trans 27.9, r_long 13.9 %.
  EXPECT_NEAR((com(*m, "calcn_r").x() - heel.x()) / L, 0.4014, 1e-9);
  const auto foot = m->getLink("calcn_r")->inertial;
  EXPECT_NEAR(foot->ixx, foot->mass * std::pow(0.139 * L, 2), 1e-12);
  EXPECT_NEAR(foot->iyy, foot->mass * std::pow(0.279 * L, 2), 1e-12);
  EXPECT_NEAR(foot->izz, foot->mass * std::pow(0.299 * L, 2), 1e-12);
}

TEST(ModelGenerator, SplitBackPreservesTheOneJointTorso) {
  // At q = 0 lower_torso + torso must equal the 1BJM torso: same mass, COM and shoulders.
  for (Sex sex : kSexes) {
    const auto one = parse(spec(BackModel::OneJoint, sex));
    const auto two = parse(spec(BackModel::TwoJointIndependent, sex));
    const Vector3d thoracic = origin(*two, "thoracic_extension");
    EXPECT_GT(thoracic.y(), 0.1);
    const double m_low = mass(*two, "lower_torso"), m_up = mass(*two, "torso");
    EXPECT_NEAR(m_low + m_up, mass(*one, "torso"), 1e-9);
    const Vector3d c2 = (m_low * com(*two, "lower_torso") + m_up * (com(*two, "torso") + thoracic)) / (m_low + m_up);
    EXPECT_LT((c2 - com(*one, "torso")).norm(), 1e-9);
    EXPECT_LT((origin(*two, "arm_flex_r") + thoracic - origin(*one, "arm_flex_r")).norm(), 1e-9);
    EXPECT_EQ(origin(*two, "lumbar_extension"), origin(*one, "lumbar_extension"));
  }
}

// ---------------------------------------------------------------------------- geometry

TEST(ModelGenerator, SegmentLengthsAreDeLevaScaledToHeight) {
  for (Sex sex : kSexes) {
    for (double H : {1.50, 1.70, 1.93}) {
      const Expected e = deLeva(sex);
      const double k = H / e.stature_mm;
      const auto m = parse(spec(BackModel::OneJoint, sex, H, 70.0));
      const auto d = describeFullBody(spec(BackModel::OneJoint, sex, H, 70.0));
      const double tol = 1e-9;
      EXPECT_NEAR(origin(*m, "knee_angle_r").norm() / (e.thigh_mm * k), 1.0, tol);
      EXPECT_NEAR(origin(*m, "ankle_angle_l").norm() / (e.shank_mm * k), 1.0, tol);
      EXPECT_NEAR(origin(*m, "elbow_flex_r").norm() / (e.upper_arm_mm * k), 1.0, tol);
      EXPECT_NEAR(d.landmarks.at("wrist_l").position.norm() / (e.forearm_mm * k), 1.0, tol);
      const Vector3d foot = d.landmarks.at("toe_tip_r").position - d.landmarks.at("heel_r").position;
      EXPECT_NEAR(foot.norm() / (e.foot_mm * k), 1.0, tol);
      EXPECT_NEAR(d.segment_lengths.at("thigh") / (e.thigh_mm * k), 1.0, tol);
    }
  }
}

TEST(ModelGenerator, TrunkOffsetsScaleWithHeightOverOpenSimReference) {
  // OpenSim Hamner 2010 generic hip_r (-0.0707, -0.0661, 0.0835) and back (-0.1007, 0.0815, 0)
  // for a 1.80 m reference.
  const double H = 1.62;
  const auto m = parse(spec(BackModel::OneJoint, Sex::Female, H, 55.0));
  EXPECT_LT((origin(*m, "hip_flexion_r") - H / 1.80 * Vector3d(-0.0707, -0.0661, 0.0835)).norm(), 1e-11);
  EXPECT_LT((origin(*m, "lumbar_extension") - H / 1.80 * Vector3d(-0.1007, 0.0815, 0)).norm(), 1e-11);
}

TEST(ModelGenerator, StandingHeightIsPlausible) {
  // Vertex above the calcn origin at q = 0: legs from OpenSim geometry, trunk from de Leva, so
  // only approximately the stature.
  for (Sex sex : kSexes) {
    const double H = 1.70;
    const auto m = parse(spec(BackModel::OneJoint, sex, H, 65.0));
    const auto d = describeFullBody(spec(BackModel::OneJoint, sex, H, 65.0));
    const double foot_y = origin(*m, "hip_flexion_r").y() + origin(*m, "knee_angle_r").y() +
                          origin(*m, "ankle_angle_r").y() + origin(*m, "subtalar_angle_r").y();
    const double head_y = origin(*m, "lumbar_extension").y() + d.landmarks.at("vertex").position.y();
    EXPECT_NEAR((head_y - foot_y) / H, 1.0, 0.05) << toString(sex);
  }
}

TEST(ModelGenerator, LeftSideMirrorsRightSide) {
  for (BackModel back : kBacks) {
    const auto m = parse(spec(back, Sex::Female, 1.77, 80.0));
    const Vector3d mirror(1, 1, -1);
    int joints = 0, links = 0;
    for (const auto& [name, joint] : m->joints_) {
      if (name.size() < 2 || name.substr(name.size() - 2) != "_r") continue;
      const std::string left = name.substr(0, name.size() - 2) + "_l";
      ASSERT_TRUE(m->getJoint(left)) << left;
      EXPECT_LT((origin(*m, left) - origin(*m, name).cwiseProduct(mirror)).norm(), 1e-12) << name;
      const Vector3d a = axis(*m, name), b = axis(*m, left);
      // Left axes are mirrored (z negated), then negated where needed so +q keeps its meaning.
      const bool same = (b - a.cwiseProduct(mirror)).norm() < 1e-12;
      const bool flipped = (b + a.cwiseProduct(mirror)).norm() < 1e-12;
      EXPECT_TRUE(same || flipped) << name;
      ++joints;
    }
    for (const auto& [name, link] : m->links_) {
      if (!link->inertial || name.substr(name.size() - 2) != "_r") continue;
      const std::string left = name.substr(0, name.size() - 2) + "_l";
      EXPECT_LT((com(*m, left) - com(*m, name).cwiseProduct(mirror)).norm(), 1e-12) << name;
      EXPECT_EQ(mass(*m, left), mass(*m, name));
      ++links;
    }
    EXPECT_EQ(joints, 10);  // hip x3, knee, ankle, subtalar, arm x3, elbow
    EXPECT_EQ(links, 6);
    for (const char* body : {"pelvis", "torso"}) EXPECT_EQ(com(*m, body).z(), 0.0) << body;
  }
}

TEST(ModelGenerator, AnkleAndSubtalarAxesAreNonOrthogonalAndSkew) {
  for (const char* side : {"_r", "_l"}) {
    const auto m = parse(spec(BackModel::OneJoint));
    const Vector3d a = axis(*m, std::string("ankle_angle") + side);
    const Vector3d s = axis(*m, std::string("subtalar_angle") + side);
    EXPECT_NEAR(a.norm(), 1.0, 1e-12);
    EXPECT_NEAR(s.norm(), 1.0, 1e-12);
    EXPECT_NEAR(std::acos(a.dot(s)) * 180.0 / kPi, 107.8, 0.1) << side;
    // In the talus frame the ankle axis passes through the origin, the subtalar axis through
    // the calcn origin; their common perpendicular (OpenSim: 3.5 mm at 1.80 m) is not zero.
    const Vector3d p = origin(*m, std::string("subtalar_angle") + side);
    const double distance = std::abs(p.dot(a.cross(s).normalized()));
    EXPECT_GT(distance, 2.5e-3) << side;
    EXPECT_LT(distance, 4.5e-3) << side;
  }
  const auto m = parse(spec(BackModel::OneJoint));
  EXPECT_EQ(axis(*m, "ankle_angle_r").z(), axis(*m, "ankle_angle_l").z());
  EXPECT_EQ(axis(*m, "ankle_angle_r").x(), -axis(*m, "ankle_angle_l").x());
}

TEST(ModelGenerator, SexesDiffer) {
  const auto male = describeFullBody(spec(BackModel::OneJoint, Sex::Male, 1.70, 65.0));
  const auto female = describeFullBody(spec(BackModel::OneJoint, Sex::Female, 1.70, 65.0));
  EXPECT_GT(male.segment_lengths.at("thigh"), female.segment_lengths.at("thigh") * 1.1);
  const auto m = parse(spec(BackModel::OneJoint, Sex::Female, 1.70, 65.0));
  EXPECT_NEAR(mass(*m, "pelvis") / 65.0, 0.1247 / 0.9999, 1e-9);  // de Leva female LPT, sum 99.99 %
}

// ---------------------------------------------------------------------------- input checks

void expectInvalid(const SubjectSpec& s, const std::string& field) {
  try {
    generateFullBodyUrdf(s);
    ADD_FAILURE() << "no exception for " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(ModelGenerator, ImplausibleInputsThrowNamingTheField) {
  for (double h : {0.3, 2.6, -1.0, std::nan(""), HUGE_VAL})
    expectInvalid(spec(BackModel::OneJoint, Sex::Male, h, 69), "height");
  for (double kg : {5.0, 300.0, 0.0, std::nan("")})
    expectInvalid(spec(BackModel::OneJoint, Sex::Male, 1.7, kg), "mass");
  SubjectSpec bad_name = spec(BackModel::OneJoint);
  bad_name.name = "a\"><robot";
  expectInvalid(bad_name, "name");
  EXPECT_NO_THROW(generateFullBodyUrdf(spec(BackModel::OneJoint, Sex::Male, 0.5, 10)));
  EXPECT_NO_THROW(generateFullBodyUrdf(spec(BackModel::OneJoint, Sex::Female, 2.5, 250)));
}

TEST(ModelGenerator, ParsesBackModelAndSex) {
  EXPECT_EQ(parseBackModel("1bjm"), BackModel::OneJoint);
  EXPECT_EQ(parseBackModel("2BJM-D"), BackModel::TwoJointDependent);
  EXPECT_EQ(parseBackModel("2bjm-I"), BackModel::TwoJointIndependent);
  EXPECT_THROW(parseBackModel("2bjm"), std::invalid_argument);
  EXPECT_EQ(parseSex("Female"), Sex::Female);
  EXPECT_EQ(parseSex("m"), Sex::Male);
  EXPECT_THROW(parseSex("x"), std::invalid_argument);
  try {
    parseBackModel("3bjm");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("1bjm, 2bjm-d, 2bjm-i"), std::string::npos);
  }
  SubjectSpec named = spec(BackModel::OneJoint);
  named.name = "subject_7";
  EXPECT_EQ(parse(named)->getName(), "subject_7");
  EXPECT_EQ(parse(spec(BackModel::TwoJointDependent))->getName(), "rea_2bjm_d");
}

// ---------------------------------------------------------------------------- markers

const std::vector<std::string> kDynamicMarkers{
    // The 41 markers of the OpenSim example trials (data README, subject01_walk1.trc).
    "R.ASIS",        "L.ASIS",        "V.Sacral",     "R.Thigh.Upper", "R.Thigh.Front", "R.Thigh.Rear",
    "L.Thigh.Upper", "L.Thigh.Front", "L.Thigh.Rear", "R.Shank.Upper", "R.Shank.Front", "R.Shank.Rear",
    "L.Shank.Upper", "L.Shank.Front", "L.Shank.Rear", "R.Heel",        "R.Midfoot.Sup", "R.Midfoot.Lat",
    "R.Toe.Tip",     "R.Toe.Lat",     "R.Toe.Med",    "L.Heel",        "L.Midfoot.Sup", "L.Midfoot.Lat",
    "L.Toe.Tip",     "L.Toe.Lat",     "L.Toe.Med",    "Sternum",       "R.Acromium",    "L.Acromium",
    "R.Bicep",       "R.Elbow",       "R.Wrist.Med",  "R.Wrist.Lat",   "L.Bicep",       "L.Elbow",
    "L.Wrist.Med",   "L.Wrist.Lat",   "R.Temple",     "L.Temple",      "Top.Head"};
const std::vector<std::string> kStaticMarkers{"R.Knee.Lat",  "R.Knee.Med",  "L.Knee.Lat",  "L.Knee.Med",
                                              "R.Ankle.Lat", "R.Ankle.Med", "L.Ankle.Lat", "L.Ankle.Med"};

TEST(ModelGenerator, MarkerSetParsesAndMatchesTheProtocol) {
  const std::set<std::string> groups{"pelvis", "thigh", "shank", "foot", "arm", "trunk"};
  for (BackModel back : kBacks) {
    for (Sex sex : kSexes) {
      const SubjectSpec s = spec(back, sex);
      const auto urdf_model = parse(s);
      const YAML::Node root = YAML::Load(generateMarkerSetYaml(s, "model.urdf"));
      EXPECT_EQ(root["model"].as<std::string>(), "model.urdf");
      const YAML::Node markers = root["markers"];
      ASSERT_TRUE(markers.IsMap());
      std::set<std::string> dynamic, statics;
      for (const auto& entry : markers) {
        const std::string name = entry.first.as<std::string>();
        const YAML::Node m = entry.second;
        const std::string body = m["body"].as<std::string>();
        EXPECT_TRUE(urdf_model->getLink(body) && urdf_model->getLink(body)->inertial) << name << " on " << body;
        EXPECT_EQ(m["offset"].size(), 3u) << name;
        const Vector3d offset(m["offset"][0].as<double>(), m["offset"][1].as<double>(), m["offset"][2].as<double>());
        EXPECT_LT(offset.norm(), 0.8) << name;  // head markers sit ~0.7 m above the lumbar joint
        EXPECT_TRUE(groups.count(m["group"].as<std::string>())) << name;
        (m["static_only"] && m["static_only"].as<bool>() ? statics : dynamic).insert(name);
      }
      EXPECT_EQ(dynamic, std::set<std::string>(kDynamicMarkers.begin(), kDynamicMarkers.end()));
      EXPECT_EQ(statics, std::set<std::string>(kStaticMarkers.begin(), kStaticMarkers.end()));
      EXPECT_EQ(dynamic.size(), 41u);
      EXPECT_EQ(statics.size(), 8u);
    }
  }
}

TEST(ModelGenerator, MarkerOffsetsFollowSegmentScalesAndMirror) {
  const auto d = describeFullBody(spec(BackModel::OneJoint, Sex::Male, 1.70, 69.0));
  std::map<std::string, GeneratedMarker> by_name;
  for (const GeneratedMarker& m : d.markers) by_name[m.name] = m;
  for (const auto& [name, m] : by_name) {
    if (name.rfind("R.", 0) != 0) continue;
    const GeneratedMarker& left = by_name.at("L." + name.substr(2));
    EXPECT_LT((left.offset - Vector3d(m.offset.x(), m.offset.y(), -m.offset.z())).norm(), 1e-12) << name;
  }
  // Heel marker at the foot's heel landmark; knee markers straddle the knee joint centre.
  EXPECT_LT((by_name.at("R.Heel").offset - d.landmarks.at("heel_r").position).norm(), 1e-12);
  const Vector3d knee = d.landmarks.at("knee_r").position;
  EXPECT_NEAR(by_name.at("R.Knee.Lat").offset.y(), knee.y(), 0.02);
  EXPECT_GT(by_name.at("R.Knee.Lat").offset.z(), 0.03);
  EXPECT_LT(by_name.at("R.Knee.Med").offset.z(), -0.03);
  // Wrist markers straddle the wrist (in the forearm frame), Top.Head at the vertex.
  const Vector3d wrist = d.landmarks.at("wrist_r").position;
  const Vector3d mid = 0.5 * (by_name.at("R.Wrist.Med").offset + by_name.at("R.Wrist.Lat").offset);
  EXPECT_LT((mid - wrist).norm(), 0.02);
  EXPECT_EQ(by_name.at("Top.Head").offset, d.landmarks.at("vertex").position);
  EXPECT_GT(by_name.at("R.Temple").offset.z(), 0.04);
}

TEST(ModelGenerator, TrunkMarkersMoveToTheUpperTorsoFrame) {
  const auto one = describeFullBody(spec(BackModel::OneJoint));
  const auto two = describeFullBody(spec(BackModel::TwoJointDependent));
  const Vector3d thoracic = two.landmarks.at("thoracic").position;
  for (std::size_t i = 0; i < one.markers.size(); ++i) {
    ASSERT_EQ(one.markers[i].name, two.markers[i].name);
    const Vector3d shift = one.markers[i].body == "torso" ? thoracic : Vector3d::Zero();
    EXPECT_LT((two.markers[i].offset + shift - one.markers[i].offset).norm(), 1e-12) << one.markers[i].name;
  }
}

// ---------------------------------------------------------------------------- command line

TEST(ModelGenerator, CommandLineWritesFilesAndRejectsBadInput) {
  const std::filesystem::path exe = std::filesystem::path(REA_BINARY_DIR) / "rea_model";
  if (!std::filesystem::exists(exe)) GTEST_SKIP() << "rea_model not built";
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "rea_model_test";
  std::filesystem::create_directories(dir);
  const std::string urdf = (dir / "m.urdf").string(), yaml = (dir / "m.yaml").string();
  std::filesystem::remove(urdf);
  const std::string base = exe.string() + " --height 1.7 --mass 69 --sex female --back 2bjm-i";
  const std::string quiet = " >/dev/null 2>&1";
  ASSERT_EQ(std::system((base + " --out " + urdf + " --markers " + yaml + quiet).c_str()), 0);
  EXPECT_TRUE(urdf::parseURDF([&] {
    std::ifstream in(urdf);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }()));
  EXPECT_EQ(YAML::LoadFile(yaml)["model"].as<std::string>(), "m.urdf");
  EXPECT_FALSE(std::filesystem::exists(urdf + ".tmp"));
  auto code = [&](const std::string& args) {
    const int status = std::system((exe.string() + args + quiet).c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  EXPECT_EQ(code(" --height 1.7 --mass 69 --sex male --back 1bjm"), 2);  // no --out
  EXPECT_EQ(code(" --height 3 --mass 69 --sex male --back 1bjm --out " + urdf), 2);
  EXPECT_EQ(code(" --height 1.7 --mass 69 --sex male --back 4bjm --out " + urdf), 2);
  EXPECT_EQ(code(" --height 1.7 --mass abc --sex male --back 1bjm --out " + urdf), 2);
  EXPECT_EQ(code(" --height 1.7 --mass 69 --sex male --back 1bjm --bogus 1 --out " + urdf), 2);
  std::filesystem::remove_all(dir);
}

}  // namespace
