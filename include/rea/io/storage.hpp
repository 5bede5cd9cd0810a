// OpenSim .mot / .sto files (Storage): a header, "endheader", a label row and numeric rows.
//
// Header lines are kept as key/value pairs: "key=value" (OpenSim) and "key value" (SIMM style,
// e.g. "datarows 901", "range 0 15"). A first line that is neither is the file's name.
// Count fields are checked against the data:
//  * nRows / datarows disagreeing with the rows actually present is repaired (the rows present
//    are used) and a warning says what was repaired; so are nColumns / datacolumns and "range"
//    disagreeing with the labels and the time column. (subject02_running_grf.mot claims 901
//    rows over 0-15 s and holds 601 rows over 0-10 s.)
//  * A missing "endheader", a row with a different number of cells than labels, non-numeric
//    cells, an empty file or a decreasing time column throw InputError naming file and line.
// Cells may hold "nan" (OpenSim writes it for undefined values); it is read as NaN.
#pragma once

#include "rea/io/error.hpp"

#include <Eigen/Core>

#include <string>
#include <utility>
#include <vector>

namespace rea::io {

struct Storage {
  std::string name;                                         ///< first header line when it is a bare title
  std::string timeLabel = "time";                           ///< label of the first column
  std::vector<std::string> labels;                          ///< data column labels (time column excluded)
  Eigen::VectorXd time;                                     ///< first column, one entry per row
  Eigen::MatrixXd data;                                     ///< rows x labels.size()
  bool inDegrees = false;                                   ///< header inDegrees=yes
  bool inDegreesGiven = false;                              ///< whether the header stated inDegrees at all
  std::vector<std::pair<std::string, std::string>> header;  ///< all key/value header lines

  int numRows() const { return static_cast<int>(time.size()); }
  int numColumns() const { return static_cast<int>(labels.size()); }
  /// Index of a data column by exact label, or -1.
  int columnIndex(const std::string& label) const;
  /// A data column by label; throws InputError naming the label if absent.
  Eigen::VectorXd column(const std::string& label) const;
  /// Header value by key (first match), or empty string.
  std::string headerValue(const std::string& key) const;
};

/// Reads a .mot/.sto file. Repairs are described in *warnings when given.
Storage readStorage(const std::string& path, Warnings* warnings = nullptr);

/// The named columns of `s` at `times` (times.size() x columns.size()), linear between rows.
/// InputError naming `path` when the rows' times do not increase strictly, fewer than two rows,
/// a column is missing, or `times` reaches beyond the rows (1 µs of slack).
Eigen::MatrixXd sampleColumns(const Storage& s, const std::vector<std::string>& columns, const Eigen::VectorXd& times,
                              const std::string& path);

/// Writes an OpenSim 4 storage file the GUI opens: name line, version=1, nRows, nColumns
/// (time included), inDegrees, endheader, tab-separated label row and rows with `digits`
/// significant digits. Throws InputError on inconsistent sizes or write errors.
void writeStorage(const std::string& path, const Storage& storage, int digits = 12);

}  // namespace rea::io
