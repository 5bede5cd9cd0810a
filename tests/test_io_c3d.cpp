#include "rea/io/c3d.hpp"

#include "test_io_util.hpp"

#include <cmath>
#include <fstream>

using namespace rea::io;
using rea_io_test::Json;
using rea_io_test::TempDir;

namespace {

const Json& expected() {
  static const Json j = rea_io_test::readJson(rea_io_test::fixtureDir() + "/expected.json");
  return j;
}

std::string fixture(const std::string& name) { return rea_io_test::fixtureDir() + "/" + name; }

void checkAgainstExpected(const C3dFile& c, const Json& e, int processor) {
  EXPECT_EQ(c.processorType, processor);
  EXPECT_DOUBLE_EQ(c.points.rate, e["rate"].num());
  EXPECT_EQ(c.firstFrame, static_cast<int>(e["first_frame"].num()));
  ASSERT_EQ(c.numFrames(), static_cast<int>(e["frames"].num()));
  ASSERT_EQ(c.points.numMarkers(), static_cast<int>(e["labels"].size()));
  EXPECT_EQ(c.points.sourceUnits, "mm");
  EXPECT_EQ(c.floatStorage(), e["point_scale"].num() < 0);
  for (int m = 0; m < c.points.numMarkers(); ++m) EXPECT_EQ(c.points.names[m], e["labels"][m].str());
  for (int f = 0; f < c.numFrames(); ++f) {
    EXPECT_NEAR(c.points.times[f], f / e["rate"].num(), 1e-12);
    for (int m = 0; m < c.points.numMarkers(); ++m) {
      const Json& p = e["points_mm"][f][m];
      if (p.isNull()) {
        EXPECT_TRUE(c.points.missing(f, m)) << f << " " << m;
        EXPECT_EQ(c.residuals(m, f), -1);
        continue;
      }
      ASSERT_FALSE(c.points.missing(f, m)) << f << " " << m;
      for (int k = 0; k < 3; ++k)
        EXPECT_DOUBLE_EQ(c.points.frames[f](k, m), p[k].num() * 1e-3) << f << " " << m << " " << k;
    }
  }
  EXPECT_DOUBLE_EQ(c.analogRate, e["analog_rate"].num());
  EXPECT_EQ(c.analogSamplesPerFrame, static_cast<int>(e["analog_per_frame"].num()));
  ASSERT_EQ(c.analogs.rows(), static_cast<Eigen::Index>(e["analog_labels"].size()));
  for (Eigen::Index ch = 0; ch < c.analogs.rows(); ++ch) {
    EXPECT_EQ(c.analogLabels[ch], e["analog_labels"][ch].str());
    EXPECT_EQ(c.analogUnits[ch], e["analog_units"][ch].str());
    const Json& v = e["analogs"][ch];
    ASSERT_EQ(c.analogs.cols(), static_cast<Eigen::Index>(v.size()));
    for (Eigen::Index s = 0; s < c.analogs.cols(); ++s)
      EXPECT_NEAR(c.analogs(ch, s), v[s].num(), 1e-9 * std::max(1.0, std::abs(v[s].num())))
          << c.analogLabels[ch] << " sample " << s;
  }
  ASSERT_EQ(c.forcePlates.size(), e["plates"].size());
  for (std::size_t p = 0; p < c.forcePlates.size(); ++p) {
    const ForcePlateData& fp = c.forcePlates[p];
    const Json& ep = e["plates"][p];
    SCOPED_TRACE("plate " + std::to_string(p + 1) + " type " + std::to_string(fp.type));
    EXPECT_EQ(fp.type, static_cast<int>(ep["type"].num()));
    for (int k = 0; k < 4; ++k)
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(fp.corners(i, k), ep["corners_m"][k][i].num(), 1e-7);  // float32 storage
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(fp.rotation(i, j), ep["rotation"][i][j].num(), 1e-7);
    for (Eigen::Index s = 0; s < c.analogs.cols(); ++s) {
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(fp.force(k, s), ep["force"][s][k].num(), 2e-3) << "force s=" << s;
        EXPECT_NEAR(fp.freeMoment(k, s), ep["free_moment"][s][k].num(), 2e-4) << "Tz s=" << s;
        if (ep["cop"][s].isNull())
          EXPECT_TRUE(std::isnan(fp.cop(k, s))) << "cop s=" << s;
        else
          EXPECT_NEAR(fp.cop(k, s), ep["cop"][s][k].num(), 2e-6) << "cop s=" << s;
      }
    }
  }
}

std::string patched(const TempDir& tmp, const std::string& src, const std::string& name, std::size_t offset,
                    unsigned char value) {
  std::string bytes = rea_io_test::readBytes(src);
  bytes[offset] = static_cast<char>(value);
  return tmp.write(name, bytes);
}

}  // namespace

TEST(C3dVax, DecodesKnownBitPatterns) {
  const unsigned char one[4] = {0x80, 0x40, 0x00, 0x00};    // 1.0
  const unsigned char mhalf[4] = {0x00, 0xC0, 0x00, 0x00};  // -0.5
  const unsigned char zero[4] = {0x00, 0x00, 0x00, 0x00};
  const unsigned char pi[4] = {0x49, 0x41, 0xDB, 0x0F};   // 3.14159274 (float32 pi)
  const unsigned char big[4] = {0xFF, 0x7F, 0xFF, 0xFF};  // largest VAX F: exp 255
  EXPECT_EQ(decodeVaxFloat(one), 1.0);
  EXPECT_EQ(decodeVaxFloat(mhalf), -0.5);
  EXPECT_EQ(decodeVaxFloat(zero), 0.0);
  EXPECT_EQ(decodeVaxFloat(pi), static_cast<double>(3.14159274101257324f));
  EXPECT_TRUE(std::isfinite(decodeVaxFloat(big)));
  EXPECT_NEAR(decodeVaxFloat(big), 1.7014117e38, 1e31);
}

class C3dFixture : public ::testing::TestWithParam<std::tuple<const char*, const char*, int>> {};

TEST_P(C3dFixture, MatchesWriterInputs) {
  const auto [base, proc, code] = GetParam();
  const std::string path = fixture(std::string(base) + "_" + proc + ".c3d");
  ASSERT_TRUE(std::filesystem::exists(path)) << path << " (run scripts/make_c3d_fixtures.py)";
  Warnings w;
  const C3dFile c = readC3d(path, &w);
  for (const auto& m : w) ADD_FAILURE() << "unexpected warning: " << m;
  checkAgainstExpected(c, expected()[base], code);
}

INSTANTIATE_TEST_SUITE_P(AllEncodings, C3dFixture,
                         ::testing::Values(std::make_tuple("float", "intel", 84), std::make_tuple("float", "dec", 85),
                                           std::make_tuple("float", "mips", 86), std::make_tuple("int", "intel", 84),
                                           std::make_tuple("int", "dec", 85), std::make_tuple("int", "mips", 86)),
                         [](const auto& info) {
                           return std::string(std::get<0>(info.param)) + "_" + std::get<1>(info.param);
                         });

TEST(C3dFixtureDetails, ParametersAndSubjectPrefix) {
  const C3dFile c = readC3d(fixture("float_dec.c3d"));
  ASSERT_NE(c.parameter("force_platform", "type"), nullptr);
  EXPECT_EQ(c.parameter("FORCE_PLATFORM", "TYPE")->numbers.size(), 4u);
  EXPECT_EQ(c.parameter("POINT", "LABELS")->strings[0], "Subj:RHEE");
  EXPECT_EQ(withoutSubjectPrefix(c.points.names[0]), "RHEE");
  EXPECT_EQ(c.analogIndex("EMG1"), 26);
  const C3dFile i = readC3d(fixture("int_mips.c3d"));
  EXPECT_DOUBLE_EQ(i.pointScale, 0.25);
  EXPECT_EQ(i.parameter("ANALOG", "FORMAT")->strings.size(), 2u);
}

TEST(C3dErrors, BadMagicProcessorAndTruncation) {
  TempDir tmp;
  const std::string src = fixture("float_intel.c3d");
  std::string p = patched(tmp, src, "magic.c3d", 1, 0x51);
  EXPECT_INPUT_ERROR(readC3d(p), p, "byte offset 1", "magic byte 0x50", "81");
  const std::size_t paramStart = (static_cast<unsigned char>(rea_io_test::readBytes(src)[0]) - 1) * 512;
  p = patched(tmp, src, "proc.c3d", paramStart + 3, 99);
  EXPECT_INPUT_ERROR(readC3d(p), p, "byte offset " + std::to_string(paramStart + 3), "unknown processor type 99",
                     "84 Intel, 85 DEC or 86 MIPS");
  const std::string bytes = rea_io_test::readBytes(src);
  // Cut inside the data block: not a whole number of frames.
  p = tmp.write("cut.c3d", bytes.substr(0, bytes.size() - 700));
  EXPECT_INPUT_ERROR(readC3d(p), p, "truncated data block", "frames");
  // Cut inside the parameter section.
  p = tmp.write("param.c3d", bytes.substr(0, paramStart + 100));
  EXPECT_INPUT_ERROR(readC3d(p), p, "byte offset", "truncated file", "parameter");
  p = tmp.write("header.c3d", bytes.substr(0, 300));
  EXPECT_INPUT_ERROR(readC3d(p), p, "byte offset 0", "512-byte C3D header");
  p = tmp.write("empty.c3d", "");
  EXPECT_INPUT_ERROR(readC3d(p), p, "truncated");
  EXPECT_INPUT_ERROR(readC3d(tmp.file("absent.c3d")), "absent.c3d", "cannot open");
  // A parameter record with an impossible type.
  std::size_t at = bytes.find("USED", paramStart);
  ASSERT_NE(at, std::string::npos);
  p = patched(tmp, src, "type.c3d", at + 4 + 2, 3);
  EXPECT_INPUT_ERROR(readC3d(p), p, "parameter USED", "unknown data type 3");
}

TEST(C3dErrors, BadForcePlateParameters) {
  TempDir tmp;
  const std::string src = fixture("float_intel.c3d");
  const std::string bytes = rea_io_test::readBytes(src);
  // FORCE_PLATFORM:TYPE holds floats 1, 2, 3, 4: make the first one 7.
  const std::size_t at = bytes.find("TYPE");
  ASSERT_NE(at, std::string::npos);
  std::string b = bytes;
  const float seven = 7.0f;
  std::memcpy(&b[at + 4 + 2 + 3], &seven, 4);  // offset(2) type(1) ndims(1) dim(1)
  const std::string p = tmp.write("fptype.c3d", b);
  EXPECT_INPUT_ERROR(readC3d(p), p, "FORCE_PLATFORM:TYPE", "type 7", "1 to 4");
}

TEST(C3dRealData, Vicon) {
  REA_REQUIRE_SHARED(path, "data/c3d/Vicon.c3d");
  Warnings w;
  const C3dFile c = readC3d(path, &w);
  EXPECT_EQ(c.processorType, 84);
  EXPECT_EQ(c.points.numMarkers(), 51);
  EXPECT_DOUBLE_EQ(c.points.rate, 100.0);
  EXPECT_EQ(c.numFrames(), 580);
  EXPECT_NEAR(c.pointScale, -0.01, 1e-8);
  EXPECT_TRUE(c.floatStorage());
  EXPECT_GT(c.points.missingFraction(), 0.005);
  EXPECT_LT(c.points.missingFraction(), 0.02);
  EXPECT_EQ(c.analogs.rows(), 38);
  EXPECT_DOUBLE_EQ(c.analogRate, 2000.0);
  EXPECT_EQ(c.analogs.cols(), 580 * 20);
  EXPECT_GE(c.points.markerIndex("Daphnee:ASISr"), 0);
  EXPECT_EQ(withoutSubjectPrefix("Daphnee:ASISr"), "ASISr");
  EXPECT_TRUE(c.forcePlates.empty());
  // Positions are metres in a room-sized volume; residuals of present points are >= 0.
  for (int f = 0; f < c.numFrames(); ++f)
    for (int m = 0; m < 51; ++m)
      if (!c.points.missing(f, m)) {
        ASSERT_LT(c.points.frames[f].col(m).cwiseAbs().maxCoeff(), 10.0);
        ASSERT_GE(c.residuals(m, f), 0.0);
      }
}

TEST(C3dRealData, Optotrak) {
  REA_REQUIRE_SHARED(path, "data/c3d/Optotrak.c3d");
  Warnings w;
  const C3dFile c = readC3d(path, &w);
  EXPECT_EQ(c.points.numMarkers(), 54);
  EXPECT_EQ(c.points.names[0], "Marker_1");
  EXPECT_DOUBLE_EQ(c.points.rate, 30.0);
  EXPECT_EQ(c.numFrames(), 29);
  EXPECT_NEAR(c.pointScale, -7.866, 1e-3);
  EXPECT_GT(c.points.missingFraction(), 0.03);
  EXPECT_LT(c.points.missingFraction(), 0.05);
  EXPECT_EQ(c.analogs.rows(), 0);
  // Header and POINT:FRAMES claim 1149 frames; the file holds 29 whole frames: repaired.
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("1149"), std::string::npos);
  EXPECT_NE(w[0].find("29"), std::string::npos);
}
