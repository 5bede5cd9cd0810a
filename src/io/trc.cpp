#include "rea/io/trc.hpp"

#include <cctype>

#include "rea/io/atomic_file.hpp"

#include "text_util.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>

namespace rea::io {

using namespace detail;

namespace {

double unitToMetres(const std::string& path, std::size_t line, const std::string& units) {
  const std::string u = toLower(trim(units));
  if (u == "mm") return 1e-3;
  if (u == "cm") return 1e-2;
  if (u == "m") return 1.0;
  throw InputError(at(path, line) + "Units " + quote(units) + " is not a known length unit (expected mm, cm or m)");
}

std::vector<std::string> withoutTrailingBlanks(std::vector<std::string> cells) {
  while (!cells.empty() && isBlank(cells.back())) cells.pop_back();
  return cells;
}

// Pairs header keys (line 2) with values (line 3). When both lines have the same tab layout,
// cells pair by position, so an empty value stays empty; otherwise (spaces, double tabs in one
// line only) the non-empty tokens pair in order, as OpenSim's reader does.
std::map<std::string, std::string> headerFields(const std::string& keyLine, const std::string& valueLine) {
  std::vector<std::string> keys = withoutTrailingBlanks(splitTabs(keyLine));
  std::vector<std::string> values = withoutTrailingBlanks(splitTabs(valueLine));
  const bool spacedKey =
      std::any_of(keys.begin(), keys.end(), [](const std::string& k) { return splitWhitespace(k).size() > 1; });
  if (keys.size() != values.size() || spacedKey) {
    keys = splitWhitespace(keyLine);
    values = splitWhitespace(valueLine);
  }
  std::map<std::string, std::string> header;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const std::string k = trim(keys[i]);
    if (k.empty()) continue;
    header[k] = i < values.size() ? trim(values[i]) : std::string();
  }
  return header;
}

// "DataRate = 60, Units = (empty), ..." for messages about header lines 2 and 3.
std::string describeFields(const std::map<std::string, std::string>& header) {
  if (header.empty()) return "no field names on line 2";
  std::string out;
  for (const auto& [key, value] : header)
    out += (out.empty() ? "" : ", ") + key + " = " + (value.empty() ? "(empty)" : quote(value));
  return out;
}

}  // namespace

MarkerTable readTrc(const std::string& path, Warnings* warnings) {
  const std::vector<std::string> lines = splitLines(readWholeFile(path));
  if (lines.size() < 5)
    throw InputError(path +
                     ": truncated TRC file: expected at least 5 header lines "
                     "(PathFileType, keys, values, marker names, X/Y/Z labels), found " +
                     std::to_string(lines.size()));
  const auto firstTokens = splitWhitespace(lines[0]);
  if (firstTokens.empty() || firstTokens[0] != "PathFileType")
    throw InputError(at(path, 1) +
                     "expected the TRC header line to begin with the word "
                     "\"PathFileType\", found " +
                     quote(lines[0]));

  // Lines 2 and 3: header keys and their values, matched by name.
  const std::map<std::string, std::string> header = headerFields(lines[1], lines[2]);
  auto field = [&](const std::string& key) -> const std::string& {
    auto it = header.find(key);
    if (it == header.end() || it->second.empty())
      throw InputError(at(path, 3) + "header field " + key +
                       " is missing (line 2 must name it, "
                       "line 3 must give its value); found " +
                       describeFields(header));
    return it->second;
  };
  auto numberField = [&](const std::string& key) {
    const auto v = parseNumber(field(key));
    if (!v) throw InputError(at(path, 3) + "header field " + key + " = " + quote(field(key)) + " is not a number");
    return *v;
  };
  const double rate = numberField("DataRate");
  if (!(rate > 0)) throw InputError(at(path, 3) + "DataRate must be positive, got " + field("DataRate"));
  const double headerFrames = numberField("NumFrames");
  const double headerMarkers = numberField("NumMarkers");
  const std::string units = field("Units");
  const double scale = unitToMetres(path, 3, units);

  // Line 4: Frame#, Time, then marker names (each followed by two empty cells).
  // Names are tab-separated (they may contain spaces); a line without tabs is split on spaces.
  const auto nameCells = lines[3].find('\t') == std::string::npos ? splitWhitespace(lines[3]) : splitTabs(lines[3]);
  // Exporters write the time column's label as Time, time or Times (OpenSim reads any).
  auto isTimeLabel = [](std::string label) {
    for (char& c : label) c = char(std::tolower(static_cast<unsigned char>(c)));
    return label == "time" || label == "times";
  };
  if (nameCells.size() < 2 || trim(nameCells[0]) != "Frame#" || !isTimeLabel(trim(nameCells[1])))
    throw InputError(at(path, 4) +
                     "expected the column header \"Frame#<tab>Time<tab>names...\", "
                     "found " +
                     quote(lines[3]));
  MarkerTable table;
  table.rate = rate;
  table.sourceUnits = trim(units);
  for (std::size_t i = 2; i < nameCells.size(); ++i) {
    const std::string n = trim(nameCells[i]);
    if (!n.empty()) table.names.push_back(n);
  }
  const int M = table.numMarkers();
  if (M == 0) throw InputError(at(path, 4) + "no marker names after Frame# and Time, found " + quote(lines[3]));
  if (static_cast<double>(M) != headerMarkers && warnings)
    warnings->push_back(path + ": header says NumMarkers = " + field("NumMarkers") +
                        " but line 4 "
                        "names " +
                        std::to_string(M) + " markers; using the " + std::to_string(M) + " named markers");

  // Data rows: skip blank lines between the X/Y/Z line and the data and at the end.
  std::vector<double> fileTimes;
  std::vector<long> frameNumbers;
  std::vector<std::size_t> rowLines;
  const std::size_t expectedCells = 2 + 3 * static_cast<std::size_t>(M);
  for (std::size_t li = 5; li < lines.size(); ++li) {
    const std::string& line = lines[li];
    if (isBlank(line)) continue;
    const std::size_t lineNo = li + 1;
    std::vector<std::string> cells = splitTabs(line);
    // Tolerate trailing empty cells (trailing tabs) beyond the expected width.
    while (cells.size() > expectedCells && isBlank(cells.back())) cells.pop_back();
    if (cells.size() != expectedCells)
      throw InputError(at(path, lineNo) + "expected " + std::to_string(expectedCells) +
                       " tab-separated cells (Frame#, Time, 3 x " + std::to_string(M) + " markers), found " +
                       std::to_string(cells.size()) + (cells.size() < expectedCells ? " (truncated row?)" : ""));
    const auto frame = parseInteger(cells[0]);
    if (!frame) throw InputError(at(path, lineNo) + "Frame# cell " + quote(cells[0]) + " is not an integer");
    const auto time = parseNumber(cells[1]);
    if (!time) throw InputError(at(path, lineNo) + "Time cell " + quote(cells[1]) + " is not a number");
    Eigen::Matrix3Xd pos(3, M);
    for (int m = 0; m < M; ++m) {
      bool blank = false;
      double xyz[3];
      for (int k = 0; k < 3; ++k) {
        const std::string& c = cells[2 + 3 * m + k];
        if (isBlank(c)) {
          blank = true;
          continue;
        }
        const auto v = parseNumber(c, /*allowNan=*/true);
        if (!v)
          throw InputError(at(path, lineNo) + "marker " + table.names[m] + " " + "XYZ"[k] + " cell " + quote(c) +
                           " is not a number");
        xyz[k] = *v;
        if (std::isnan(*v)) blank = true;
      }
      const bool zero = !blank && xyz[0] == 0 && xyz[1] == 0 && xyz[2] == 0;
      if (blank || zero) {
        pos.col(m).setConstant(std::numeric_limits<double>::quiet_NaN());
      } else {
        pos.col(m) << xyz[0] * scale, xyz[1] * scale, xyz[2] * scale;
      }
    }
    if (!frameNumbers.empty() && *frame <= frameNumbers.back())
      throw InputError(at(path, lineNo) + "Frame# " + std::to_string(*frame) + " does not increase (previous row has " +
                       std::to_string(frameNumbers.back()) + ")");
    frameNumbers.push_back(*frame);
    rowLines.push_back(lineNo);
    fileTimes.push_back(*time);
    table.frames.push_back(std::move(pos));
  }
  const int F = table.numFrames();
  if (F == 0) throw InputError(path + ": no data rows after the header (expected " + field("NumFrames") + " frames)");
  if (static_cast<double>(F) != headerFrames && warnings)
    warnings->push_back(path + ": header says NumFrames = " + field("NumFrames") +
                        " but the file "
                        "has " +
                        std::to_string(F) + " data rows; using the " + std::to_string(F) + " rows");
  table.firstFrame = static_cast<int>(frameNumbers.front());

  // Times from frame numbers when the Time column agrees with them to within rounding.
  constexpr double kTol = 0.5e-3 + 1e-9;
  double t0 = fileTimes.front();
  const double tFromOne = (frameNumbers.front() - 1) / rate;
  if (std::abs(t0 - tFromOne) <= kTol) t0 = tFromOne;
  table.times.resize(F);
  bool agrees = true;
  for (int f = 0; f < F; ++f) {
    table.times[f] = t0 + static_cast<double>(frameNumbers[f] - frameNumbers.front()) / rate;
    if (std::abs(table.times[f] - fileTimes[f]) > kTol) agrees = false;
  }
  if (!agrees) {
    for (int f = 0; f < F; ++f) {
      if (f > 0 && !(fileTimes[f] > fileTimes[f - 1]))
        throw InputError(at(path, rowLines[f]) + "Time " + std::to_string(fileTimes[f]) +
                         " does not increase (previous row has " + std::to_string(fileTimes[f - 1]) +
                         ") and Frame#/DataRate do not give the times either");
      table.times[f] = fileTimes[f];
    }
    if (warnings)
      warnings->push_back(path +
                          ": Time column disagrees with Frame#/DataRate by more than 0.5 ms; "
                          "using the Time column as written");
  }
  return table;
}

void writeTrc(const std::string& path, const MarkerTable& table, int decimals) {
  const int M = table.numMarkers();
  const int F = table.numFrames();
  if (decimals < 0 || decimals > 12) throw InputError("writeTrc(" + path + "): decimals must be in 0..12");
  if (!(table.rate > 0)) throw InputError("writeTrc(" + path + "): rate must be positive");
  if (table.times.size() != F)
    throw InputError("writeTrc(" + path + "): " + std::to_string(table.times.size()) + " times for " +
                     std::to_string(F) + " frames");
  for (int f = 0; f < F; ++f)
    if (table.frames[f].cols() != M)
      throw InputError("writeTrc(" + path + "): frame " + std::to_string(f) + " has " +
                       std::to_string(table.frames[f].cols()) + " markers, names list " + std::to_string(M));
  AtomicFile file(path);  // whole file or none
  std::FILE* out = file.stream();
  std::string fileName = path.substr(path.find_last_of('/') == std::string::npos ? 0 : path.find_last_of('/') + 1);
  std::fprintf(out, "PathFileType\t4\t(X/Y/Z)\t%s\n", fileName.c_str());
  std::fprintf(out,
               "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\t"
               "OrigDataStartFrame\tOrigNumFrames\n");
  std::fprintf(out, "%.10g\t%.10g\t%d\t%d\tmm\t%.10g\t%d\t%d\n", table.rate, table.rate, F, M, table.rate,
               table.firstFrame, F);
  std::fprintf(out, "Frame#\tTime");
  for (const auto& n : table.names) std::fprintf(out, "\t%s\t\t", n.c_str());
  std::fprintf(out, "\n\t");
  for (int m = 1; m <= M; ++m) std::fprintf(out, "\tX%d\tY%d\tZ%d", m, m, m);
  std::fprintf(out, "\n\n");
  for (int f = 0; f < F; ++f) {
    std::fprintf(out, "%d\t%.8f", table.firstFrame + f, table.times[f]);
    for (int m = 0; m < M; ++m) {
      const auto p = table.frames[f].col(m);
      if (p.hasNaN()) {
        std::fprintf(out, "\t\t\t");
      } else {
        for (int k = 0; k < 3; ++k) std::fprintf(out, "\t%.*f", decimals, p[k] * 1000.0);
      }
    }
    std::fprintf(out, "\n");
  }
  file.commit();
}

}  // namespace rea::io
