// Whole-or-nothing output files.
//
// Why: a run that fails half way (a full disk, an exception in the middle of a writer, a killed
// process) must not leave a truncated .trc/.mot/.csv that the next step reads as if it were
// complete. AtomicFile writes to `path.tmp` and renames it over `path` only on commit(); if
// commit() is never reached the temporary is removed. No fsync: we guard against partial files
// seen by the next program, not against power loss.
#pragma once

#include "rea/io/error.hpp"

#include <Eigen/Core>

#include <cstdio>
#include <string>
#include <vector>

namespace rea::io {

class AtomicFile {
 public:
  /// Opens `path + ".tmp"` for binary writing; throws InputError if it cannot.
  explicit AtomicFile(const std::string& path);
  /// Removes the temporary unless commit() succeeded.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// The stream to write to (valid until commit()).
  std::FILE* stream() { return file_; }
  /// Checks for write errors, closes and renames the temporary onto the target. Throws
  /// InputError (and removes the temporary) on failure.
  void commit();

  const std::string& path() const { return path_; }
  const std::string& tempPath() const { return temp_; }

 private:
  void discard() noexcept;

  std::string path_, temp_;
  std::FILE* file_ = nullptr;
  bool committed_ = false;
};

/// Writes a comma-separated file: one header line (labels joined by commas) and one line per
/// matrix row with `digits` significant digits; NaN is written as "nan". Atomic (see above).
/// Throws InputError if header and matrix disagree in width, a label contains a comma or a
/// newline, a value is infinite, or the file cannot be written.
void writeCsv(const std::string& path, const std::vector<std::string>& header, const Eigen::MatrixXd& matrix,
              int digits = 12);

}  // namespace rea::io
