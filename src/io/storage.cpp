#include "rea/io/storage.hpp"

#include "rea/io/atomic_file.hpp"

#include "text_util.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace rea::io {

using namespace detail;

int Storage::columnIndex(const std::string& label) const {
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (labels[i] == label) return static_cast<int>(i);
  return -1;
}

Eigen::VectorXd Storage::column(const std::string& label) const {
  const int c = columnIndex(label);
  if (c < 0)
    throw InputError("Storage" + (name.empty() ? std::string() : " " + quote(name)) + ": no column labelled " +
                     quote(label));
  return data.col(c);
}

std::string Storage::headerValue(const std::string& key) const {
  for (const auto& kv : header)
    if (kv.first == key) return kv.second;
  return {};
}

namespace {

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

}  // namespace

Storage readStorage(const std::string& path, Warnings* warnings) {
  const std::vector<std::string> lines = splitLines(readWholeFile(path));
  Storage st;
  std::size_t li = 0;
  bool ended = false;
  for (; li < lines.size(); ++li) {
    const std::string t = trim(lines[li]);
    if (toLower(t) == "endheader") {
      ended = true;
      ++li;
      break;
    }
    if (t.empty() || t[0] == '#') continue;
    const auto eq = t.find('=');
    if (eq != std::string::npos) {
      st.header.emplace_back(trim(t.substr(0, eq)), trim(t.substr(eq + 1)));
      continue;
    }
    const auto words = splitWhitespace(t);
    static const char* simmKeys[] = {"name",      "datacolumns", "datarows", "range",
                                     "otherdata", "wndata",      "units",    "version"};
    bool simm = false;
    for (const char* k : simmKeys) simm = simm || toLower(words[0]) == k;
    if (simm) {
      st.header.emplace_back(words[0], trim(t.substr(words[0].size())));
      if (toLower(words[0]) == "name" && st.name.empty()) st.name = trim(t.substr(4));
    } else if (li == 0) {
      st.name = t;
    } else {
      st.header.emplace_back(t, "");
    }
  }
  if (!ended)
    throw InputError(path + ": no \"endheader\" line found (read " + std::to_string(lines.size()) +
                     " lines); a .mot/.sto header must end with endheader");
  const std::size_t endheaderLine = li;  // 1-based number of the endheader line

  // inDegrees.
  const std::string deg = toLower(st.headerValue("inDegrees"));
  if (!deg.empty()) {
    if (deg != "yes" && deg != "no") throw InputError(path + ": header inDegrees=" + quote(deg) + " must be yes or no");
    st.inDegrees = deg == "yes";
    st.inDegreesGiven = true;
  }

  // Label row.
  while (li < lines.size() && isBlank(lines[li])) ++li;
  if (li >= lines.size())
    throw InputError(at(path, endheaderLine) +
                     "file ends after endheader; expected a column "
                     "label row (time<tab>...)");
  const std::size_t labelLine = li + 1;
  std::vector<std::string> labels =
      lines[li].find('\t') != std::string::npos ? splitTabs(lines[li]) : splitWhitespace(lines[li]);
  for (auto& l : labels) l = trim(l);
  while (!labels.empty() && labels.back().empty()) labels.pop_back();
  if (labels.empty()) throw InputError(at(path, labelLine) + "empty column label row");
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (labels[i].empty()) throw InputError(at(path, labelLine) + "column " + std::to_string(i + 1) + " has no label");
  if (parseNumber(labels[0]))
    throw InputError(at(path, labelLine) + "expected a label row after endheader, found numbers");
  st.timeLabel = labels[0];
  st.labels.assign(labels.begin() + 1, labels.end());
  const std::size_t nCols = labels.size();
  ++li;

  std::vector<double> values;
  std::size_t rows = 0;
  for (; li < lines.size(); ++li) {
    if (isBlank(lines[li])) continue;
    const auto cells = splitWhitespace(lines[li]);
    if (cells.size() != nCols)
      throw InputError(at(path, li + 1) + "expected " + std::to_string(nCols) + " cells (one per label), found " +
                       std::to_string(cells.size()) + (cells.size() < nCols ? " (truncated row?)" : ""));
    for (std::size_t c = 0; c < nCols; ++c) {
      const auto v = parseNumber(cells[c], /*allowNan=*/c > 0);
      if (!v)
        throw InputError(at(path, li + 1) + "column " + quote(labels[c]) + ": cell " + quote(cells[c]) +
                         " is not a number");
      values.push_back(*v);
    }
    if (rows > 0 && !(values[rows * nCols] >= values[(rows - 1) * nCols]))
      throw InputError(at(path, li + 1) + st.timeLabel + " " + fmt(values[rows * nCols]) +
                       " is smaller than on the row before (" + fmt(values[(rows - 1) * nCols]) + ")");
    ++rows;
  }
  if (rows == 0) throw InputError(path + ": no data rows after the label row (line " + std::to_string(labelLine) + ")");
  st.time.resize(static_cast<Eigen::Index>(rows));
  st.data.resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(nCols - 1));
  for (std::size_t r = 0; r < rows; ++r) {
    st.time[r] = values[r * nCols];
    for (std::size_t c = 1; c < nCols; ++c) st.data(r, c - 1) = values[r * nCols + c];
  }

  // Header counts against the data: the data wins, with a warning.
  auto checkCount = [&](const char* key, std::size_t actual, const char* what) {
    const std::string v = st.headerValue(key);
    if (v.empty()) return;
    const auto n = parseInteger(v);
    if (!n) throw InputError(path + ": header " + key + "=" + quote(v) + " is not an integer");
    if (static_cast<std::size_t>(*n) != actual && warnings)
      warnings->push_back(path + ": header " + key + " says " + v + " " + what +
                          " but the file "
                          "holds " +
                          std::to_string(actual) + "; repaired: using the " + std::to_string(actual) + " " + what +
                          " present");
  };
  checkCount("nRows", rows, "rows");
  checkCount("datarows", rows, "rows");
  checkCount("nColumns", nCols, "columns");
  checkCount("datacolumns", nCols, "columns");
  const std::string range = st.headerValue("range");
  if (!range.empty()) {
    const auto w = splitWhitespace(range);
    const auto a = w.size() == 2 ? parseNumber(w[0]) : std::nullopt;
    const auto b = w.size() == 2 ? parseNumber(w[1]) : std::nullopt;
    if (!a || !b) throw InputError(path + ": header range " + quote(range) + " must be two numbers");
    const double t0 = st.time[0], t1 = st.time[static_cast<Eigen::Index>(rows) - 1];
    const double tol = 1e-6 * std::max(1.0, std::abs(t1));
    if ((std::abs(*a - t0) > tol || std::abs(*b - t1) > tol) && warnings)
      warnings->push_back(path + ": header range " + range + " disagrees with the time column (" + fmt(t0) + " to " +
                          fmt(t1) + "); repaired: using the time column");
  }
  return st;
}

void writeStorage(const std::string& path, const Storage& st, int digits) {
  if (st.data.rows() != st.time.size() || st.data.cols() != st.numColumns())
    throw InputError("writeStorage(" + path + "): data is " + std::to_string(st.data.rows()) + " x " +
                     std::to_string(st.data.cols()) + " but there are " + std::to_string(st.time.size()) +
                     " times and " + std::to_string(st.numColumns()) + " labels");
  if (digits < 1 || digits > 17) throw InputError("writeStorage(" + path + "): digits must be in 1..17");
  for (const auto& l : st.labels)
    if (l.empty() || l.find_first_of(" \t\r\n") != std::string::npos)
      throw InputError("writeStorage(" + path + "): label " + quote(l) + " is empty or contains white space");
  if (!st.time.allFinite()) throw InputError("writeStorage(" + path + "): time column has non-finite values");
  for (Eigen::Index r = 0; r < st.data.rows(); ++r)
    for (Eigen::Index c = 0; c < st.data.cols(); ++c)
      if (std::isinf(st.data(r, c)))
        throw InputError("writeStorage(" + path + "): row " + std::to_string(r) + " column " + quote(st.labels[c]) +
                         " is infinite (readers cannot parse it)");
  AtomicFile file(path);  // whole file or none
  std::FILE* out = file.stream();
  std::string name = st.name;
  if (name.empty()) {
    const auto slash = path.find_last_of('/');
    name = slash == std::string::npos ? path : path.substr(slash + 1);
  }
  std::fprintf(out, "%s\nversion=1\nnRows=%d\nnColumns=%d\ninDegrees=%s\n", name.c_str(), st.numRows(),
               st.numColumns() + 1, st.inDegrees ? "yes" : "no");
  for (const auto& kv : st.header) {
    static const char* reserved[] = {"version",  "nRows",       "nColumns", "inDegrees",
                                     "datarows", "datacolumns", "range",    "name"};
    bool skip = false;
    for (const char* r : reserved) skip = skip || kv.first == r;
    if (skip || kv.second.empty() || kv.first.find('=') != std::string::npos) continue;
    std::fprintf(out, "%s=%s\n", kv.first.c_str(), kv.second.c_str());
  }
  std::fprintf(out, "endheader\n%s", st.timeLabel.c_str());
  for (const auto& l : st.labels) std::fprintf(out, "\t%s", l.c_str());
  std::fprintf(out, "\n");
  for (int r = 0; r < st.numRows(); ++r) {
    std::fprintf(out, "%.*g", digits, st.time[r]);
    for (int c = 0; c < st.numColumns(); ++c) {
      const double v = st.data(r, c);
      if (std::isnan(v))
        std::fprintf(out, "\tnan");
      else
        std::fprintf(out, "\t%.*g", digits, v);
    }
    std::fprintf(out, "\n");
  }
  file.commit();
}

Eigen::MatrixXd sampleColumns(const Storage& s, const std::vector<std::string>& columns, const Eigen::VectorXd& times,
                              const std::string& path) {
  for (int i = 1; i < s.numRows(); ++i)
    if (!(s.time[i] > s.time[i - 1]))
      throw InputError(path + ": data row " + std::to_string(i + 1) + " has time " + std::to_string(s.time[i]) +
                       " s, not after the row before it (" + std::to_string(s.time[i - 1]) +
                       " s): expected strictly increasing times");
  if (s.numRows() < 2) throw InputError(path + ": fewer than two rows (expected a motion over the window)");
  const int last = s.numRows() - 1;
  // Each time's row and weight once, for every column.
  std::vector<int> row(size_t(times.size()));
  Eigen::VectorXd weight(times.size());
  for (Eigen::Index f = 0; f < times.size(); ++f) {
    const double t = times[f];
    if (t < s.time[0] - 1e-6 || t > s.time[last] + 1e-6)
      throw InputError(path + ": covers " + std::to_string(s.time[0]) + "-" + std::to_string(s.time[last]) +
                       " s, the window needs " + std::to_string(t) + " s");
    const int i = std::clamp(int(std::upper_bound(s.time.data(), s.time.data() + s.numRows(), t) - s.time.data()) - 1,
                             0, last - 1);
    row[size_t(f)] = i;
    weight[f] = std::clamp((t - s.time[i]) / (s.time[i + 1] - s.time[i]), 0.0, 1.0);
  }
  Eigen::MatrixXd out(times.size(), Eigen::Index(columns.size()));
  for (size_t j = 0; j < columns.size(); ++j) {
    if (s.columnIndex(columns[j]) < 0) throw InputError(path + ": no column '" + columns[j] + "'");
    const Eigen::VectorXd c = s.column(columns[j]);
    for (Eigen::Index f = 0; f < times.size(); ++f) {
      const int i = row[size_t(f)];
      out(f, Eigen::Index(j)) = (1 - weight[f]) * c[i] + weight[f] * c[i + 1];
    }
  }
  return out;
}

}  // namespace rea::io
