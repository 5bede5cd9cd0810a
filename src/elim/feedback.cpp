#include "rea/elim/feedback.hpp"

namespace rea::elim {

namespace {

bool contains(const std::string& s, const char* part) { return s.find(part) != std::string::npos; }

}  // namespace

GainGroups paperGainGroups(const std::vector<std::string>& coordinates) {
  GainGroups g;
  g.names = {"pelvis_translation", "pelvis_rotation", "back",       "arms",      "ankle_r",
             "subtalar_r",         "ankle_l",         "subtalar_l", "lower_body"};
  for (size_t j = 0; j < coordinates.size(); ++j) {
    const std::string& c = coordinates[j];
    int group = 8;
    if (j < 3)
      group = 0;
    else if (j < 6)
      group = 1;
    else if (contains(c, "lumbar") || contains(c, "thorac") || contains(c, "back"))
      group = 2;
    else if (contains(c, "arm") || contains(c, "elbow") || contains(c, "wrist") || contains(c, "pro_sup") ||
             contains(c, "shoulder"))
      group = 3;
    else if (c == "ankle_angle_r")
      group = 4;
    else if (c == "subtalar_angle_r")
      group = 5;
    else if (c == "ankle_angle_l")
      group = 6;
    else if (c == "subtalar_angle_l")
      group = 7;
    g.group_of.push_back(group);
  }
  return g;
}

}  // namespace rea::elim
