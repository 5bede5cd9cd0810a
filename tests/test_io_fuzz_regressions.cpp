// Inputs scripts/fuzz.sh found, rebuilt here from generated files (not copied): each once
// crashed or hit undefined behaviour; now each reads cleanly or gives an InputError.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "rea/io/c3d.hpp"
#include "support/c3d_writer.hpp"
#include "test_io_util.hpp"

namespace {

using rea_io_test::readBytes;
using rea_io_test::TempDir;

/// A float C3D of 3 frames, 2 markers, with the residual word of marker 0 in frame 1 set to `w`.
std::string c3dWithResidual(const TempDir& tmp, float w) {
  rea::io::MarkerTable t;
  t.rate = 100;
  t.names = {"A", "B"};
  t.times = Eigen::VectorXd::LinSpaced(3, 0, 0.02);
  for (int f = 0; f < 3; ++f) t.frames.push_back(Eigen::Matrix3Xd::Constant(3, 2, 0.5));
  const std::string path = tmp.file("r.c3d");
  rea_test::writeC3d(path, t);
  std::string bytes = readBytes(path);
  const std::size_t at = bytes.size() - 3 * 2 * 16 + 16 * 2 + 12;  // frame 1, marker 0, word 4
  std::memcpy(&bytes[at], &w, 4);
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

// fuzz_c3d, first minute: a residual word of 1.28e16 was converted to int (undefined).
TEST(FuzzRegressions, HugeFloatResidualWordIsRead) {
  TempDir tmp;
  const rea::io::C3dFile f = rea::io::readC3d(c3dWithResidual(tmp, 1.27807e16f));
  EXPECT_TRUE(f.points.frames[1].col(0).allFinite());
  EXPECT_NEAR(f.points.frames[1](0, 0), 0.5, 1e-6);
}

// The same word as NaN passed the "w < 0 means missing" test and was converted too.
TEST(FuzzRegressions, NanResidualWordMeansMissing) {
  TempDir tmp;
  const rea::io::C3dFile f = rea::io::readC3d(c3dWithResidual(tmp, NAN));
  EXPECT_TRUE(f.points.frames[1].col(0).array().isNaN().all());
  EXPECT_TRUE(f.points.frames[1].col(1).allFinite());
}

}  // namespace
