// A run's output files as one set: after a run there is either its complete previous set or
// its complete new one in the output directory, never a new .mot beside an old or missing .csv.
//
// How: every file is written into a staging directory inside the output directory
// (`<dir>/.rea-stage-<pid>-<n>`, so every move is a rename within one filesystem, also where
// the directory is a mount point); commit() moves them into place. Before the first
// move it checks that nothing is in the way and writes a journal; if a move fails the moves
// done so far are undone, and if the process is killed while moving, the next OutputSet for
// the same directory finishes the journal's moves. Staging directories of processes that no
// longer run are removed then, as are `<name>.tmp` files AtomicFile left for this set's names.
//
//   io::OutputSet out(cfg.output_dir);
//   writeStorage(out.add("walk_ik.mot"), mot);   // add() returns the path to write to
//   writeCsv(out.add("walk_ik_errors.csv"), ...);
//   out.remove("walk_ik_markers_refined.yaml");  // a file of the previous set this run lacks
//   out.commit();                                 // all or nothing; throws InputError
#pragma once

#include "rea/io/error.hpp"

#include <string>
#include <vector>

namespace rea::io {

/// Throws InputError unless `name` is a plain file name: non-empty, at most 255 bytes, not "."
/// or "..", without '/', '\\' or control bytes (a NUL would cut the name short in the OS).
void checkOutputName(const std::string& name);

class OutputSet {
 public:
  /// Outputs go into `dir` (created if missing). Recovers or removes what killed runs left.
  explicit OutputSet(const std::string& dir);
  /// Removes the staging directory unless commit() succeeded.
  ~OutputSet();
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  /// Registers output `name` (checked by checkOutputName, once per set) and returns the
  /// staging path to write it to.
  std::string add(const std::string& name);
  /// Marks `name` of a previous set for removal at commit (an output this run does not make).
  void remove(const std::string& name);
  /// Moves every added file into dir() and removes the marked ones, all or none. Throws
  /// InputError naming the file in the way or the failed move; dir() then holds the old set.
  void commit();

  /// For tests: the first `renames` moves of commit(), then a stop as a killed process would
  /// make (staging directory and journal left for the next OutputSet to recover).
  void simulateKillDuringCommit(int renames);

  const std::string& dir() const { return dir_; }
  /// The final path of `name` in dir().
  std::string finalPath(const std::string& name) const;
  const std::vector<std::string>& names() const { return names_; }

 private:
  void discard() noexcept;
  void commitMoves(int kill_after);

  std::string dir_, stage_;
  std::vector<std::string> names_, removed_;
  bool committed_ = false;
};

}  // namespace rea::io
