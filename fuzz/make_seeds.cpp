// Writes seed inputs for the fuzz targets with the project's own writers: a TRC and a MOT of a
// short synthetic trial and the ExternalLoads XML that maps it. scripts/fuzz.sh adds the
// project's shipped URDFs, marker sets, configs and C3D fixtures.
//   make_seeds OUT_DIR   (writes OUT_DIR/{trc,storage,external_loads}/seed_*.)
#include <filesystem>
#include <fstream>
#include <iostream>

#include "rea/io/storage.hpp"
#include "rea/io/trc.hpp"

namespace {

rea::io::MarkerTable markers(int frames) {
  rea::io::MarkerTable m;
  m.rate = 100;
  m.names = {"RASI", "LASI", "V.Sacral"};
  m.sourceUnits = "mm";
  m.times = Eigen::VectorXd::LinSpaced(frames, 0, (frames - 1) / 100.0);
  for (int f = 0; f < frames; ++f) {
    Eigen::Matrix3Xd p(3, 3);
    p << 0.1, 0.1, -0.1, 0.9, 0.9, 0.95, 0.12, -0.12, 0.001 * f;
    if (f == 2) p.col(1).setConstant(NAN);  // a gap
    m.frames.push_back(p);
  }
  return m;
}

rea::io::Storage grf(int samples) {
  rea::io::Storage st;
  st.name = "grf";
  st.time = Eigen::VectorXd::LinSpaced(samples, 0, (samples - 1) / 1000.0);
  for (const char* prefix : {"ground_force_v", "ground_force_p", "ground_torque_"})
    for (const char* axis : {"x", "y", "z"}) st.labels.push_back(std::string(prefix) + axis);
  st.data = Eigen::MatrixXd::Random(samples, 9);
  return st;
}

const char* kExternalLoads =
    "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n<OpenSimDocument Version=\"30000\">\n"
    "<ExternalLoads name=\"grf\"><objects>\n<ExternalForce name=\"right\">\n"
    "<isDisabled>false</isDisabled><applied_to_body>calcn_r</applied_to_body>\n"
    "<force_expressed_in_body>ground</force_expressed_in_body>\n"
    "<point_expressed_in_body>ground</point_expressed_in_body>\n"
    "<force_identifier>ground_force_v</force_identifier>\n"
    "<point_identifier>ground_force_p</point_identifier>\n"
    "<torque_identifier>ground_torque_</torque_identifier>\n"
    "<data_source_name>Unassigned</data_source_name></ExternalForce>\n"
    "</objects><datafile>grf.mot</datafile></ExternalLoads>\n</OpenSimDocument>\n";

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_seeds OUT_DIR\n";
    return 2;
  }
  const std::filesystem::path out(argv[1]);
  for (const char* d : {"trc", "storage", "external_loads"}) std::filesystem::create_directories(out / d);
  rea::io::writeTrc((out / "trc/seed_5.trc").string(), markers(5));
  rea::io::writeTrc((out / "trc/seed_40.trc").string(), markers(40));
  rea::io::writeStorage((out / "storage/seed_10.mot").string(), grf(10));
  std::ofstream(out / "external_loads/seed.xml") << kExternalLoads;
  return 0;
}
