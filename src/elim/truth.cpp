#include "rea/elim/truth.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "rea/io/error.hpp"

namespace rea::elim {

namespace {

std::vector<std::vector<std::string>> readCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw io::InputError(path + ": cannot open");
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

double number(const std::string& path, int line, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(v))
    throw io::InputError(path + ":" + std::to_string(line) + ": expected a number, found '" + text + "'");
  return v;
}

/// "mass:femur_r" -> ("femur_r", "mass"); "origin_roll:knee_angle_r" -> ("knee_angle_r", "roll").
std::pair<std::string, std::string> truthKey(const std::string& variable) {
  const size_t colon = variable.find(':');
  std::string what = variable.substr(0, colon), name = variable.substr(colon + 1);
  if (what.rfind("origin_", 0) == 0)
    what = what.substr(7);
  else if (what == "Ixx" || what == "Iyy" || what == "Izz")
    what = "i" + what.substr(1);
  return {name, what};
}

}  // namespace

std::string compareWithTruth(const std::string& truth_csv, const std::string& parameters_csv) {
  std::map<std::pair<std::string, std::string>, double> truth;
  const auto t = readCsv(truth_csv);
  for (size_t i = 1; i < t.size(); ++i) {
    if (t[i].size() != 5) throw io::InputError(truth_csv + ":" + std::to_string(i + 1) + ": expected 5 columns");
    truth[{t[i][1], t[i][2]}] = number(truth_csv, int(i + 1), t[i][4]);
  }
  struct Sums {
    double initial = 0, calibrated = 0;
    int count = 0;
  };
  std::map<std::string, Sums> groups;
  std::vector<std::string> order;
  const auto p = readCsv(parameters_csv);
  for (size_t i = 1; i < p.size(); ++i) {
    if (p[i].size() < 4)
      throw io::InputError(parameters_csv + ":" + std::to_string(i + 1) + ": expected at least 4 columns");
    const auto key = truthKey(p[i][0]);
    const auto it = truth.find(key);
    if (it == truth.end())
      throw io::InputError(parameters_csv + ":" + std::to_string(i + 1) + ": '" + p[i][0] + "' is not in " + truth_csv);
    const double initial = number(parameters_csv, int(i + 1), p[i][2]);
    const double calibrated = number(parameters_csv, int(i + 1), p[i][3]);
    if (!groups.count(p[i][1])) order.push_back(p[i][1]);
    Sums& s = groups[p[i][1]];
    s.initial += std::pow(initial - it->second, 2);
    s.calibrated += std::pow(calibrated - it->second, 2);
    ++s.count;
  }
  std::ostringstream o;
  o << "parameters against the truth (RMS over each group's variables)\n";
  o << "group               count      initial   calibrated   error removed\n";
  char line[160];
  for (const std::string& g : order) {
    const Sums& s = groups[g];
    const double a = std::sqrt(s.initial / s.count), b = std::sqrt(s.calibrated / s.count);
    const bool angle = g == "joint_orientation";
    const bool length = g == "com" || g == "joint_position";
    const double k = angle ? 180.0 / M_PI : length ? 1000.0 : 1.0;
    const char* unit = angle ? "deg" : length ? "mm" : g == "mass" ? "kg" : "kg m2";
    std::snprintf(line, sizeof line, "%-18s %6d %12.4g %12.4g   %5.1f %%   (%s)\n", g.c_str(), s.count, k * a, k * b,
                  a > 0 ? 100.0 * (1.0 - b / a) : 0.0, unit);
    o << line;
  }
  return o.str();
}

}  // namespace rea::elim
