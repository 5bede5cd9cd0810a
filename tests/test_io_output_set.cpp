// Result sets: outputs land inside their directory, all or none; a failure keeps the previous
// set whole; what a killed run left is finished or removed by the next one.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "rea/io/atomic_file.hpp"
#include "rea/io/output_set.hpp"
#include "test_io_util.hpp"

namespace {

namespace fs = std::filesystem;
using rea::io::InputError;
using rea::io::OutputSet;
using rea_io_test::readBytes;
using rea_io_test::TempDir;

void write(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

/// Files of `dir` and its parent whose names say they are staging or temporary.
int leftovers(const fs::path& dir) {
  int n = 0;
  for (const auto& d : {dir, dir.parent_path()})
    for (const auto& e : fs::directory_iterator(d)) {
      const std::string name = e.path().filename().string();
      const bool tmp = name.size() > 4 && name.substr(name.size() - 4) == ".tmp";
      n += name.find(".rea-stage-") != std::string::npos || tmp;
    }
  return n;
}

/// A previous result set: a.mot = "old a", b.csv = "old b".
fs::path previousSet(const TempDir& tmp) {
  const fs::path dir = fs::path(tmp.file("out"));
  fs::create_directories(dir);
  write((dir / "a.mot").string(), "old a");
  write((dir / "b.csv").string(), "old b");
  return dir;
}

TEST(OutputSet, CommitReplacesTheWholeSet) {
  TempDir tmp;
  const fs::path dir = previousSet(tmp);
  OutputSet set(dir.string());
  write(set.add("a.mot"), "new a");
  write(set.add("b.csv"), "new b");
  EXPECT_EQ(readBytes((dir / "a.mot").string()), "old a");  // nothing visible before commit
  set.commit();
  EXPECT_EQ(readBytes((dir / "a.mot").string()), "new a");
  EXPECT_EQ(readBytes((dir / "b.csv").string()), "new b");
  EXPECT_EQ(leftovers(dir), 0);
}

TEST(OutputSet, WritersThroughAtomicFileWorkInTheStagingDirectory) {
  TempDir tmp;
  const fs::path dir = previousSet(tmp);
  OutputSet set(dir.string());
  rea::io::writeCsv(set.add("b.csv"), {"x"}, Eigen::MatrixXd::Ones(2, 1));
  set.commit();
  EXPECT_EQ(readBytes((dir / "b.csv").string()), "x\n1\n1\n");
  EXPECT_EQ(readBytes((dir / "a.mot").string()), "old a");  // not part of this set
}

TEST(OutputSet, FailureBeforeCommitKeepsThePreviousSet) {
  TempDir tmp;
  const fs::path dir = previousSet(tmp);
  {
    OutputSet set(dir.string());
    write(set.add("a.mot"), "new a");
    // b.csv is never written: the run failed (an exception) before commit.
  }
  EXPECT_EQ(readBytes((dir / "a.mot").string()), "old a");
  EXPECT_EQ(readBytes((dir / "b.csv").string()), "old b");
  EXPECT_EQ(leftovers(dir), 0);
}

TEST(OutputSet, DirectoryInTheWayFailsTheCommitAndKeepsThePreviousSet) {
  TempDir tmp;
  const fs::path dir = previousSet(tmp);
  fs::create_directory(dir / "c.trc");
  OutputSet set(dir.string());
  write(set.add("a.mot"), "new a");
  write(set.add("b.csv"), "new b");
  write(set.add("c.trc"), "new c");
  EXPECT_INPUT_ERROR(set.commit(), (dir / "c.trc").string(), "directory", "in the way", "nothing was replaced");
  EXPECT_EQ(readBytes((dir / "a.mot").string()), "old a");
  EXPECT_EQ(readBytes((dir / "b.csv").string()), "old b");
}

TEST(OutputSet, AnOutputRegisteredButNeverWrittenFailsTheCommit) {
  TempDir tmp;
  const fs::path dir = previousSet(tmp);
  OutputSet set(dir.string());
  write(set.add("a.mot"), "new a");
  set.add("b.csv");
  EXPECT_INPUT_ERROR(set.commit(), "b.csv", "never written");
  EXPECT_EQ(readBytes((dir / "a.mot").string()), "old a");
}

TEST(OutputSet, RemovedNamesOfThePreviousSetGoAtCommit) {
  TempDir tmp;
  const fs::path dir = previousSet(tmp);
  OutputSet set(dir.string());
  write(set.add("a.mot"), "new a");
  set.remove("b.csv");
  EXPECT_TRUE(fs::exists(dir / "b.csv"));
  set.commit();
  EXPECT_FALSE(fs::exists(dir / "b.csv"));
}

TEST(OutputSet, NamesThatWouldLeaveTheDirectoryAreErrors) {
  TempDir tmp;
  OutputSet set(tmp.file("out"));
  EXPECT_INPUT_ERROR(set.add("../x.mot"), "path separator", "inside the output directory");
  EXPECT_INPUT_ERROR(set.add("sub/x.mot"), "path separator");
  EXPECT_INPUT_ERROR(set.add(".."), "directory reference");
  EXPECT_INPUT_ERROR(set.add(""), "empty");
  EXPECT_INPUT_ERROR(set.add(std::string("wa\0lk.mot", 9)), "control byte", "wa\\x00lk.mot");
  set.add("x.mot");
  EXPECT_INPUT_ERROR(set.add("x.mot"), "written twice");
}

TEST(OutputSet, KilledRunWithoutJournalIsRemovedByTheNextRun) {
  TempDir tmp;
  const fs::path dir = previousSet(tmp);
  // What a run killed while writing leaves: a staging directory of a process that is gone
  // (pid 2^22 + 1 is above Linux's default pid_max) and an AtomicFile temporary.
  const fs::path stale = dir / ".rea-stage-4194305-0";
  fs::create_directory(stale);
  write((stale / "a.mot").string(), "half");
  write((dir / "a.mot.tmp").string(), "half");
  OutputSet set(dir.string());
  EXPECT_FALSE(fs::exists(stale));
  write(set.add("a.mot"), "new a");
  EXPECT_FALSE(fs::exists(dir / "a.mot.tmp"));
  EXPECT_EQ(readBytes((dir / "a.mot").string()), "old a");
}

TEST(OutputSet, KilledCommitIsFinishedByTheNextRun) {
  TempDir tmp;
  const fs::path dir = previousSet(tmp);
  // Killed after moving a.mot into place, before b.csv: the journal lists both.
  const fs::path stale = dir / ".rea-stage-4194305-0";
  fs::create_directories(stale / ".old");
  write((dir / "a.mot").string(), "new a");
  write((stale / "b.csv").string(), "new b");
  write((stale / ".commit").string(), "add a.mot\nadd b.csv\n");
  OutputSet set(dir.string());
  EXPECT_EQ(readBytes((dir / "a.mot").string()), "new a");
  EXPECT_EQ(readBytes((dir / "b.csv").string()), "new b");
  EXPECT_FALSE(fs::exists(stale));
}

// A kill at every point of a commit (before the journal's first move, between any two renames,
// after the last) leaves a state the next OutputSet turns into one complete set: the old one
// when no move had begun, else the new one; never a mix, and nothing of the staging left.
TEST(OutputSet, AKillAtEveryRenameIsRecoveredToOneCompleteSet) {
  for (int k = 0; k <= 6; ++k) {  // a.mot, b.csv: save old + place new each; c.txt new; d removed
    SCOPED_TRACE("killed after rename " + std::to_string(k));
    TempDir tmp;
    const fs::path dir = previousSet(tmp);
    write((dir / "d.old").string(), "old d");
    {
      OutputSet set(dir.string());
      write(set.add("a.mot"), "new a");
      write(set.add("b.csv"), "new b");
      write(set.add("c.txt"), "new c");
      set.remove("d.old");
      set.simulateKillDuringCommit(k);
    }
    // The killed process is gone: its staging directory now names a pid that does not run.
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().filename().string().rfind(".rea-stage-", 0) == 0) fs::rename(e.path(), dir / ".rea-stage-4194305-0");
    { OutputSet next(dir.string()); }
    EXPECT_EQ(readBytes((dir / "a.mot").string()), "new a");
    EXPECT_EQ(readBytes((dir / "b.csv").string()), "new b");
    EXPECT_EQ(readBytes((dir / "c.txt").string()), "new c");
    EXPECT_FALSE(fs::exists(dir / "d.old"));
    EXPECT_EQ(leftovers(dir), 0);
  }
}

TEST(ErrorMessages, ControlBytesAreEscapedSoANulDoesNotCutTheMessage) {
  static const char raw[] = "cell 'a\0b\x1b[2J' bad";
  const InputError e(std::string(raw, sizeof raw - 1));
  EXPECT_STREQ(e.what(), "cell 'a\\x00b\\x1b[2J' bad");
}

}  // namespace
