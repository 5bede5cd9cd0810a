#include "rea/trial/markers.hpp"

#include <algorithm>
#include <map>
#include <cctype>

#include "rea/io/format.hpp"
#include "rea/io/c3d.hpp"
#include "rea/io/trc.hpp"

namespace rea::prep {
namespace {

using io::formatNumber;

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

std::string lowerExtension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

namespace {
io::MarkerTable readMarkerFileAsIs(const std::string& path, Warnings* warnings);

/// Which of two same-named markers a marker set means cannot be known.
void rejectDuplicateNames(const io::MarkerTable& t, const std::string& path) {
  std::map<std::string, int> first;
  for (int m = 0; m < t.numMarkers(); ++m) {
    const auto [it, fresh] = first.emplace(t.names[m], m);
    if (!fresh)
      throw io::InputError(path + ": marker name '" + t.names[m] + "' appears twice (markers " +
                           std::to_string(it->second + 1) + " and " + std::to_string(m + 1) +
                           " of the file); rename one in the capture software");
  }
}
}  // namespace

io::MarkerTable readMarkerFile(const std::string& path, Warnings* warnings) {
  return readMarkerFile(path, warnings, io::PlausibleRanges{});
}

io::MarkerTable readMarkerFile(const std::string& path, Warnings* warnings, const io::PlausibleRanges& ranges) {
  io::MarkerTable t = readMarkerFileAsIs(path, warnings);
  rejectDuplicateNames(t, path);
  io::maskImplausibleMarkers(t, ranges, path, warnings);
  return t;
}

namespace {
io::MarkerTable readMarkerFileAsIs(const std::string& path, Warnings* warnings) {
  const std::string ext = lowerExtension(path);
  if (ext == "trc") return io::readTrc(path, warnings);
  if (ext != "c3d") throw io::InputError(path + ": expected a .trc or .c3d marker file");
  io::MarkerTable t = io::readC3d(path, warnings).points;
  std::vector<std::string> bare;
  for (const std::string& name : t.names) bare.push_back(io::withoutSubjectPrefix(name));
  std::vector<std::string> sorted = bare;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
    if (warnings)
      warnings->push_back(path +
                          ": marker labels keep their subject prefixes (without them two "
                          "labels would be the same)");
    return t;
  }
  t.names = bare;
  return t;
}
}  // namespace

std::vector<std::string> dropMissingMarkers(io::MarkerTable& markers, const std::string& where, Warnings* warnings) {
  std::vector<int> keep;
  std::vector<std::string> dropped;
  for (int m = 0; m < markers.numMarkers(); ++m) {
    if (markers.presentCount(m) > 0)
      keep.push_back(m);
    else
      dropped.push_back(markers.names[m]);
  }
  if (dropped.empty()) return dropped;
  std::vector<std::string> names;
  for (int m : keep) names.push_back(markers.names[m]);
  for (auto& frame : markers.frames) {
    Eigen::Matrix3Xd kept(3, keep.size());
    for (std::size_t j = 0; j < keep.size(); ++j) kept.col(j) = frame.col(keep[j]);
    frame = kept;
  }
  markers.names = names;
  if (warnings) {
    warnings->push_back(where + ": marker(s) missing in every frame, dropped: " + join(dropped));
  }
  return dropped;
}

void reportGaps(const io::MarkerTable& markers, const std::string& where, Warnings* warnings) {
  if (!warnings) return;
  for (int m = 0; m < markers.numMarkers(); ++m) {
    int missing = 0, gaps = 0;
    std::string intervals;
    for (int f = 0; f < markers.numFrames(); ++f) {
      if (!markers.missing(f, m)) continue;
      int end = f;
      while (end + 1 < markers.numFrames() && markers.missing(end + 1, m)) ++end;
      missing += end - f + 1;
      if (++gaps <= 3) {
        intervals += (intervals.empty() ? "" : ", ") + formatNumber(markers.times[f]) + "-" +
                     formatNumber(markers.times[end]) + " s";
      }
      f = end;
    }
    if (!gaps) continue;
    warnings->push_back(where + ": marker " + markers.names[m] + " missing in " + std::to_string(missing) + " of " +
                        std::to_string(markers.numFrames()) + " frames, " + std::to_string(gaps) +
                        " gap(s): " + intervals + (gaps > 3 ? ", ..." : "") + " (left missing, not interpolated)");
  }
}

void checkMarkerNames(const io::MarkerTable& markers, const std::vector<std::string>& known, Warnings* warnings) {
  std::vector<std::string> unknown, absent;
  for (const auto& n : markers.names)
    if (std::find(known.begin(), known.end(), n) == known.end()) unknown.push_back(n);
  for (const auto& n : known)
    if (markers.markerIndex(n) < 0) absent.push_back(n);
  if (unknown.size() == markers.names.size()) {
    throw io::InputError("no trial marker is in the marker set (trial has " + join(markers.names) +
                         "; marker set has " + join(known) + ")");
  }
  if (!warnings) return;
  if (!unknown.empty()) warnings->push_back("trial markers not in the marker set, ignored: " + join(unknown));
  if (!absent.empty()) warnings->push_back("marker-set markers absent from the trial: " + join(absent));
}

io::MarkerTable cropMarkers(const io::MarkerTable& markers, double start, double end) {
  const double slack = 1e-4;
  io::MarkerTable out = markers;
  out.frames.clear();
  std::vector<double> times;
  int first = -1;
  for (int f = 0; f < markers.numFrames(); ++f) {
    const double t = markers.times[f];
    if (t < start - slack || t > end + slack) continue;
    if (first < 0) first = f;
    times.push_back(t);
    out.frames.push_back(markers.frames[f]);
  }
  out.times = Eigen::Map<Eigen::VectorXd>(times.data(), static_cast<Eigen::Index>(times.size()));
  if (first >= 0) out.firstFrame = markers.firstFrame + first;
  return out;
}

}  // namespace rea::prep
