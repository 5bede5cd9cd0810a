// rea_synth: the built-in synthetic subject. From a model (URDF) and its marker set, writes a
// noisy static standing trial, a noisy walking trial (about 1.3 m/s, gait cycle 1.1 s) and the
// walking trial's true coordinates, so rea_scale and rea_ik can be run and checked without
// outside data (see rea/prep/synthetic.hpp for the motion).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <string>

#include "rea/cli/args.hpp"
#include "rea/io/error.hpp"
#include "rea/model/marker_set.hpp"
#include "rea/model/urdf_loader.hpp"
#include "rea/prep/scale.hpp"
#include "rea/prep/synthetic.hpp"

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
    "  used is written as DIR/markers.yaml.\n";

using rea::cli::ArgError;

double nonNegative(const rea::cli::Args& args, const std::string& key, double fallback) {
  if (!args.has(key)) return fallback;
  const double v = args.number(key);
  if (v < 0) throw ArgError("--" + key + " must not be negative");
  return v;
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
    if (n < 1 || n != std::floor(n) || n > 100000) throw ArgError("--static-frames must be a whole number in 1..100000");
    o.static_frames = int(n);
  }
  const std::string urdf = args.required("urdf"), markers = args.required("markers"),
                    out = args.required("out");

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
              trials.static_trial.numFrames(), trials.static_trial.numMarkers(),
              trials.walk.numFrames(), trials.walk.times[trials.walk.numFrames() - 1],
              trials.walk.numMarkers());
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
                           {"urdf", "markers", "out", "noise-mm", "seed", "cycles",
                            "soft-tissue-mm", "static-frames", "keep-markers", "landmarks-from"},
                           run);
}
