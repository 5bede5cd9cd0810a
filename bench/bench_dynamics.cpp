// Mass matrix, bias and both together on a URDF model (default: the shipped 1BJM full-body
// model), in double and with Jets of width 8 and 32. Run scripts/bench.sh for the comparison
// with Pinocchio on the same URDF.
//   bench_dynamics [--urdf=FILE] [google-benchmark flags]
#include <benchmark/benchmark.h>

#include <cstring>
#include <random>

#include "rea/dynamics/algorithms.hpp"
#include "rea/model/urdf_loader.hpp"

namespace {

std::string g_urdf = std::string(REA_SOURCE_DIR) + "/models/rea_1bjm.urdf";

struct Fixture {
  rea::model::Model model;
  rea::VecX<double> q, qd;
  static const Fixture& get() {
    static const Fixture f = [] {
      Fixture x;
      x.model = rea::model::loadUrdfFile(g_urdf);
      std::mt19937 rng(42);
      std::uniform_real_distribution<double> u(-0.5, 0.5);
      x.q.resize(x.model.nv());
      x.qd.resize(x.model.nv());
      for (int i = 0; i < x.model.nv(); ++i) {
        x.q[i] = u(rng);
        x.qd[i] = 2 * u(rng);
      }
      return x;
    }();
    return f;
  }
};

/// Jets seeded on the first derivative slots so the derivative arithmetic is not trivially zero.
template <class S>
rea::VecX<S> lift(const rea::VecX<double>& x) {
  rea::VecX<S> out = x.cast<S>();
  if constexpr (!std::is_same_v<S, double>)
    for (int i = 0; i < out.size() && i < S::DIMENSION; ++i) out[i].v[i] = 1.0;
  return out;
}

enum class What { MassMatrix, Bias, Both };

template <class S, What what>
void BM_Dynamics(benchmark::State& state) {
  const Fixture& f = Fixture::get();
  const rea::model::Parameters<S> params = f.model.parameters.template cast<S>();
  rea::dynamics::Data<S> data(f.model);
  const rea::VecX<S> q = lift<S>(f.q), qd = lift<S>(f.qd);
  const rea::Vec3<double> g(0.0, -9.81, 0.0);
  for (auto _ : state) {
    if constexpr (what == What::MassMatrix) rea::dynamics::crba(f.model, params, data, q);
    if constexpr (what == What::Bias) rea::dynamics::bias(f.model, params, data, q, qd, g);
    if constexpr (what == What::Both) rea::dynamics::massMatrixAndBias(f.model, params, data, q, qd, g);
    benchmark::DoNotOptimize(data.M.data());
    benchmark::DoNotOptimize(data.bias.data());
    benchmark::ClobberMemory();
  }
  state.counters["dof"] = f.model.nv();
}

using rea::dynamics::Jet32;
using rea::dynamics::Jet8;
BENCHMARK(BM_Dynamics<double, What::MassMatrix>)->Name("crba/double");
BENCHMARK(BM_Dynamics<double, What::Bias>)->Name("bias/double");
BENCHMARK(BM_Dynamics<double, What::Both>)->Name("crba+bias/double");
BENCHMARK(BM_Dynamics<Jet8, What::MassMatrix>)->Name("crba/jet8");
BENCHMARK(BM_Dynamics<Jet8, What::Bias>)->Name("bias/jet8");
BENCHMARK(BM_Dynamics<Jet8, What::Both>)->Name("crba+bias/jet8");
BENCHMARK(BM_Dynamics<Jet32, What::MassMatrix>)->Name("crba/jet32");
BENCHMARK(BM_Dynamics<Jet32, What::Bias>)->Name("bias/jet32");
BENCHMARK(BM_Dynamics<Jet32, What::Both>)->Name("crba+bias/jet32");

}  // namespace

int main(int argc, char** argv) {
  // Our own flag first; everything else goes to Google Benchmark.
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--urdf=", 7) == 0)
      g_urdf = argv[i] + 7;
    else
      rest.push_back(argv[i]);
  }
  int n = int(rest.size());
  benchmark::Initialize(&n, rest.data());
  try {
    Fixture::get();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_dynamics: %s\n", e.what());
    return 2;
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
