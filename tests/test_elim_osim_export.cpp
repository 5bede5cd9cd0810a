// What rea_model --osim and rea_calibrate write for OpenSim, checked without OpenSim (the
// crosscheck_opensim ctest entry checks it with OpenSim): exit codes and messages, and that the
// states file is the REA's motion (its values the .mot's, its speeds and accelerations
// consistent with them) and the ExternalLoads file names the grf storage's columns.
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "rea/io/storage.hpp"
#include "rea/model/urdf_loader.hpp"
#include "support/hostile.hpp"

namespace {

namespace fs = std::filesystem;
using rea::test::binary;
using rea::test::runCommand;

const std::string kModels = std::string(REA_SOURCE_DIR) + "/models/";

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int countOf(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(ReaModelOsim, WritesTheModelAndRefusesBadInputByName) {
  const rea::test::ScratchDir dir("osim_cli");
  const std::string out = dir.file("m.osim");
  const auto ok = runCommand(binary("rea_model") + " --osim " + out + " --urdf " + kModels +
                             "rea_2bjm_d.urdf --markers " + kModels + "rea_2bjm_d_markers.yaml");
  ASSERT_EQ(ok.status, 0) << ok.output;
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.LoadFile(out.c_str()), tinyxml2::XML_SUCCESS);
  const std::string text = readFile(out);
  EXPECT_EQ(countOf(text, "<Marker name="), 49);
  EXPECT_EQ(countOf(text, "<CoordinateCouplerConstraint "), 3);
  EXPECT_EQ(countOf(text, "<Coordinate name="), 32);

  const auto bad =
      runCommand(binary("rea_model") + " --osim " + dir.file("x.osim") + " --urdf " + dir.file("missing.urdf"));
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("missing.urdf"), std::string::npos) << bad.output;
  const auto markers = runCommand(binary("rea_model") + " --osim " + dir.file("x.osim") + " --urdf " + kModels +
                                  "rea_1bjm.urdf --markers " + dir.file("none.yaml"));
  EXPECT_EQ(markers.status, 2);
  EXPECT_NE(markers.output.find("none.yaml"), std::string::npos) << markers.output;
  const auto unwritable =
      runCommand(binary("rea_model") + " --osim " + dir.file("no/x.osim") + " --urdf " + kModels + "rea_1bjm.urdf");
  EXPECT_EQ(unwritable.status, 1);
  EXPECT_NE(unwritable.output.find("no/x.osim"), std::string::npos) << unwritable.output;
  EXPECT_FALSE(fs::exists(dir.file("x.osim")));
  const auto mixed =
      runCommand(binary("rea_model") + " --osim " + out + " --urdf " + kModels + "rea_1bjm.urdf --height 1.7");
  EXPECT_EQ(mixed.status, 2);
  EXPECT_NE(mixed.output.find("--height does not go with --osim"), std::string::npos) << mixed.output;
}

/// A one-iteration rea_calibrate of rea_synth's noise-free subject into dir/out (name walk).
void calibrate(const rea::test::ScratchDir& dir) {
  const auto synth = runCommand(binary("rea_synth") + " --urdf " + kModels + "rea_1bjm.urdf --markers " + kModels +
                                "rea_1bjm_markers.yaml --rea " + dir.file("subject") + " --noise-mm 0");
  ASSERT_EQ(synth.status, 0) << synth.output;
  rea::test::writeFile(dir.file("run.yaml"),
                       "rea:\n"
                       "  model: subject/true_model.urdf\n"
                       "  marker_set: subject/markers.yaml\n"
                       "  initial_motion: subject/walk_calib_truth.mot\n"
                       "  mods: 4\n"
                       "  solver: {max_iterations: 1, progress: false}\n"
                       "  output: {dir: out, name: walk}\n"
                       "trial:\n"
                       "  markers: subject/walk_calib.trc\n"
                       "  forces: {mot: subject/walk_calib_grf.mot, external_loads: subject/walk_calib_grf.xml}\n"
                       "  window: {gait_cycle: right}\n");
  const auto r = runCommand(binary("rea_calibrate") + " --config " + dir.file("run.yaml"));
  ASSERT_EQ(r.status, 0) << r.output;
}

TEST(ReaOsimExport, StatesAreTheReaMotionAndLoadsNameTheGrfColumns) {
  const rea::test::ScratchDir dir("osim_rea");
  ASSERT_NO_FATAL_FAILURE(calibrate(dir));
  const fs::path out = dir.path() / "out";
  ASSERT_TRUE(fs::exists(out / "walk_calibrated.osim"));
  const rea::io::Storage st = rea::io::readStorage((out / "walk_rea_states.sto").string());
  const rea::io::Storage mot = rea::io::readStorage((out / "walk_rea.mot").string());
  const rea::io::Storage grf = rea::io::readStorage((out / "walk_grf.sto").string());
  const rea::model::Model model = rea::model::loadUrdfFile(dir.file("subject/true_model.urdf"));
  const int n = mot.numColumns(), frames = mot.numRows();
  ASSERT_EQ(n, model.nv());
  ASSERT_EQ(st.numColumns(), 3 * n);
  ASSERT_EQ(st.numRows(), frames);
  ASSERT_EQ(grf.numRows(), frames);
  EXPECT_FALSE(st.inDegrees);
  double worst_q = 0, worst_step = 0, without_a = 0;
  for (int c = 0; c < n; ++c) {
    const std::string& name = mot.labels[c];
    const std::string base = "/jointset/" + name + "/" + name + "/";
    ASSERT_EQ(st.labels[c], base + "value");
    ASSERT_EQ(st.labels[n + c], base + "speed");
    ASSERT_EQ(st.labels[2 * n + c], base + "acceleration");
    const bool slide = model.joints[model.jointIndex(name)].type == rea::model::JointType::Prismatic;
    const double unit = slide ? 1.0 : M_PI / 180.0;  // the .mot is in degrees
    for (int f = 0; f < frames; ++f) {
      EXPECT_NEAR(st.time[f], grf.time[f], 1e-12);  // the grf .sto has 12 digits
      worst_q =
          std::max(worst_q, std::abs(st.data(f, c) - unit * mot.data(f, c)) / std::max(1.0, std::abs(st.data(f, c))));
      if (f + 1 == frames) continue;
      // q1 - q0 = h (u0 + u1) / 2 + h^2 (a0 - a1) / 12 + O(h^5): speeds and accelerations are
      // the motion's, not another column's.
      const double h = st.time[f + 1] - st.time[f];
      const double step = st.data(f + 1, c) - st.data(f, c) - h * (st.data(f, n + c) + st.data(f + 1, n + c)) / 2 -
                          h * h * (st.data(f, 2 * n + c) - st.data(f + 1, 2 * n + c)) / 12;
      worst_step = std::max(worst_step, std::abs(step));
      const double a_term = h * h * (st.data(f, 2 * n + c) - st.data(f + 1, 2 * n + c)) / 12;
      without_a = std::max(without_a, std::abs(step + a_term));
    }
  }
  EXPECT_LT(worst_q, 1e-10);  // the .mot's 12 digits
  // Measured 1.4e-7 rad (the O(h^5) remainder where a foot's load starts or ends); without the
  // acceleration term the same residual is ~1e-4, so both columns are what they claim.
  EXPECT_LT(worst_step, 1e-6);
  EXPECT_GT(without_a, 100 * worst_step);
  std::printf("states vs .mot: %.2e; Hermite step residual: %.2e rad (%.2e without accelerations)\n", worst_q,
              worst_step, without_a);

  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.LoadFile((out / "walk_grf_external_loads.xml").string().c_str()), tinyxml2::XML_SUCCESS);
  const tinyxml2::XMLElement* loads = doc.FirstChildElement("OpenSimDocument")->FirstChildElement("ExternalLoads");
  ASSERT_NE(loads, nullptr);
  EXPECT_STREQ(loads->FirstChildElement("datafile")->GetText(), "walk_grf.sto");
  int forces = 0;
  for (const tinyxml2::XMLElement* f = loads->FirstChildElement("objects")->FirstChildElement("ExternalForce"); f;
       f = f->NextSiblingElement("ExternalForce")) {
    ++forces;
    for (const char* id : {"force_identifier", "point_identifier", "torque_identifier"})
      for (const char* axis : {"x", "y", "z"})
        EXPECT_GE(grf.columnIndex(std::string(f->FirstChildElement(id)->GetText()) + axis), 0) << id;
    EXPECT_STREQ(f->FirstChildElement("force_expressed_in_body")->GetText(), "ground");
  }
  EXPECT_EQ(forces * 9, grf.numColumns());
}

}  // namespace
