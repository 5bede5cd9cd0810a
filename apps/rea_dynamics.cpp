// rea_dynamics: prints the mass matrix, bias forces and root rows of a URDF model at one state as
// JSON, so the core can be cross-checked against any other rigid-body library.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>

#include "rea/cli/args.hpp"
#include "rea/dynamics/algorithms.hpp"
#include "rea/model/marker_set.hpp"
#include "rea/model/urdf_loader.hpp"

namespace {

const char* kUsage =
    "usage: rea_dynamics --urdf FILE [--gravity=gx,gy,gz] [--q=v,...] [--qd=v,...]\n"
    "                    [--coordinates=name,...] [--markers=FILE.yaml] [--bench N] [--summary]\n"
    "                    [--large-output]\n"
    "  Prints JSON: coordinates, mass_matrix, bias (generalized forces at zero acceleration)\n"
    "  and root_rows (A, b with root residual = A qdd + b) when the model has a 6-DOF root;\n"
    "  with --markers, each marker's world position at q as markers: {name: [x, y, z]}.\n"
    "  --q/--qd are joint values in the order of --coordinates (default: the model's order);\n"
    "  gravity defaults to 0,-9.81,0 (Y up). --bench N adds crba_us and bias_us, the median\n"
    "  time per call over N calls. --summary prints a readable digest instead of JSON, timing\n"
    "  as many calls as fit in 0.5 s per quantity (at most 20000). JSON for more than 500\n"
    "  coordinates (a 250,000-entry matrix) is refused unless --large-output is given.\n";

// Above this the JSON matrix (n^2 numbers of ~22 bytes) stops being something to print by
// default: 500 coordinates make 5.5 MB.
constexpr int kMaxJsonCoordinates = 500;
constexpr double kSummaryBudgetSeconds = 0.5;
constexpr int kSummaryMaxCalls = 20000;

using rea::VecX;
using rea::cli::ArgError;

/// Index of each listed coordinate in the model; every movable joint must be listed once.
std::vector<int> coordinateOrder(const rea::model::Model& model, const rea::cli::Args& args) {
  std::vector<int> order(model.nv());
  for (int i = 0; i < model.nv(); ++i) order[i] = i;
  if (!args.has("coordinates")) return order;
  const std::vector<std::string> names = args.list("coordinates");
  if (int(names.size()) != model.nv())
    throw ArgError("--coordinates lists " + std::to_string(names.size()) + " names but the model has " +
                   std::to_string(model.nv()) + " movable joints");
  std::vector<bool> seen(model.nv(), false);
  for (int k = 0; k < model.nv(); ++k) {
    order[k] = model.jointIndex(names[k]);
    if (seen[order[k]]) throw ArgError("--coordinates lists '" + names[k] + "' twice");
    seen[order[k]] = true;
  }
  return order;
}

VecX<double> stateArgument(const rea::cli::Args& args, const std::string& key, const std::vector<int>& order) {
  VecX<double> x = VecX<double>::Zero(int(order.size()));
  if (!args.has(key)) return x;
  const std::vector<double> values = args.numbers(key);
  if (values.size() != order.size())
    throw ArgError("--" + key + " has " + std::to_string(values.size()) + " values, expected " +
                   std::to_string(order.size()) + " (one per coordinate)");
  for (size_t k = 0; k < order.size(); ++k) x[order[k]] = values[k];
  return x;
}

/// A JSON string literal (URDF names may hold quotes, backslashes or control bytes).
std::string jsonString(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned char>(c));
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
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

/// World positions of a marker set's markers at the state forwardKinematics left in `data`.
std::string jsonMarkers(const rea::model::Model& model, const rea::dynamics::Data<double>& data,
                        const std::string& path) {
  const rea::model::MarkerSet set = rea::model::loadMarkerSet(path);
  set.checkAgainst(model);
  std::string s = "{";
  for (size_t k = 0; k < set.markers.size(); ++k) {
    const rea::model::MarkerDef& m = set.markers[k];
    const rea::model::LinkFrame& f = model.link(m.body);
    const rea::Vec3<double> local = f.pose_in_body.R * m.offset + f.pose_in_body.p;
    const rea::Vec3<double> x = rea::dynamics::pointPosition(data, f.body, local);
    s += (k ? ",\n    " : "\n    ") + jsonString(m.name) + ": [" + number(x.x()) + ", " + number(x.y()) + ", " +
         number(x.z()) + "]";
  }
  return s + "}";
}

struct Timing {
  double median_us = 0;
  int calls = 0;
};

/// Median over batches of the mean time per call, in microseconds. Stops early once
/// `budget_s` has been spent (after at least one call), so large models time fewer calls.
template <class F>
Timing medianMicroseconds(int calls, double budget_s, F&& f) {
  const int batches = std::min(calls, 21);
  const int per_batch = std::max(1, calls / batches);
  std::vector<double> means;
  Timing t;
  const auto start = std::chrono::steady_clock::now();
  for (int b = 0; b < batches; ++b) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < per_batch; ++k) f();
    const auto t1 = std::chrono::steady_clock::now();
    means.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() / per_batch);
    t.calls += per_batch;
    if (std::chrono::duration<double>(t1 - start).count() > budget_s) break;
  }
  std::nth_element(means.begin(), means.begin() + means.size() / 2, means.end());
  t.median_us = means[means.size() / 2];
  return t;
}

/// Calls per batch so that 21 batches fill about the budget, from one timed call.
template <class F>
int callsForBudget(double budget_s, F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  const double one = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double fit = budget_s / std::max(one, 1e-9);
  return int(std::clamp(fit, 1.0, double(kSummaryMaxCalls)));
}

/// A readable digest: size, mass, centre of mass, what the root must carry at this state.
void printSummary(const rea::model::Model& model, rea::dynamics::Data<double>& data, const VecX<double>& q,
                  const VecX<double>& qd, const rea::Vec3<double>& g) {
  rea::dynamics::forwardKinematics(model, model.parameters, data, q);
  const rea::Vec3<double> com = rea::dynamics::centerOfMass(model, model.parameters, data);
  std::printf("model %s: %d coordinates, %zu couplings, mass %.3f kg\n", model.name.c_str(), model.nv(),
              model.couplings.size(), model.totalMass());
  std::printf("centre of mass in the world: %.4f %.4f %.4f m\n", com.x(), com.y(), com.z());
  if (!model.hasSixDofRoot()) return;
  rea::dynamics::rootRows(model, model.parameters, data, q, qd, g, {});
  const rea::Vec6<double> W = rea::dynamics::rootWrench(data, rea::Vec6<double>(data.root_b));
  const rea::Vec3<double> moment_at_com = W.head<3>() - com.cross(rea::Vec3<double>(W.tail<3>()));
  std::printf("root load needed at zero acceleration (the residual the REA eliminates):\n");
  std::printf("  force %.3f %.3f %.3f N, moment about the COM %.4f %.4f %.4f N m\n", W[3], W[4], W[5],
              moment_at_com.x(), moment_at_com.y(), moment_at_com.z());
}

/// The digest, then the time per mass matrix and bias within the summary's time budget.
int printSummaryAndTimes(const rea::model::Model& model, rea::dynamics::Data<double>& data, const VecX<double>& q,
                         const VecX<double>& qd, const rea::Vec3<double>& g) {
  printSummary(model, data, q, qd, g);
  auto crba = [&] { rea::dynamics::crba(model, model.parameters, data, q); };
  auto bias = [&] { rea::dynamics::bias(model, model.parameters, data, q, qd, g); };
  const double half = kSummaryBudgetSeconds / 2;
  const Timing tc = medianMicroseconds(callsForBudget(half, crba), half, crba);
  const Timing tb = medianMicroseconds(callsForBudget(half, bias), half, bias);
  std::printf("mass matrix %dx%d in %.2f us (median, %d calls), bias in %.2f us (%d calls)\n", model.nv(), model.nv(),
              tc.median_us, tc.calls, tb.median_us, tb.calls);
  return 0;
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

  if (!args.has("summary") && !args.has("large-output") && model.nv() > kMaxJsonCoordinates)
    throw ArgError("the model has " + std::to_string(model.nv()) +
                   " coordinates: its mass matrix "
                   "would print " +
                   std::to_string((long long)model.nv() * model.nv()) +
                   " numbers; use --summary for a digest, or --large-output to print it anyway");
  rea::dynamics::Data<double> data(model);
  if (args.has("summary")) return printSummaryAndTimes(model, data, q, qd, gravity);
  rea::dynamics::crba(model, model.parameters, data, q);
  rea::dynamics::bias(model, model.parameters, data, q, qd, gravity);

  std::vector<std::string> names;
  for (int i : order) names.push_back(model.joints[i].name);
  std::ostringstream out;
  out << "{\n  \"model\": " << jsonString(model.name) << ",\n  \"coordinates\": [";
  for (size_t k = 0; k < names.size(); ++k) out << (k ? ", " : "") << jsonString(names[k]);
  out << "],\n  \"mass_matrix\": " << jsonMatrix(data.M, order, order)
      << ",\n  \"bias\": " << jsonVector(data.bias, order);
  if (model.hasSixDofRoot()) {
    rea::dynamics::rootRows(model, model.parameters, data, q, qd, gravity, {});
    const std::vector<int> root = {0, 1, 2, 3, 4, 5};
    out << ",\n  \"root_rows\": {\"coordinates\": [";
    for (int k = 0; k < 6; ++k) out << (k ? ", " : "") << jsonString(model.joints[k].name);
    out << "],\n    \"A\": " << jsonMatrix(data.root_A, root, order)
        << ",\n    \"b\": " << jsonVector(data.root_b, root) << "}";
  }
  if (args.has("markers")) {
    rea::dynamics::forwardKinematics(model, model.parameters, data, q);
    out << ",\n  \"markers\": " << jsonMarkers(model, data, args.required("markers"));
  }
  if (args.has("bench")) {
    const double n = args.number("bench");
    if (!(n >= 1 && n <= 1e9) || n != std::floor(n))
      throw ArgError("--bench needs a whole number of calls from 1 to 1e9");
    const int calls = int(n);
    const double unlimited = std::numeric_limits<double>::infinity();
    const Timing crba =
        medianMicroseconds(calls, unlimited, [&] { rea::dynamics::crba(model, model.parameters, data, q); });
    const Timing bias = medianMicroseconds(calls, unlimited,
                                           [&] { rea::dynamics::bias(model, model.parameters, data, q, qd, gravity); });
    out << ",\n  \"crba_us\": " << number(crba.median_us) << ",\n  \"bias_us\": " << number(bias.median_us);
  }
  out << "\n}\n";
  std::cout << out.str();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return rea::cli::runMain(argc, argv, kUsage,
                           {"urdf", "gravity", "q", "qd", "coordinates", "markers", "bench", "summary", "large-output"},
                           run);
}
