// rea_dynamics: prints the mass matrix, bias forces and root rows of a URDF model at one state as
// JSON, so the core can be cross-checked against any other rigid-body library.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>

#include "rea/cli/args.hpp"
#include "rea/dynamics/algorithms.hpp"
#include "rea/model/urdf_loader.hpp"

namespace {

const char* kUsage =
    "usage: rea_dynamics --urdf FILE [--gravity=gx,gy,gz] [--q=v,...] [--qd=v,...]\n"
    "                    [--coordinates=name,...] [--bench N] [--summary]\n"
    "  Prints JSON: coordinates, mass_matrix, bias (generalized forces at zero acceleration)\n"
    "  and root_rows (A, b with root residual = A qdd + b) when the model has a 6-DOF root.\n"
    "  --q/--qd are joint values in the order of --coordinates (default: the model's order);\n"
    "  gravity defaults to 0,-9.81,0 (Y up). --bench N adds crba_us and bias_us, the median\n"
    "  time per call over N calls. --summary prints a readable digest instead of JSON.\n";

using rea::VecX;
using rea::cli::ArgError;

/// Index of each listed coordinate in the model; every movable joint must be listed once.
std::vector<int> coordinateOrder(const rea::model::Model& model, const rea::cli::Args& args) {
  std::vector<int> order(model.nv());
  for (int i = 0; i < model.nv(); ++i) order[i] = i;
  if (!args.has("coordinates")) return order;
  const std::vector<std::string> names = args.list("coordinates");
  if (int(names.size()) != model.nv())
    throw ArgError("--coordinates lists " + std::to_string(names.size()) +
                   " names but the model has " + std::to_string(model.nv()) + " movable joints");
  std::vector<bool> seen(model.nv(), false);
  for (int k = 0; k < model.nv(); ++k) {
    order[k] = model.jointIndex(names[k]);
    if (seen[order[k]]) throw ArgError("--coordinates lists '" + names[k] + "' twice");
    seen[order[k]] = true;
  }
  return order;
}

VecX<double> stateArgument(const rea::cli::Args& args, const std::string& key,
                           const std::vector<int>& order) {
  VecX<double> x = VecX<double>::Zero(int(order.size()));
  if (!args.has(key)) return x;
  const std::vector<double> values = args.numbers(key);
  if (values.size() != order.size())
    throw ArgError("--" + key + " has " + std::to_string(values.size()) + " values, expected " +
                   std::to_string(order.size()) + " (one per coordinate)");
  for (size_t k = 0; k < order.size(); ++k) x[order[k]] = values[k];
  return x;
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

template <class M>
std::string jsonMatrix(const M& m, const std::vector<int>& rows, const std::vector<int>& cols) {
  std::string s = "[";
  for (size_t r = 0; r < rows.size(); ++r) {
    s += r ? ",\n    [" : "\n    [";
    for (size_t c = 0; c < cols.size(); ++c) s += (c ? ", " : "") + number(m(rows[r], cols[c]));
    s += "]";
  }
  return s + "]";
}

template <class V>
std::string jsonVector(const V& v, const std::vector<int>& idx) {
  std::string s = "[";
  for (size_t k = 0; k < idx.size(); ++k) s += (k ? ", " : "") + number(v[idx[k]]);
  return s + "]";
}

/// Median over batches of the mean time per call, in microseconds.
template <class F>
double medianMicroseconds(int calls, F&& f) {
  const int batches = std::min(calls, 21);
  const int per_batch = std::max(1, calls / batches);
  std::vector<double> means;
  for (int b = 0; b < batches; ++b) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < per_batch; ++k) f();
    const auto t1 = std::chrono::steady_clock::now();
    means.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() / per_batch);
  }
  std::nth_element(means.begin(), means.begin() + means.size() / 2, means.end());
  return means[means.size() / 2];
}

/// A readable digest: size, mass, centre of mass, what the root must carry at this state.
void printSummary(const rea::model::Model& model, rea::dynamics::Data<double>& data,
                  const VecX<double>& q, const VecX<double>& qd, const rea::Vec3<double>& g) {
  rea::dynamics::forwardKinematics(model, model.parameters, data, q);
  const rea::Vec3<double> com = rea::dynamics::centerOfMass(model, model.parameters, data);
  std::printf("model %s: %d coordinates, %zu couplings, mass %.3f kg\n", model.name.c_str(),
              model.nv(), model.couplings.size(), model.totalMass());
  std::printf("centre of mass in the world: %.4f %.4f %.4f m\n", com.x(), com.y(), com.z());
  if (!model.hasSixDofRoot()) return;
  rea::dynamics::rootRows(model, model.parameters, data, q, qd, g, {});
  const rea::Vec6<double> W = rea::dynamics::rootWrench(data, rea::Vec6<double>(data.root_b));
  const rea::Vec3<double> moment_at_com = W.head<3>() - com.cross(rea::Vec3<double>(W.tail<3>()));
  std::printf("root load needed at zero acceleration (the residual the REA eliminates):\n");
  std::printf("  force %.3f %.3f %.3f N, moment about the COM %.4f %.4f %.4f N m\n", W[3], W[4],
              W[5], moment_at_com.x(), moment_at_com.y(), moment_at_com.z());
}

int run(const rea::cli::Args& args) {
  const rea::model::Model model = rea::model::loadUrdfFile(args.required("urdf"));
  for (const std::string& w : model.warnings) std::cerr << "rea_dynamics: warning: " << w << "\n";
  const std::vector<int> order = coordinateOrder(model, args);
  const VecX<double> q = stateArgument(args, "q", order);
  const VecX<double> qd = stateArgument(args, "qd", order);
  const std::vector<double> g = args.numbers("gravity", {0.0, -9.81, 0.0});
  if (g.size() != 3) throw ArgError("--gravity needs 3 values gx,gy,gz");
  const rea::Vec3<double> gravity(g[0], g[1], g[2]);

  rea::dynamics::Data<double> data(model);
  if (args.has("summary")) printSummary(model, data, q, qd, gravity);
  rea::dynamics::crba(model, model.parameters, data, q);
  rea::dynamics::bias(model, model.parameters, data, q, qd, gravity);

  std::vector<std::string> names;
  for (int i : order) names.push_back(model.joints[i].name);
  std::ostringstream out;
  out << "{\n  \"model\": \"" << model.name << "\",\n  \"coordinates\": [";
  for (size_t k = 0; k < names.size(); ++k) out << (k ? ", " : "") << '"' << names[k] << '"';
  out << "],\n  \"mass_matrix\": " << jsonMatrix(data.M, order, order)
      << ",\n  \"bias\": " << jsonVector(data.bias, order);
  if (model.hasSixDofRoot()) {
    rea::dynamics::rootRows(model, model.parameters, data, q, qd, gravity, {});
    const std::vector<int> root = {0, 1, 2, 3, 4, 5};
    out << ",\n  \"root_rows\": {\"coordinates\": [";
    for (int k = 0; k < 6; ++k) out << (k ? ", " : "") << '"' << model.joints[k].name << '"';
    out << "],\n    \"A\": " << jsonMatrix(data.root_A, root, order)
        << ",\n    \"b\": " << jsonVector(data.root_b, root) << "}";
  }
  if (args.has("bench") || args.has("summary")) {
    const int calls = args.has("bench") ? int(args.number("bench")) : 20000;
    if (calls < 1) throw ArgError("--bench needs a positive number of calls");
    const double crba_us = medianMicroseconds(
        calls, [&] { rea::dynamics::crba(model, model.parameters, data, q); });
    const double bias_us = medianMicroseconds(
        calls, [&] { rea::dynamics::bias(model, model.parameters, data, q, qd, gravity); });
    out << ",\n  \"crba_us\": " << number(crba_us) << ",\n  \"bias_us\": " << number(bias_us);
    if (args.has("summary")) {
      std::printf("mass matrix %dx%d in %.2f us, bias in %.2f us (median of %d calls)\n",
                  model.nv(), model.nv(), crba_us, bias_us, calls);
      return 0;
    }
  }
  out << "\n}\n";
  std::cout << out.str();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return rea::cli::runMain(argc, argv, kUsage,
                           {"urdf", "gravity", "q", "qd", "coordinates", "bench", "summary"}, run);
}
