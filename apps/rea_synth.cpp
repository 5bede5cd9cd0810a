// rea_synth: the built-in synthetic subject. From a model (URDF) and its marker set, writes a
// noisy static standing trial, a noisy walking trial (about 1.3 m/s, gait cycle 1.1 s) and the
// walking trial's true coordinates, so rea_scale and rea_ik can be run and checked without
// outside data (see rea/synth/synthetic.hpp for the motion).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <string>

#include "rea/cli/args.hpp"
#include "rea/io/error.hpp"
#include "rea/io/trc.hpp"
#include "rea/model/marker_set.hpp"
#include "rea/model/urdf_loader.hpp"
#include "rea/scale/scale.hpp"
#include "rea/synth/synthetic.hpp"
#include "rea/synth/synthetic_rea.hpp"

namespace {

constexpr int kBadInput = 2;

const char* kUsage =
    "usage: rea_synth --urdf FILE --markers FILE.yaml --out DIR [--noise-mm 1.0] [--seed N]\n"
    "                 [--cycles 2] [--soft-tissue-mm 0] [--static-frames 100] [--keep-markers]\n"
    "                 [--landmarks-from SCALE.yaml]\n"
    "  Writes DIR/static.trc (standing, arms slightly abducted, every marker), DIR/walk.trc\n"
    "  (a periodic gait of cycle 1.1 s at 1.3 m/s, static-only markers left out; 100 Hz, mm)\n"
    "  and DIR/walk_truth.mot (the walking trial's true coordinates, degrees). --noise-mm is\n"
    "  the standard deviation per axis of the Gaussian marker noise; --soft-tissue-mm adds a\n"
    "  low-frequency artefact of that amplitude to each walking marker and axis.\n"
    "  The subject's markers are the given set with the knee/ankle pairs and pelvis markers\n"
    "  moved so that rea_scale's landmark rules find the model's own joints (see\n"
    "  rea::prep::alignLandmarks); --keep-markers uses the set as given. The rules are the\n"
    "  project's marker names unless --landmarks-from names a rea_scale config, whose\n"
    "  landmarks (marker names, knee/ankle widths, sacrum or PSIS) are used instead. The set\n"
    "  used is written as DIR/markers.yaml.\n"
    "\n"
    "       rea_synth --urdf FILE --markers FILE.yaml --rea DIR [--perturb-seed N] [--noise-mm 1.0]\n"
    "                 [--seed N] [--keep-markers] [--landmarks-from SCALE.yaml]\n"
    "  The REA's synthetic subject (rea/synth/synthetic_rea.hpp) instead: a true model (the\n"
    "  URDF's masses, principal inertias +-5 %, centres of mass +-3 mm, hip/knee/ankle/subtalar\n"
    "  origins +-3 mm and +-3 deg; --perturb-seed) and two walking trials with ground\n"
    "  reactions consistent with it: walk_calib (1.3 m/s, cycle 1.1 s, noise seed --seed) and\n"
    "  walk_track (1.2 m/s, 1.15 s, seed + 1), each from 0.1 s before a right heel strike\n"
    "  for 1.6 cycles. Writes DIR/<trial>.trc (100 Hz, mm), <trial>_grf.mot (1000 Hz, OpenSim\n"
    "  columns, right foot ground_*, left 1_ground_*), <trial>_grf.xml (ExternalLoads: calcn_r,\n"
    "  calcn_l, in ground), <trial>_truth.mot, true_model.urdf, truth_parameters.csv,\n"
    "  markers.yaml and static.trc (standing, every marker, --static-frames), and prints each\n"
    "  trial's largest COP offset and root residual.\n";

using rea::cli::ArgError;

double nonNegative(const rea::cli::Args& args, const std::string& key, double fallback) {
  if (!args.has(key)) return fallback;
  const double v = args.number(key);
  if (v < 0) throw ArgError("--" + key + " must not be negative");
  return v;
}

std::uint64_t seedArg(const rea::cli::Args& args, const std::string& key, std::uint64_t fallback) {
  if (!args.has(key)) return fallback;
  const double s = args.number(key);
  if (s < 0 || s != std::floor(s) || s > 9.0e15) throw ArgError("--" + key + " must be a whole number >= 0");
  return static_cast<std::uint64_t>(s);
}

rea::model::MarkerSet subjectMarkers(const rea::cli::Args& args, const rea::model::Model& model,
                                     const std::string& markers) {
  rea::model::MarkerSet set = rea::model::loadMarkerSet(markers);
  set.checkAgainst(model);
  if (args.has("keep-markers")) return set;
  rea::prep::LandmarkRules rules;
  if (args.has("landmarks-from"))
    rules = rea::prep::landmarkRules(rea::prep::loadScaleConfig(args.required("landmarks-from")).landmarks);
  return rea::prep::alignLandmarks(model, set, rules);
}

/// --rea DIR: the true model and the two trials with consistent ground reactions.
int runRea(const rea::cli::Args& args, const rea::prep::SyntheticOptions& o) {
  const std::string urdf = args.required("urdf"), markers = args.required("markers"), dir = args.required("rea");
  rea::prep::PerturbationOptions perturb;
  perturb.seed = seedArg(args, "perturb-seed", perturb.seed);
  rea::model::Model nominal, truth;
  rea::model::MarkerSet set;
  std::vector<rea::prep::ReaTrial> trials;
  try {
    nominal = rea::model::loadUrdfFile(urdf);
    set = subjectMarkers(args, nominal, markers);
    truth = nominal;
    truth.parameters = rea::prep::perturbParameters(nominal, perturb);
    rea::prep::ReaTrialOptions calib, track;
    calib.name = "walk_calib";
    calib.noise_mm = track.noise_mm = o.noise_mm;
    calib.seed = o.seed;
    track.name = "walk_track";
    track.speed_m_s = 1.2;
    track.period_s = 1.15;
    track.seed = o.seed + 1;
    trials = {rea::prep::generateReaTrial(truth, set, calib), rea::prep::generateReaTrial(truth, set, track)};
  } catch (const std::exception& e) {  // model, marker set, scale config or dynamics refused
    std::cerr << "rea_synth: " << e.what() << "\n";
    return kBadInput;
  }
  rea::io::MarkerTable standing;
  try {
    // A standing trial of the true model (every marker), for rea_scale in a full pipeline.
    standing = rea::prep::syntheticStaticTrial(truth, set, o);
  } catch (const std::exception& e) {
    std::cerr << "rea_synth: " << e.what() << "\n";
    return kBadInput;
  }
  try {
    rea::prep::writeReaSubject(nominal, truth.parameters, trials, dir);
    rea::io::writeTrc(dir + "/static.trc", standing, 5);
    rea::model::saveMarkerSet(set, dir + "/markers.yaml",
                              "the REA synthetic subject's markers (rea_synth --rea, from " + markers + ")");
  } catch (const std::exception& e) {
    std::cerr << "rea_synth: " << e.what() << "\n";
    return kBadInput;
  }
  std::printf("true model: mass %.3f kg (nominal %.3f kg), perturbation seed %llu\n", truth.totalMass(),
              nominal.totalMass(), static_cast<unsigned long long>(perturb.seed));
  for (const rea::prep::ReaTrial& t : trials)
    std::printf(
        "%s: %d marker frames, %d force samples, right heel strikes at %.3f and %.3f s; "
        "largest COP offset %.1f mm, largest root residual with the loads %.2e N/N m\n",
        t.name.c_str(), t.markers.numFrames(), t.loads.numSamples(), t.heel_strike_s, t.heel_strike_s + t.period_s,
        1000 * t.max_cop_offset_m, t.max_root_residual);
  std::printf("noise %.2f mm per axis (seeds %llu, %llu)\n", o.noise_mm, static_cast<unsigned long long>(o.seed),
              static_cast<unsigned long long>(o.seed + 1));
  std::printf(
      "wrote %s/{walk_calib,walk_track}{.trc,_grf.mot,_grf.xml,_truth.mot}, static.trc, "
      "true_model.urdf, truth_parameters.csv, markers.yaml\n",
      dir.c_str());
  return 0;
}

int run(const rea::cli::Args& args) {
  rea::prep::SyntheticOptions o;
  o.noise_mm = nonNegative(args, "noise-mm", o.noise_mm);
  o.soft_tissue_mm = nonNegative(args, "soft-tissue-mm", o.soft_tissue_mm);
  o.cycles = nonNegative(args, "cycles", o.cycles);
  if (!(o.cycles > 0) || o.cycles > 100) throw ArgError("--cycles must be in (0, 100]");
  if (args.has("seed")) {
    const double s = args.number("seed");
    if (s < 0 || s != std::floor(s) || s > 9.0e15) throw ArgError("--seed must be a whole number >= 0");
    o.seed = static_cast<std::uint64_t>(s);
  }
  if (args.has("static-frames")) {
    const double n = args.number("static-frames");
    if (n < 1 || n != std::floor(n) || n > 100000)
      throw ArgError("--static-frames must be a whole number in 1..100000");
    o.static_frames = int(n);
  }
  if (args.has("rea")) return runRea(args, o);
  const std::string urdf = args.required("urdf"), markers = args.required("markers"), out = args.required("out");

  rea::prep::SyntheticTrials trials;
  rea::model::MarkerSet set;
  std::vector<std::pair<std::string, double>> moved;
  try {
    const rea::model::Model model = rea::model::loadUrdfFile(urdf);
    set = rea::model::loadMarkerSet(markers);
    set.checkAgainst(model);
    if (!args.has("keep-markers")) {
      rea::prep::LandmarkRules rules;
      if (args.has("landmarks-from"))
        rules = rea::prep::landmarkRules(rea::prep::loadScaleConfig(args.required("landmarks-from")).landmarks);
      set = rea::prep::alignLandmarks(model, set, rules, &moved);
    }
    trials = rea::prep::generateSyntheticTrials(model, set, o);
  } catch (const rea::model::ModelError& e) {
    std::cerr << "rea_synth: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "rea_synth: " << e.what() << "\n";
    return kBadInput;
  } catch (const rea::config::ConfigError& e) {
    std::cerr << "rea_synth: " << e.what() << "\n";
    return kBadInput;
  }
  try {
    rea::prep::writeSyntheticTrials(trials, out);
    rea::model::saveMarkerSet(set, out + "/markers.yaml",
                              "the synthetic subject's markers (rea_synth, from " + markers + ")");
  } catch (const std::exception& e) {  // unwritable directory and the like
    std::cerr << "rea_synth: " << e.what() << "\n";
    return kBadInput;
  }
  std::printf("static trial: %d frames, %d markers; walking trial: %d frames (%.2f s), %d markers\n",
              trials.static_trial.numFrames(), trials.static_trial.numMarkers(), trials.walk.numFrames(),
              trials.walk.times[trials.walk.numFrames() - 1], trials.walk.numMarkers());
  std::printf("noise %.2f mm per axis (seed %llu), soft tissue %.2f mm\n", o.noise_mm,
              static_cast<unsigned long long>(o.seed), o.soft_tissue_mm);
  if (!moved.empty()) {
    std::printf("landmark markers moved onto the model's joints (mm):");
    for (const auto& [name, mm] : moved) std::printf(" %s %.1f", name.c_str(), mm);
    std::printf("\n");
  }
  std::printf("wrote %s/{static.trc, walk.trc, walk_truth.mot, markers.yaml}\n", out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return rea::cli::runMain(argc, argv, kUsage,
                           {"urdf", "markers", "out", "noise-mm", "seed", "cycles", "soft-tissue-mm", "static-frames",
                            "keep-markers", "landmarks-from", "rea", "perturb-seed"},
                           run);
}
