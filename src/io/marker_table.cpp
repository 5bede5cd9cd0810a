#include "rea/io/marker_table.hpp"

#include <cmath>
#include <stdexcept>

namespace rea::io {

int MarkerTable::markerIndex(const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  return -1;
}

Eigen::Matrix3Xd MarkerTable::trajectory(const std::string& name) const {
  const int m = markerIndex(name);
  if (m < 0) throw std::out_of_range("MarkerTable: no marker named \"" + name + "\"");
  Eigen::Matrix3Xd out(3, numFrames());
  for (int f = 0; f < numFrames(); ++f) out.col(f) = frames[f].col(m);
  return out;
}

bool MarkerTable::missing(int frame, int marker) const { return std::isnan(frames.at(frame)(0, marker)); }

double MarkerTable::missingFraction() const {
  const double total = static_cast<double>(numFrames()) * numMarkers();
  if (total == 0) return 0.0;
  double n = 0;
  for (const auto& fr : frames)
    for (int m = 0; m < fr.cols(); ++m)
      if (std::isnan(fr(0, m))) n += 1;
  return n / total;
}

int MarkerTable::presentCount(int marker) const {
  int n = 0;
  for (const auto& fr : frames)
    if (!std::isnan(fr(0, marker))) ++n;
  return n;
}

std::string withoutSubjectPrefix(const std::string& label) {
  const auto colon = label.find(':');
  if (colon == std::string::npos) return label;
  return label.substr(colon + 1);
}

}  // namespace rea::io
