#include "rea/io/output_set.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <filesystem>
#include <fstream>

namespace rea::io {
namespace fs = std::filesystem;
namespace {

constexpr const char* kJournal = ".commit";
constexpr const char* kOld = ".old";

/// The directory without a trailing separator, so that it has a file name and a parent.
fs::path normalDir(const std::string& dir) {
  fs::path p = fs::absolute(dir.empty() ? "." : dir).lexically_normal();
  if (p.filename().empty() && p.has_parent_path() && p != p.root_path()) p = p.parent_path();
  return p;
}

/// Staging lives inside the output directory, so every move is a rename within one filesystem
/// (a directory that is a mount point can be written into).
constexpr const char* kStagePrefix = ".rea-stage-";

bool processRuns(long pid) { return pid > 0 && (::kill(pid_t(pid), 0) == 0 || errno == EPERM); }

std::string reason(const std::error_code& ec) { return ec.message(); }

/// What commit() is about to do, so a killed commit can be finished by the next run.
struct Journal {
  std::vector<std::string> added, removed;
};

void writeJournal(const fs::path& stage, const Journal& j) {
  const fs::path tmp = stage / (std::string(kJournal) + ".tmp");
  {
    std::ofstream out(tmp, std::ios::binary);
    for (const auto& n : j.added) out << "add " << n << "\n";
    for (const auto& n : j.removed) out << "remove " << n << "\n";
    if (!out.flush()) throw InputError(tmp.string() + ": cannot write the commit journal");
  }
  std::error_code ec;
  fs::rename(tmp, stage / kJournal, ec);
  if (ec) throw InputError(tmp.string() + ": cannot write the commit journal: " + reason(ec));
}

Journal readJournal(const fs::path& file) {
  Journal j;
  std::ifstream in(file, std::ios::binary);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("add ", 0) == 0) j.added.push_back(line.substr(4));
    if (line.rfind("remove ", 0) == 0) j.removed.push_back(line.substr(7));
  }
  return j;
}

/// Finishes the moves a killed commit journaled (idempotent); errors are left for the next run.
void rollForward(const fs::path& stage, const fs::path& dir) {
  const Journal j = readJournal(stage / kJournal);
  std::error_code ec;
  for (const auto& n : j.added)
    if (fs::exists(stage / n, ec)) fs::rename(stage / n, dir / n, ec);
  for (const auto& n : j.removed) fs::remove(dir / n, ec);
}

/// Staging directories of processes that no longer run: finish journaled commits, drop the rest.
void recoverStale(const fs::path& dir) {
  const std::string prefix = kStagePrefix;
  std::error_code ec;
  std::vector<fs::path> stale;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const long pid = std::atol(name.c_str() + prefix.size());
    if (pid == long(::getpid()) || processRuns(pid)) continue;
    stale.push_back(e.path());
  }
  for (const fs::path& s : stale) {
    if (fs::exists(s / kJournal, ec)) rollForward(s, dir);
    fs::remove_all(s, ec);
  }
}

std::atomic<int> g_sets{0};

}  // namespace

void checkOutputName(const std::string& name) {
  const auto control =
      std::find_if(name.begin(), name.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; });
  std::string why;
  if (name.empty())
    why = "is empty";
  else if (name.size() > 255)
    why = "is longer than 255 bytes";
  else if (name == "." || name == "..")
    why = "is a directory reference";
  else if (name.find_first_of("/\\") != std::string::npos)
    why = "contains a path separator";
  else if (control != name.end())
    why = "contains a control byte";
  if (!why.empty())
    throw InputError("output name '" + name + "' " + why +
                     " (expected a plain file name: outputs stay inside the output directory)");
}

OutputSet::OutputSet(const std::string& dir) {
  const fs::path d = normalDir(dir);
  dir_ = d.string();
  std::error_code ec;
  fs::create_directories(d, ec);
  if (ec || !fs::is_directory(d))
    throw InputError(dir_ + ": cannot create the output directory" + (ec ? ": " + reason(ec) : ""));
  recoverStale(d);
  const fs::path stage = d / (std::string(kStagePrefix) + std::to_string(::getpid()) + "-" + std::to_string(g_sets++));
  fs::remove_all(stage, ec);
  fs::create_directory(stage, ec);
  if (ec) throw InputError(stage.string() + ": cannot create the staging directory: " + reason(ec));
  stage_ = stage.string();
}

OutputSet::~OutputSet() {
  if (!committed_) discard();
}

void OutputSet::discard() noexcept {
  std::error_code ec;
  fs::remove_all(stage_, ec);
}

std::string OutputSet::finalPath(const std::string& name) const { return (fs::path(dir_) / name).string(); }

std::string OutputSet::add(const std::string& name) {
  checkOutputName(name);
  if (std::find(names_.begin(), names_.end(), name) != names_.end())
    throw InputError(finalPath(name) + ": written twice in one result set");
  names_.push_back(name);
  std::error_code ec;
  fs::remove(fs::path(dir_) / (name + ".tmp"), ec);  // left by a killed AtomicFile
  return (fs::path(stage_) / name).string();
}

void OutputSet::remove(const std::string& name) {
  checkOutputName(name);
  if (std::find(names_.begin(), names_.end(), name) == names_.end()) removed_.push_back(name);
}

namespace {

/// One file's moves, recorded so that a failed commit can put the old file back.
struct Move {
  std::string name;
  bool old_saved = false, new_placed = false;
};

void checkNothingInTheWay(const fs::path& dir, const fs::path& stage, const std::vector<std::string>& names) {
  std::error_code ec;
  for (const auto& n : names) {
    if (!fs::is_regular_file(stage / n, ec))
      throw InputError((dir / n).string() + ": output was never written (nothing was replaced)");
    const fs::file_status st = fs::symlink_status(dir / n, ec);
    if (fs::exists(st) && !fs::is_regular_file(st))
      throw InputError((dir / n).string() +
                       ": a directory or other non-file is in the way "
                       "(nothing was replaced)");
  }
}

void undo(const fs::path& dir, const fs::path& stage, std::vector<Move>& moves) {
  std::error_code ec;
  for (auto it = moves.rbegin(); it != moves.rend(); ++it) {
    if (it->new_placed) fs::rename(dir / it->name, stage / it->name, ec);
    if (it->old_saved) fs::rename(stage / kOld / it->name, dir / it->name, ec);
  }
}

}  // namespace

void OutputSet::commit() { commitMoves(-1); }

void OutputSet::simulateKillDuringCommit(int renames) { commitMoves(renames); }

void OutputSet::commitMoves(int kill_after) {
  if (committed_) throw InputError(dir_ + ": result set committed twice");
  const fs::path dir(dir_), stage(stage_), old = fs::path(stage_) / kOld;
  checkNothingInTheWay(dir, stage, names_);
  writeJournal(stage, Journal{names_, removed_});
  std::error_code ec;
  fs::create_directory(old, ec);
  std::vector<Move> moves;
  auto fail = [&](const std::string& name, std::error_code why) {
    undo(dir, stage, moves);
    fs::remove(stage / kJournal, ec);
    throw InputError((dir / name).string() + ": cannot move into place: " + reason(why) +
                     " (the previous result set was kept)");
  };
  int renames = 0;
  auto killed = [&] {  // a test's simulated kill: stop as the process would, leaving everything
    if (kill_after < 0 || renames++ < kill_after) return false;
    committed_ = true;  // nothing is discarded: the next OutputSet recovers
    return true;
  };
  if (killed()) return;
  for (const auto& n : names_) {
    moves.push_back({n});
    if (fs::exists(dir / n, ec)) {
      fs::rename(dir / n, old / n, ec);
      if (ec) fail(n, ec);
      moves.back().old_saved = true;
      if (killed()) return;
    }
    fs::rename(stage / n, dir / n, ec);
    if (ec) fail(n, ec);
    moves.back().new_placed = true;
    if (killed()) return;
  }
  for (const auto& n : removed_) {
    if (!fs::exists(dir / n, ec)) continue;
    moves.push_back({n});
    fs::rename(dir / n, old / n, ec);
    if (ec) fail(n, ec);
    moves.back().old_saved = true;
    if (killed()) return;
  }
  committed_ = true;
  discard();
}

}  // namespace rea::io
