// Whole-or-nothing outputs: AtomicFile, writeCsv, and the TRC/MOT writers built on it.
#include "rea/io/atomic_file.hpp"
#include "rea/io/storage.hpp"
#include "rea/io/trc.hpp"

#include <gtest/gtest.h>

#include <sys/resource.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using rea::io::AtomicFile;
using rea::io::InputError;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(REA_BINARY_DIR) / "test_io_atomic_file.d";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  fs::remove_all(p);
  fs::remove(p.string() + ".tmp");
  return p;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

rea::io::MarkerTable bigTable() {
  rea::io::MarkerTable t;
  t.rate = 100;
  t.names = {"A", "B", "C"};
  t.times.resize(2000);
  for (int f = 0; f < 2000; ++f) {
    t.times[f] = f / 100.0;
    t.frames.push_back(Eigen::Matrix3Xd::Constant(3, 3, 0.1 * f + 1));
  }
  return t;
}

// Makes every write beyond `bytes` fail with EFBIG (instead of killing us with SIGXFSZ).
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &saved_);
    old_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit limit = saved_;
    limit.rlim_cur = bytes;
    setrlimit(RLIMIT_FSIZE, &limit);
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &saved_);
    std::signal(SIGXFSZ, old_);
  }

 private:
  rlimit saved_{};
  void (*old_)(int) = nullptr;
};

}  // namespace

TEST(AtomicFile, CommitRenamesIntoPlace) {
  const fs::path p = scratch("a.txt");
  {
    AtomicFile f(p.string());
    std::fputs("hello\n", f.stream());
    EXPECT_TRUE(fs::exists(f.tempPath()));
    EXPECT_FALSE(fs::exists(p));
    f.commit();
  }
  EXPECT_EQ(slurp(p), "hello\n");
  EXPECT_FALSE(fs::exists(p.string() + ".tmp"));
}

TEST(AtomicFile, AbandonedWriteLeavesNothing) {
  const fs::path p = scratch("b.txt");
  try {
    AtomicFile f(p.string());
    std::fputs("half", f.stream());
    throw std::runtime_error("writer failed");
  } catch (const std::runtime_error&) {}
  EXPECT_FALSE(fs::exists(p));
  EXPECT_FALSE(fs::exists(p.string() + ".tmp"));
}

TEST(AtomicFile, FailedRenameRemovesTemporary) {
  const fs::path p = scratch("dir_target");
  fs::create_directories(p / "child");  // rename of a file onto a non-empty directory fails
  AtomicFile f(p.string());
  std::fputs("x", f.stream());
  EXPECT_THROW(f.commit(), InputError);
  EXPECT_FALSE(fs::exists(p.string() + ".tmp"));
  EXPECT_TRUE(fs::is_directory(p));
}

TEST(AtomicFile, UnwritableDirectoryThrows) {
  EXPECT_THROW(AtomicFile("/nonexistent-dir/x.trc"), InputError);
  EXPECT_THROW(rea::io::writeTrc("/nonexistent-dir/x.trc", bigTable()), InputError);
}

TEST(AtomicFile, WriteErrorMidFileLeavesNoFileAndNoTemp) {
  const fs::path trc = scratch("big.trc");
  const fs::path mot = scratch("big.mot");
  const fs::path csv = scratch("big.csv");
  rea::io::Storage st;
  st.labels = {"a", "b"};
  st.time = Eigen::VectorXd::LinSpaced(5000, 0, 1);
  st.data = Eigen::MatrixXd::Constant(5000, 2, 1.25);
  {
    FileSizeLimit limit(4096);
    EXPECT_THROW(rea::io::writeTrc(trc.string(), bigTable()), InputError);
    EXPECT_THROW(rea::io::writeStorage(mot.string(), st), InputError);
    EXPECT_THROW(rea::io::writeCsv(csv.string(), {"a", "b"}, st.data), InputError);
  }
  for (const fs::path& p : {trc, mot, csv}) {
    EXPECT_FALSE(fs::exists(p)) << p;
    EXPECT_FALSE(fs::exists(p.string() + ".tmp")) << p;
  }
}

TEST(AtomicFile, FailedRewriteKeepsThePreviousFile) {
  const fs::path p = scratch("keep.csv");
  rea::io::writeCsv(p.string(), {"x"}, Eigen::MatrixXd::Ones(1, 1));
  const std::string before = slurp(p);
  {
    FileSizeLimit limit(4096);
    EXPECT_THROW(rea::io::writeCsv(p.string(), {"x"}, Eigen::MatrixXd::Ones(5000, 1)), InputError);
  }
  EXPECT_EQ(slurp(p), before);
  EXPECT_FALSE(fs::exists(p.string() + ".tmp"));
}

TEST(WriteCsv, FormatAndValidation) {
  const fs::path p = scratch("m.csv");
  Eigen::MatrixXd m(2, 2);
  m << 1, 0.5, std::nan(""), -2;
  rea::io::writeCsv(p.string(), {"t", "v"}, m);
  EXPECT_EQ(slurp(p), "t,v\n1,0.5\nnan,-2\n");
  EXPECT_THROW(rea::io::writeCsv(p.string(), {"t"}, m), InputError);
  EXPECT_THROW(rea::io::writeCsv(p.string(), {"t,x", "v"}, m), InputError);
  m(0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(rea::io::writeCsv(p.string(), {"t", "v"}, m), InputError);
}
