#include "rea/trial/undetermined.hpp"

namespace rea::prep {
namespace {

bool presentInSomeFrame(const io::MarkerTable& markers, int column) {
  for (const auto& frame : markers.frames)
    if (frame.col(column).allFinite()) return true;
  return false;
}

}  // namespace

std::vector<int> undeterminedCoordinates(const model::Model& model, const model::MarkerSet& set,
                                         const io::MarkerTable& markers) {
  std::vector<bool> determined(size_t(model.nv()), false);
  for (const auto& m : set.markers) {
    const int column = markers.markerIndex(m.name);
    if (column < 0 || !model.links.count(m.body) || !presentInSomeFrame(markers, column)) continue;
    for (int b = model.links.at(m.body).body; b >= 0; b = model.joints[size_t(b)].parent) determined[size_t(b)] = true;
  }
  for (const auto& c : model.couplings)
    if (determined[size_t(c.independent)]) determined[size_t(c.dependent)] = true;
  std::vector<int> out;
  for (int j = 0; j < model.nv(); ++j)
    if (!determined[size_t(j)]) out.push_back(j);
  return out;
}

}  // namespace rea::prep
