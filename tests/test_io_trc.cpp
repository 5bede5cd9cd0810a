#include "rea/io/trc.hpp"

#include "test_io_util.hpp"

#include <cmath>
#include <limits>

using namespace rea::io;
using rea_io_test::TempDir;

namespace {

const char* kHeader =
    "PathFileType\t4\t(X/Y/Z)\tt.trc\n"
    "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n";

std::string smallTrc(const std::string& units = "mm", int numFrames = 3, int numMarkers = 2,
                     const std::string& rows = "") {
  std::string s = kHeader;
  s += "60\t60\t" + std::to_string(numFrames) + "\t" + std::to_string(numMarkers) + "\t" + units + "\t60\t1\t3\n";
  s += "Frame#\tTime\tA\t\t\tB\t\t\n\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n\n";
  s += rows.empty() ? "1\t0.000\t1\t2\t3\t4\t5\t6\t\n"
                      "2\t0.017\t1.5\t2.5\t3.5\t\t\t\t\n"
                      "3\t0.033\t0\t0\t0\t7\t8\t9\n"
                    : rows;
  return s;
}

}  // namespace

TEST(TrcRead, SmallFileUnitsMissingAndRoundedTimes) {
  TempDir tmp;
  Warnings w;
  const MarkerTable t = readTrc(tmp.write("a.trc", smallTrc()), &w);
  EXPECT_TRUE(w.empty());
  ASSERT_EQ(t.numFrames(), 3);
  ASSERT_EQ(t.numMarkers(), 2);
  EXPECT_EQ(t.names[1], "B");
  EXPECT_EQ(t.sourceUnits, "mm");
  EXPECT_DOUBLE_EQ(t.frames[0](2, 1), 6e-3);
  EXPECT_TRUE(t.missing(1, 1));  // blank cells
  EXPECT_TRUE(t.missing(2, 0));  // exactly (0,0,0)
  EXPECT_FALSE(t.missing(2, 1));
  // Time column holds 3 decimals: times come from frame / rate.
  EXPECT_DOUBLE_EQ(t.times[1], 1.0 / 60.0);
  EXPECT_DOUBLE_EQ(t.times[2], 2.0 / 60.0);
  EXPECT_NEAR(t.missingFraction(), 2.0 / 6.0, 1e-12);
}

TEST(TrcRead, MetresAndCentimetres) {
  TempDir tmp;
  EXPECT_DOUBLE_EQ(readTrc(tmp.write("m.trc", smallTrc("m"))).frames[0](0, 0), 1.0);
  EXPECT_DOUBLE_EQ(readTrc(tmp.write("c.trc", smallTrc("cm"))).frames[0](0, 0), 0.01);
}

TEST(TrcRead, HeaderCountsRepairedWithWarning) {
  TempDir tmp;
  Warnings w;
  const MarkerTable t = readTrc(tmp.write("a.trc", smallTrc("mm", 5, 3)), &w);
  EXPECT_EQ(t.numFrames(), 3);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_NE(w[0].find("NumMarkers = 3"), std::string::npos);
  EXPECT_NE(w[1].find("NumFrames = 5"), std::string::npos);
}

TEST(TrcRead, TimeColumnUsedWhenItDisagreesWithRate) {
  TempDir tmp;
  Warnings w;
  const MarkerTable t =
      readTrc(tmp.write("a.trc", smallTrc("mm", 2, 2, "1\t0\t1\t2\t3\t4\t5\t6\n2\t0.5\t1\t2\t3\t4\t5\t6\n")), &w);
  EXPECT_DOUBLE_EQ(t.times[1], 0.5);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("Time column"), std::string::npos);
}

TEST(TrcRoundTrip, WriteReadExactToPrintedPrecision) {
  MarkerTable t;
  t.names = {"R.ASIS", "L.ASIS", "V.Sacral"};
  t.rate = 120;
  t.firstFrame = 5;
  const int F = 7;
  for (int f = 0; f < F; ++f) {
    Eigen::Matrix3Xd p(3, 3);
    for (int m = 0; m < 3; ++m) p.col(m) << 0.1234567891 * (m + 1) + 0.001 * f, 1.0 - 0.0123456789 * f, -0.5 + m * 1e-7;
    if (f == 3) p.col(1).setConstant(std::numeric_limits<double>::quiet_NaN());
    t.frames.push_back(p);
  }
  t.times.resize(F);
  for (int f = 0; f < F; ++f) t.times[f] = (t.firstFrame - 1 + f) / t.rate;
  TempDir tmp;
  for (int decimals : {3, 6}) {
    const std::string path = tmp.file("rt" + std::to_string(decimals) + ".trc");
    writeTrc(path, t, decimals);
    Warnings w;
    const MarkerTable r = readTrc(path, &w);
    EXPECT_TRUE(w.empty());
    ASSERT_EQ(r.numFrames(), F);
    EXPECT_EQ(r.names, t.names);
    EXPECT_EQ(r.firstFrame, 5);
    EXPECT_DOUBLE_EQ(r.rate, 120);
    const double tol = 0.5 * std::pow(10.0, -decimals) * 1e-3 + 1e-15;
    for (int f = 0; f < F; ++f) {
      EXPECT_NEAR(r.times[f], t.times[f], 1e-12);
      for (int m = 0; m < 3; ++m) {
        if (f == 3 && m == 1) {
          EXPECT_TRUE(r.missing(f, m));
          continue;
        }
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(r.frames[f](k, m), t.frames[f](k, m), tol);
      }
    }
  }
}

TEST(TrcErrors, BadInputsNameFileLineAndField) {
  TempDir tmp;
  std::string p = tmp.write("units.trc", smallTrc("inch"));
  EXPECT_INPUT_ERROR(readTrc(p), p, ":3:", "Units", "inch", "mm, cm or m");
  p = tmp.write("cell.trc", smallTrc("mm", 3, 2, "1\t0\t1\t2\t3\t4\t5\t6\n2\t0.017\t1\tabc\t3\t4\t5\t6\n"));
  EXPECT_INPUT_ERROR(readTrc(p), p, ":8:", "marker A Y", "abc", "not a number");
  p = tmp.write("short.trc", smallTrc("mm", 3, 2, "1\t0\t1\t2\t3\t4\t5\t6\n2\t0.017\t1\t2\n"));
  EXPECT_INPUT_ERROR(readTrc(p), p, ":8:", "expected 8", "found 4", "truncated");
  p = tmp.write("frame.trc", smallTrc("mm", 3, 2, "x\t0\t1\t2\t3\t4\t5\t6\n"));
  EXPECT_INPUT_ERROR(readTrc(p), ":7:", "Frame#");
  p = tmp.write("time.trc", smallTrc("mm", 3, 2, "1\tt\t1\t2\t3\t4\t5\t6\n"));
  EXPECT_INPUT_ERROR(readTrc(p), ":7:", "Time cell");
  p = tmp.write("nodata.trc", smallTrc("mm", 3, 2, "\n\n"));
  EXPECT_INPUT_ERROR(readTrc(p), p, "no data rows");
  p = tmp.write("header.trc", std::string(kHeader) + "60\t60\t3\t2\n");
  EXPECT_INPUT_ERROR(readTrc(p), p, "truncated TRC");
  std::string noRate = smallTrc();
  noRate.replace(noRate.find("\n60\t60") + 1, 2, "xx");
  p = tmp.write("rate.trc", noRate);
  EXPECT_INPUT_ERROR(readTrc(p), ":3:", "DataRate", "not a number");
  p = tmp.write("notrc.trc", "hello\n1\n2\n3\n4\n5\n");
  EXPECT_INPUT_ERROR(readTrc(p), ":1:", "PathFileType");
  EXPECT_INPUT_ERROR(readTrc(tmp.file("absent.trc")), "absent.trc", "cannot open");
  p = tmp.write("dec.trc", smallTrc("mm", 3, 2, "2\t0\t1\t2\t3\t4\t5\t6\n1\t0.017\t1\t2\t3\t4\t5\t6\n"));
  EXPECT_INPUT_ERROR(readTrc(p), ":8:", "does not increase");
}

TEST(TrcRealData, WalkingSubject01) {
  REA_REQUIRE_SHARED(path, "data/walking-subject01/subject01_walk1.trc");
  Warnings w;
  const MarkerTable t = readTrc(path, &w);
  EXPECT_TRUE(w.empty());
  EXPECT_EQ(t.numFrames(), 151);
  EXPECT_EQ(t.numMarkers(), 41);
  EXPECT_DOUBLE_EQ(t.rate, 60.0);
  EXPECT_DOUBLE_EQ(t.times[0], 0.0);
  EXPECT_DOUBLE_EQ(t.times[150], 2.5);
  EXPECT_DOUBLE_EQ(t.times[1], 1.0 / 60.0);  // the file says 0.017
  for (const char* n : {"R.ASIS", "L.ASIS", "V.Sacral", "R.Thigh.Upper", "L.Shank.Rear", "R.Heel", "L.Midfoot.Lat",
                        "R.Toe.Med", "Sternum", "L.Acromium", "R.Bicep", "L.Wrist.Lat", "R.Temple", "Top.Head"})
    EXPECT_GE(t.markerIndex(n), 0) << n;
  EXPECT_EQ(t.missingFraction(), 0.0);
  // Millimetres became metres: pelvis height about 1 m.
  EXPECT_NEAR(t.frames[0](1, t.markerIndex("R.ASIS")), 1.055275, 1e-6);
  REA_REQUIRE_SHARED(stat, "data/walking-subject01/subject01_static.trc");
  const MarkerTable s = readTrc(stat);
  EXPECT_EQ(s.numFrames(), 300);
  EXPECT_EQ(s.numMarkers(), 49);
  EXPECT_GE(s.markerIndex("R.Knee.Lat"), 0);
  EXPECT_GE(s.markerIndex("L.Ankle.Med"), 0);
}

TEST(TrcRealData, RunningSubject02LBicepMissing) {
  REA_REQUIRE_SHARED(path, "data/running-subject02/subject02_running.trc");
  Warnings w;
  const MarkerTable t = readTrc(path, &w);
  EXPECT_TRUE(w.empty());
  EXPECT_EQ(t.numFrames(), 600);
  EXPECT_EQ(t.numMarkers(), 41);
  EXPECT_DOUBLE_EQ(t.rate, 60.0);
  EXPECT_NEAR(t.times[599], 599.0 / 60.0, 1e-12);
  const int lb = t.markerIndex("L.Bicep");
  ASSERT_GE(lb, 0);
  EXPECT_EQ(t.presentCount(lb), 0);
  for (int m = 0; m < t.numMarkers(); ++m)
    if (m != lb) {
      EXPECT_EQ(t.presentCount(m), 600) << t.names[m];
    }
  REA_REQUIRE_SHARED(stat, "data/running-subject02/subject02_static.trc");
  EXPECT_GT(readTrc(stat).numFrames(), 0);
}

namespace {

// The body of smallTrc() (line 4 on) under another exporter's header lines 1-3.
std::string withHeader(const std::string& line1, const std::string& line2, const std::string& line3) {
  const std::string s = smallTrc();
  std::size_t body = 0;
  for (int i = 0; i < 3; ++i) body = s.find('\n', body) + 1;
  return line1 + "\n" + line2 + "\n" + line3 + "\n" + s.substr(body);
}

void expectSmallTable(const MarkerTable& t) {
  ASSERT_EQ(t.numMarkers(), 2);
  ASSERT_EQ(t.numFrames(), 3);
  EXPECT_DOUBLE_EQ(t.rate, 60.0);
  EXPECT_DOUBLE_EQ(t.frames[0](2, 1), 6e-3);
  EXPECT_DOUBLE_EQ(t.times[2], 2.0 / 60.0);
}

}  // namespace

TEST(TrcOtherExporters, SpacesAfterPathFileTypeAndInHeaderLines) {
  TempDir tmp;
  Warnings w;
  const std::string p =
      tmp.write("spaces.trc",
                withHeader("PathFileType  4  (X/Y/Z)  spaces.trc",
                           "DataRate   CameraRate NumFrames  NumMarkers Units OrigDataRate", "60 60    3 2   mm 60"));
  expectSmallTable(readTrc(p, &w));
  EXPECT_TRUE(w.empty());
}

TEST(TrcOtherExporters, EmptyCellsOnlyInTheValueLineAreIgnored) {
  TempDir tmp;
  Warnings w;
  // Double tabs between values and trailing tabs, keys single-tabbed: the tab positions
  // disagree, so the non-empty cells pair in order.
  const std::string p = tmp.write(
      "tabs.trc", withHeader("PathFileType\t4\t(X/Y/Z)\ttabs.trc",
                             "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\t\t", "60\t\t60\t3\t\t2\tmm\t\t\t"));
  expectSmallTable(readTrc(p, &w));
  EXPECT_TRUE(w.empty()) << w.front();
}

TEST(TrcOtherExporters, SameTabLayoutKeepsAnEmptyValueInItsColumn) {
  TempDir tmp;
  Warnings w;
  // CameraRate left empty in a consistent tab layout: NumFrames must still read 3, not shift.
  const std::string p =
      tmp.write("empty.trc", withHeader("PathFileType\t4\t(X/Y/Z)\tempty.trc",
                                        "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits", "60\t\t3\t2\tmm"));
  expectSmallTable(readTrc(p, &w));
  EXPECT_TRUE(w.empty()) << w.front();
}

TEST(TrcOtherExporters, RefusalsQuoteWhatWasFound) {
  TempDir tmp;
  std::string p = tmp.write(
      "nokey.trc", withHeader("PathFileType 4 (X/Y/Z) x", "DataRate CameraRate NumFrames Units", "60 60 3 mm"));
  EXPECT_INPUT_ERROR(readTrc(p), p + ":3:", "NumMarkers is missing", "NumFrames = \"3\"", "Units = \"mm\"");
  p = tmp.write("first.trc", withHeader("PathFile Type 4", "DataRate NumFrames NumMarkers Units", "60 3 2 mm"));
  EXPECT_INPUT_ERROR(readTrc(p), p + ":1:", "\"PathFileType\"", "found \"PathFile Type 4\"");
  std::string s = smallTrc();
  s.replace(s.find("Frame#"), 6, "Frame");
  p = tmp.write("names.trc", s);
  EXPECT_INPUT_ERROR(readTrc(p), p + ":4:", "found \"Frame\tTime\tA");
  p = tmp.write("time.trc", smallTrc("mm", 3, 2,
                                     "1\t0\t1\t2\t3\t4\t5\t6\n2\t0.5\t1\t2\t3\t4\t5\t6\n"
                                     "3\t0.4\t1\t2\t3\t4\t5\t6\n"));
  EXPECT_INPUT_ERROR(readTrc(p), p + ":9:", "Time 0.4", "does not increase");
}

// Exporters label the time column Time, time or Times (the stair-descent trial's); all read
// alike, and any other label is still refused naming line 4.
TEST(TrcRead, TimeColumnLabelsAsExportersWriteThem) {
  TempDir tmp;
  const MarkerTable ref = readTrc(tmp.write("ref.trc", smallTrc()));
  for (const char* label : {"Times", "time", "TIME"}) {
    std::string text = smallTrc();
    text.replace(text.find("Frame#\tTime\t"), 12, std::string("Frame#\t") + label + "\t");
    const MarkerTable t = readTrc(tmp.write(std::string("t_") + label + ".trc", text));
    EXPECT_EQ(t.names, ref.names) << label;
    EXPECT_EQ(t.times, ref.times) << label;
  }
  std::string bad = smallTrc();
  bad.replace(bad.find("Frame#\tTime\t"), 12, "Frame#\tStamp\t");
  try {
    readTrc(tmp.write("bad.trc", bad));
    FAIL() << "a time column labelled Stamp was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(":4:"), std::string::npos) << e.what();
  }
}
