// rea_model: writes the full-body gait model (URDF) and its marker set (YAML) for one subject.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "rea/cli/version.hpp"
#include "rea/model/full_body_generator.hpp"
#include "rea/model/marker_set.hpp"
#include "rea/model/osim_writer.hpp"
#include "rea/model/urdf_loader.hpp"

namespace {

constexpr int kBadInput = 2;
constexpr int kIoError = 1;

const char* kUsage =
    "usage: rea_model --height M --mass KG --sex male|female --back 1bjm|2bjm-d|2bjm-i\n"
    "                 --out FILE.urdf [--markers FILE.yaml] [--name NAME]\n"
    "       rea_model --osim OUT.osim --urdf IN.urdf [--markers M.yaml]\n"
    "Writes the enhanced-REA full-body model (de Leva 1996 anthropometry, OpenSim joint\n"
    "geometry) for one subject, and optionally its 41-marker set. With --osim: converts a\n"
    "URDF (and its marker set) to an OpenSim 4 model.\n";

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::map<std::string, std::string> parseFlags(int argc, char** argv) {
  static const char* kKnown[] = {"--height",  "--mass", "--sex",  "--back", "--out",
                                 "--markers", "--name", "--osim", "--urdf"};
  std::map<std::string, std::string> flags;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") throw UsageError("");
    bool known = false;
    for (const char* k : kKnown) known = known || flag == k;
    if (!known) throw UsageError("unknown argument '" + flag + "'");
    if (i + 1 >= argc) throw UsageError(flag + " needs a value");
    if (flags.count(flag)) throw UsageError(flag + " given twice");
    flags[flag] = argv[++i];
  }
  const bool osim = flags.count("--osim") > 0;
  const std::vector<const char*> required =
      osim ? std::vector<const char*>{"--urdf"}
           : std::vector<const char*>{"--height", "--mass", "--sex", "--back", "--out"};
  for (const char* r : required)
    if (!flags.count(r)) throw UsageError(std::string("missing ") + r);
  const std::vector<const char*> other_mode =
      osim ? std::vector<const char*>{"--height", "--mass", "--sex", "--back", "--out", "--name"}
           : std::vector<const char*>{"--urdf"};
  for (const char* f : other_mode)
    if (flags.count(f)) throw UsageError(std::string(f) + (osim ? " does not go with --osim" : " needs --osim"));
  return flags;
}

double parseNumber(const std::string& flag, const std::string& text) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) throw UsageError(flag + " '" + text + "' is not a number");
  return v;
}

// Writes FILE.tmp and renames it over FILE, so a reader never sees a half-written file.
void writeAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot rename " + tmp + " to " + path + ": " + ec.message());
  }
}

void printSummary(const rea::model::FullBodyDescription& d, const std::string& out_path) {
  int massive = 0, dof = 0, mimic = 0;
  double mass = 0.0;
  for (const auto& link : d.links) {
    massive += link.massive ? 1 : 0;
    mass += link.mass;
  }
  for (const auto& joint : d.joints) (joint.mimic.empty() ? dof : mimic) += 1;
  std::cout << "rea_model: wrote " << out_path << " (" << d.subject.name << ")\n"
            << "  links: " << d.links.size() << " (" << massive << " with mass)\n"
            << "  joints: " << d.joints.size() << ", independent DOF: " << dof;
  if (mimic > 0) std::cout << " (+" << mimic << " mimic)";
  std::cout << "\n  total mass: " << mass << " kg\n"
            << "  markers: " << d.markers.size() << "\n";
}

/// --osim mode: bad model or marker input exits 2 (the loaders name file and field), a failed
/// write 1.
int convertToOsim(const std::map<std::string, std::string>& flags) {
  namespace m = rea::model;
  const std::string urdf = flags.at("--urdf"), out = flags.at("--osim");
  m::Model model;
  m::MarkerSet markers;
  std::string text;
  try {
    model = m::loadUrdfFile(urdf);
    if (flags.count("--markers")) {
      markers = m::loadMarkerSet(flags.at("--markers"));
      markers.checkAgainst(model);
    }
    text = m::toOsim(model, model.parameters, markers, "converted by rea_model from " + urdf);
  } catch (const std::exception& e) {
    std::cerr << "rea_model: error: " << e.what() << "\n";
    return kBadInput;
  }
  try {
    m::saveText(text, out);
  } catch (const std::exception& e) {
    std::cerr << "rea_model: error: " << e.what() << "\n";
    return kIoError;
  }
  std::cout << "rea_model: wrote " << out << " (" << model.name << ": " << model.nv() << " coordinates, "
            << model.couplings.size() << " coupled, " << markers.markers.size() << " markers, " << model.totalMass()
            << " kg)\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  namespace m = rea::model;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--version") {
      std::cout << rea::cli::versionLine(argv[0]) << "\n";
      return 0;
    }
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    }
  }
  std::map<std::string, std::string> flags;
  m::FullBodyDescription description;
  try {
    flags = parseFlags(argc, argv);
    if (flags.count("--osim")) return convertToOsim(flags);
    m::SubjectSpec spec;
    spec.height_m = parseNumber("--height", flags["--height"]);
    spec.mass_kg = parseNumber("--mass", flags["--mass"]);
    spec.sex = m::parseSex(flags["--sex"]);
    spec.back = m::parseBackModel(flags["--back"]);
    if (flags.count("--name")) spec.name = flags["--name"];
    description = m::describeFullBody(spec);
  } catch (const UsageError& e) {
    if (e.what()[0] != '\0') std::cerr << "rea_model: error: " << e.what() << "\n";
    std::cerr << kUsage;
    return kBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "rea_model: error: " << e.what() << "\n";
    return kBadInput;
  }
  try {
    const std::string out_path = flags["--out"];
    writeAtomically(out_path, m::toUrdf(description));
    if (flags.count("--markers")) {
      const std::string model_file = std::filesystem::path(out_path).filename().string();
      writeAtomically(flags["--markers"], m::toMarkerSetYaml(description, model_file));
    }
    printSummary(description, out_path);
  } catch (const std::exception& e) {
    std::cerr << "rea_model: error: " << e.what() << "\n";
    return kIoError;
  }
  return 0;
}
