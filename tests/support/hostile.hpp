// Generators of hostile inputs (built by the tests, never copied files) and a way to run the
// commands on them and look at exit status and messages.
#pragma once

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>

namespace rea::test {

/// A chain of `links` links joined by joints of `type` (fixed, revolute, ...), each link with
/// a small inertial, as URDF text.
inline std::string chainUrdf(int links, const std::string& type = "fixed") {
  std::string s = "<?xml version=\"1.0\"?>\n<robot name=\"chain\">\n";
  for (int i = 0; i < links; ++i) {
    s += "<link name=\"l" + std::to_string(i) +
         "\"><inertial><mass value=\"0.1\"/>"
         "<inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/>"
         "</inertial></link>\n";
    if (i == 0) continue;
    s += "<joint name=\"j" + std::to_string(i) + "\" type=\"" + type + "\"><parent link=\"l" + std::to_string(i - 1) +
         "\"/><child link=\"l" + std::to_string(i) + "\"/><origin xyz=\"0 0.01 0\"/><axis xyz=\"0 0 1\"/>" +
         (type == "revolute" ? "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>" : "") + "</joint>\n";
  }
  return s + "</robot>\n";
}

/// A minimal valid URDF (base + one revolute joint to arm) with `arm_inertial` and
/// `joint_extra` spliced in, to break one element at a time.
inline std::string twoLinkUrdf(const std::string& arm_inertial, const std::string& joint_extra) {
  return "<?xml version=\"1.0\"?>\n<robot name=\"two\">\n<link name=\"base\"/>\n"
         "<link name=\"arm\">\n" +
         arm_inertial +
         "\n</link>\n"
         "<joint name=\"j1\" type=\"revolute\">\n<parent link=\"base\"/><child link=\"arm\"/>\n" +
         joint_extra + "\n</joint>\n</robot>\n";
}

inline std::string goodInertial() {
  return "<inertial><mass value=\"1\"/><inertia ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" "
         "ixz=\"0\" iyz=\"0\"/></inertial>";
}

inline std::string goodJoint() {
  return "<axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>";
}

struct CommandResult {
  int status = -1;     ///< exit status, -1 if killed by a signal
  std::string output;  ///< stdout and stderr together
};

/// Runs a shell command line, capturing its combined output.
inline CommandResult runCommand(const std::string& command) {
  CommandResult r;
  std::FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  const int raw = pclose(p);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

inline std::string binary(const std::string& name) { return std::string(REA_BINARY_DIR) + "/" + name; }

inline void writeFile(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

/// A fresh directory under the system temp dir, removed at the end.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() / ("rea_hostile_" + name)) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace rea::test
