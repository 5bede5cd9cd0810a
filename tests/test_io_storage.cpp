#include "rea/io/storage.hpp"

#include "test_io_util.hpp"

#include <cmath>
#include <limits>

using namespace rea::io;
using rea_io_test::TempDir;

namespace {
std::string mot(const std::string& header, const std::string& body) {
  return header + "endheader\ntime\ta\tb\n" + body;
}
}  // namespace

TEST(StorageRead, OpenSimHeaderAndData) {
  TempDir tmp;
  Warnings w;
  const Storage s = readStorage(
      tmp.write("a.mot", mot("trial\nversion=1\nnRows=2\nnColumns=3\ninDegrees=yes\n", "0\t1\t2\n0.5\t3\tnan\n")), &w);
  EXPECT_TRUE(w.empty());
  EXPECT_EQ(s.name, "trial");
  EXPECT_TRUE(s.inDegrees);
  EXPECT_TRUE(s.inDegreesGiven);
  ASSERT_EQ(s.numRows(), 2);
  ASSERT_EQ(s.numColumns(), 2);
  EXPECT_EQ(s.labels[1], "b");
  EXPECT_DOUBLE_EQ(s.time[1], 0.5);
  EXPECT_DOUBLE_EQ(s.column("a")[1], 3);
  EXPECT_TRUE(std::isnan(s.data(1, 1)));
  EXPECT_EQ(s.headerValue("version"), "1");
  EXPECT_INPUT_ERROR(s.column("zz"), "zz");
}

TEST(StorageRead, CountsDisagreeingAreRepairedWithWarning) {
  TempDir tmp;
  Warnings w;
  const Storage s =
      readStorage(tmp.write("a.mot", mot("name x\ndatacolumns 4\ndatarows 9\nrange 0 15\n", "0 1 2\n1 3 4\n")), &w);
  EXPECT_EQ(s.numRows(), 2);
  EXPECT_FALSE(s.inDegreesGiven);
  ASSERT_EQ(w.size(), 3u);
  EXPECT_NE(w[0].find("datarows says 9 rows but the file holds 2; repaired"), std::string::npos) << w[0];
  EXPECT_NE(w[1].find("datacolumns says 4"), std::string::npos);
  EXPECT_NE(w[2].find("range 0 15"), std::string::npos);
}

TEST(StorageErrors, BadInputsNameFileLineAndField) {
  TempDir tmp;
  std::string p = tmp.write("noend.mot", "x\nnRows=1\ntime\ta\n0\t1\n");
  EXPECT_INPUT_ERROR(readStorage(p), p, "endheader");
  p = tmp.write("cell.mot", mot("x\n", "0\t1\t2\n0.1\t1\tfoo\n"));
  EXPECT_INPUT_ERROR(readStorage(p), p, ":5:", "\"b\"", "foo", "not a number");
  p = tmp.write("short.mot", mot("x\n", "0\t1\t2\n0.1\t1\n"));
  EXPECT_INPUT_ERROR(readStorage(p), ":5:", "expected 3", "found 2");
  p = tmp.write("long.mot", mot("x\n", "0\t1\t2\t4\n"));
  EXPECT_INPUT_ERROR(readStorage(p), ":4:", "expected 3", "found 4");
  p = tmp.write("nodata.mot", mot("x\n", ""));
  EXPECT_INPUT_ERROR(readStorage(p), p, "no data rows");
  p = tmp.write("nolabels.mot", "x\nendheader\n\n");
  EXPECT_INPUT_ERROR(readStorage(p), "label row");
  p = tmp.write("numlabels.mot", "x\nendheader\n0\t1\n");
  EXPECT_INPUT_ERROR(readStorage(p), ":3:", "label row");
  p = tmp.write("deg.mot", mot("inDegrees=maybe\n", "0 1 2\n"));
  EXPECT_INPUT_ERROR(readStorage(p), "inDegrees", "yes or no");
  p = tmp.write("nrows.mot", mot("nRows=many\n", "0 1 2\n"));
  EXPECT_INPUT_ERROR(readStorage(p), "nRows", "not an integer");
  p = tmp.write("time.mot", mot("x\n", "1 1 2\n0.5 1 2\n"));
  EXPECT_INPUT_ERROR(readStorage(p), ":5:", "smaller");
  p = tmp.write("inf.mot", mot("x\n", "0 inf 2\n"));
  EXPECT_INPUT_ERROR(readStorage(p), ":4:", "inf");
  EXPECT_INPUT_ERROR(readStorage(tmp.file("absent.mot")), "absent.mot", "cannot open");
}

TEST(StorageRoundTrip, WriteReadIsExact) {
  Storage s;
  s.name = "roundtrip";
  s.labels = {"hip_flexion_r", "knee_angle_r", "ground_force_vy"};
  s.inDegrees = true;
  s.time = Eigen::VectorXd::LinSpaced(11, 0.0, 1.0 / 6.0);
  s.data.resize(11, 3);
  for (int r = 0; r < 11; ++r) s.data.row(r) << std::sin(r * 0.3) * 57.29577951308232, -1.0 / (r + 3), 700.0 + r * 1e-9;
  s.data(4, 2) = std::numeric_limits<double>::quiet_NaN();
  TempDir tmp;
  const std::string p = tmp.file("rt.sto");
  writeStorage(p, s, 17);
  Warnings w;
  const Storage r = readStorage(p, &w);
  EXPECT_TRUE(w.empty());
  EXPECT_EQ(r.name, "roundtrip");
  EXPECT_TRUE(r.inDegrees);
  EXPECT_EQ(r.labels, s.labels);
  EXPECT_EQ(r.headerValue("version"), "1");
  EXPECT_EQ(r.headerValue("nRows"), "11");
  EXPECT_EQ(r.headerValue("nColumns"), "4");
  ASSERT_EQ(r.numRows(), 11);
  for (int i = 0; i < 11; ++i) {
    EXPECT_EQ(r.time[i], s.time[i]);
    for (int c = 0; c < 3; ++c) {
      if (std::isnan(s.data(i, c)))
        EXPECT_TRUE(std::isnan(r.data(i, c)));
      else
        EXPECT_EQ(r.data(i, c), s.data(i, c));
    }
  }
  // The file is what the OpenSim GUI expects: header lines, then a tab-separated label row.
  const std::string text = rea_io_test::readBytes(p);
  EXPECT_EQ(text.rfind("roundtrip\nversion=1\nnRows=11\nnColumns=4\ninDegrees=yes\nendheader\n"
                       "time\thip_flexion_r\tknee_angle_r\tground_force_vy\n",
                       0),
            0u);
  Storage bad = s;
  bad.labels.pop_back();
  EXPECT_INPUT_ERROR(writeStorage(tmp.file("bad.sto"), bad), "bad.sto", "labels");
  Storage inf = s;
  inf.data(0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_INPUT_ERROR(writeStorage(tmp.file("inf.sto"), inf), "inf.sto", "infinite");
}

// sampleColumns: a linear signal is reproduced exactly between and at the rows, in the order the
// columns are asked for; times out of order, a missing column and a time beyond the rows are
// errors naming the file.
TEST(StorageSample, LinearBetweenRowsAndErrorsNameTheFile) {
  Storage s;
  s.labels = {"a", "b"};
  s.time = Eigen::VectorXd::LinSpaced(11, 0.0, 1.0);
  s.data.resize(11, 2);
  for (int i = 0; i < 11; ++i) s.data.row(i) << 2.0 * s.time[i] + 1.0, -3.0 * s.time[i];
  const Eigen::VectorXd times = (Eigen::VectorXd(4) << 0.0, 0.137, 0.5, 1.0).finished();
  const Eigen::MatrixXd q = sampleColumns(s, {"b", "a"}, times, "m.mot");
  ASSERT_EQ(q.rows(), 4);
  for (int f = 0; f < 4; ++f) {
    EXPECT_NEAR(q(f, 0), -3.0 * times[f], 1e-14);
    EXPECT_NEAR(q(f, 1), 2.0 * times[f] + 1.0, 1e-14);
  }
  const auto message = [&](const Storage& st, const std::vector<std::string>& c, const Eigen::VectorXd& t) {
    try {
      sampleColumns(st, c, t, "m.mot");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(message(s, {"c"}, times).find("m.mot: no column 'c'"), std::string::npos);
  EXPECT_NE(message(s, {"a"}, Eigen::VectorXd::Constant(1, 1.5)).find("m.mot: covers"), std::string::npos);
  Storage back = s;
  back.time[5] = back.time[4];
  EXPECT_NE(message(back, {"a"}, times).find("m.mot: data row 6"), std::string::npos);
}

TEST(StorageRealData, WalkingGrf) {
  REA_REQUIRE_SHARED(path, "data/walking-subject01/subject01_walk1_grf.mot");
  Warnings w;
  const Storage s = readStorage(path, &w);
  EXPECT_TRUE(w.empty()) << (w.empty() ? "" : w[0]);
  EXPECT_EQ(s.numRows(), 1501);
  EXPECT_EQ(s.numColumns(), 18);
  EXPECT_DOUBLE_EQ(s.time[1500], 2.5);
  EXPECT_GE(s.columnIndex("1_ground_torque_z"), 0);
}

TEST(StorageRealData, RunningGrfHeaderRepairedWithWarning) {
  REA_REQUIRE_SHARED(path, "data/running-subject02/subject02_running_grf.mot");
  Warnings w;
  const Storage s = readStorage(path, &w);
  EXPECT_EQ(s.numRows(), 601);
  EXPECT_EQ(s.numColumns(), 41);
  EXPECT_DOUBLE_EQ(s.time[600], 10.0);
  EXPECT_EQ(s.labels[0], "pelvis_tx");  // padded labels are trimmed
  bool rowsWarned = false;
  for (const auto& m : w)
    rowsWarned = rowsWarned || (m.find("901") != std::string::npos && m.find("601") != std::string::npos &&
                                m.find("repaired") != std::string::npos);
  EXPECT_TRUE(rowsWarned);
  // The 23 joint-angle columns are all zero.
  EXPECT_EQ(s.data.leftCols(23).cwiseAbs().maxCoeff(), 0.0);
}

TEST(StorageRealData, OpenSimIkResultWithSimmHeader) {
  REA_REQUIRE_SHARED(path, "data/walking-subject01/subject01_walk1_ik.mot");
  Warnings w;
  const Storage s = readStorage(path, &w);
  EXPECT_TRUE(w.empty()) << (w.empty() ? "" : w[0]);
  EXPECT_EQ(s.numRows(), 211);
  EXPECT_EQ(s.numColumns(), 164);
  EXPECT_EQ(s.name, "first trial");
  EXPECT_DOUBLE_EQ(s.time[0], 0.5);
  EXPECT_GE(s.columnIndex("knee_angle_r"), 0);
}
