#include "rea/model/model.hpp"

namespace rea::model {

int Model::jointIndex(const std::string& joint_name) const {
  for (int i = 0; i < nv(); ++i)
    if (joints[i].name == joint_name) return i;
  throw ModelError(source + ": no movable joint named '" + joint_name + "'");
}

const LinkFrame& Model::link(const std::string& link_name) const {
  auto it = links.find(link_name);
  if (it == links.end()) throw ModelError(source + ": no link named '" + link_name + "'");
  return it->second;
}

bool Model::hasSixDofRoot() const {
  if (nv() < 6) return false;
  int prismatic = 0;
  for (int i = 0; i < 6; ++i) {
    if (joints[i].parent != i - 1) return false;
    prismatic += joints[i].type == JointType::Prismatic;
  }
  if (prismatic != 3) return false;
  for (int i = 6; i < nv(); ++i)
    if (joints[i].parent < 5) return false;  // topological order: ancestry passes through 5
  return true;
}

double Model::totalMass() const {
  double m = 0.0;
  for (const auto& b : parameters.bodies) m += b.mass;
  return m;
}

std::vector<std::string> Model::coordinateNames() const {
  std::vector<std::string> names;
  for (const auto& j : joints) names.push_back(j.name);
  return names;
}

}  // namespace rea::model
