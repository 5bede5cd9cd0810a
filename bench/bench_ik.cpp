// Inverse kinematics on a trial of the size a gait lab captures: the shipped 1BJM model and its
// 41 dynamic markers, one 115-frame walking cycle at 100 Hz from the built-in synthetic subject
// with 1 mm noise and 8 mm soft-tissue-like artefact, solved with every marker offset moved
// 10 mm from the generating one (a calibration is never exact): residuals of real-data size.
//   bench_ik [google-benchmark flags]     counters: ms per frame
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "rea/config/config.hpp"
#include "rea/ik/ik_config.hpp"
#include "rea/scale/scale.hpp"

#include "rea/model/urdf_loader.hpp"
#include "rea/ik/ik.hpp"
#include "rea/ik/ik_run.hpp"
#include "rea/synth/synthetic.hpp"

namespace {

using namespace rea;

const std::string kSource = REA_SOURCE_DIR;

struct Fixture {
  model::Model model;
  model::MarkerSet set;  // offsets 10 mm off the generating ones
  io::MarkerTable walk;
  prep::MarkerWeights weights;
  std::vector<std::string> refine = {"R.Acromium", "L.Acromium", "R.Bicep", "L.Bicep", "R.Elbow", "L.Elbow"};

  static const Fixture& get() {
    static const Fixture f = [] {
      Fixture x;
      x.model = model::loadUrdfFile(kSource + "/models/rea_1bjm.urdf");
      const model::MarkerSet truth = model::loadMarkerSet(kSource + "/models/rea_1bjm_markers.yaml");
      prep::SyntheticOptions o;
      o.rate_hz = 100.0;
      o.cycles = 114.0 / 110.0;  // 115 frames at 100 Hz, 1.1 s cycles
      o.soft_tissue_mm = 8.0;
      o.seed = 3;
      x.walk = prep::generateSyntheticTrials(x.model, truth, o).walk;
      x.set = truth;
      std::mt19937 rng(11);
      std::normal_distribution<double> n(0.0, 1.0);
      for (model::MarkerDef& m : x.set.markers) {
        const Vec3<double> d(n(rng), n(rng), n(rng));
        m.offset += 0.010 * d.normalized();
      }
      x.weights.groups = {{"foot", 10}, {"pelvis", 5}, {"shank", 3}, {"thigh", 1.5}, {"arm", 0.5}, {"trunk", 0.5}};
      return x;
    }();
    return f;
  }
};

// Frames per second of CPU time; Google Benchmark prints its inverse (time per frame) with the
// kInvert flag, e.g. "frame_time=5.3ms".
void perFrame(benchmark::State& state, int frames_per_iteration) {
  state.counters["frame_time"] = benchmark::Counter(
      frames_per_iteration, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// The whole sequence: first frame from scratch (heading search), then warm-started frames.
void BM_IkSequence(benchmark::State& state) {
  const Fixture& f = Fixture::get();
  const prep::FrameIk ik(f.model, f.set, f.walk.names, f.weights);
  int unconverged = 0;
  for (auto _ : state) {
    const prep::IkSequence seq = prep::solveSequence(ik, f.walk);
    unconverged = seq.unconverged_frames;
    benchmark::DoNotOptimize(seq.q.data());
  }
  perFrame(state, f.walk.numFrames());
  state.counters["frames"] = f.walk.numFrames();
  state.counters["markers"] = double(ik.markers().size());
  state.counters["unconverged"] = unconverged;
}

// rea_ik with refine_offsets (3 iterations) as the shipped configs run it; `warm`: each pass
// starts every frame from the previous pass's solution (what rea_ik does), else from the
// previous frame with a heading search at the first.
template <bool warm>
void BM_IkSequenceRefined(benchmark::State& state) {
  const Fixture& f = Fixture::get();
  for (auto _ : state) {
    model::MarkerSet set = f.set;
    prep::IkSequence seq = prep::solveSequence(prep::FrameIk(f.model, set, f.walk.names, f.weights), f.walk);
    for (int it = 0; it < 3; ++it) {
      set = prep::refineMarkerOffsets(f.model, set, seq, f.walk, f.refine);
      seq = prep::solveSequence(prep::FrameIk(f.model, set, f.walk.names, f.weights), f.walk, warm ? &seq : nullptr);
    }
    benchmark::DoNotOptimize(seq.q.data());
  }
  perFrame(state, f.walk.numFrames());
}

// The first frame alone: root from four headings, then the full solve.
void BM_IkFirstFrame(benchmark::State& state) {
  const Fixture& f = Fixture::get();
  const prep::FrameIk ik(f.model, f.set, f.walk.names, f.weights);
  VecX<double> q;
  for (auto _ : state) {
    const prep::IkFrameResult r = ik.solveFromScratch(f.walk.frames[0], q);
    benchmark::DoNotOptimize(r.weighted_cost);
  }
  perFrame(state, 1);
}

// One warm-started frame (the mid-cycle frame from the previous frame's solution).
void BM_IkWarmFrame(benchmark::State& state) {
  const Fixture& f = Fixture::get();
  const prep::FrameIk ik(f.model, f.set, f.walk.names, f.weights);
  const int mid = f.walk.numFrames() / 2;
  VecX<double> start;
  ik.solveFromScratch(f.walk.frames[mid - 1], start);
  int iterations = 0;
  for (auto _ : state) {
    VecX<double> q = start;
    const prep::IkFrameResult r = ik.solve(f.walk.frames[mid], q);
    iterations = r.iterations;
    benchmark::DoNotOptimize(q.data());
  }
  perFrame(state, 1);
  state.counters["iterations"] = iterations;
}

// rea_ik's whole run (prep::runIk) on the shared treadmill walking trial, one gait cycle, with
// the shipped config (offset refinement, best cases) and a model rea_scale calibrated from the
// static trial; skipped without ../shared/data.
void BM_IkSharedWalking(benchmark::State& state) {
  const std::string shared = kSource + "/../shared/data/walking-subject01/subject01_static.trc";
  if (!std::ifstream(shared)) {
    state.SkipWithError("no ../shared/data");
    return;
  }
  prep::ScaleConfig sc = prep::loadScaleConfig(kSource + "/config/scale_walking_subject01.yaml");
  const prep::ScaleResult scaled = prep::calibrate(sc);
  const std::string dir = "/tmp/rea_bench_ik";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/model.urdf") << scaled.urdf;
  model::saveMarkerSet(scaled.markers, dir + "/markers.yaml");
  const config::ConfigNode root = config::ConfigNode::load(kSource + "/config/ik_walking_subject01.yaml");
  prep::IkRunConfig cfg = prep::parseIkConfig(root["ik"]);
  cfg.model_path = dir + "/model.urdf";
  cfg.marker_set_path = dir + "/markers.yaml";
  if (state.range(0) == 0) cfg.refine_markers.clear();
  if (state.range(1) == 1) {  // the tolerances before bench_ik existed, for comparison
    cfg.options.function_tolerance = 1e-12;
    cfg.options.parameter_tolerance = 1e-12;
  }
  const prep::Trial trial = prep::loadTrial(root["trial"]);
  for (auto _ : state) {
    const prep::IkRunResult r = prep::runIk(cfg, trial);
    benchmark::DoNotOptimize(r.sequence.q.data());
  }
  perFrame(state, trial.markers.numFrames());
  state.counters["frames"] = trial.markers.numFrames();
}

BENCHMARK(BM_IkSharedWalking)
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->ArgNames({"refine", "tol1e-12"})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IkSequence)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IkSequenceRefined<false>)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IkSequenceRefined<true>)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IkFirstFrame)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IkWarmFrame)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
