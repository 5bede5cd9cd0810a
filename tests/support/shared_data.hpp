// Tests that read the example trials in ../shared (REA_SHARED_DIR): a missing file skips the
// test, except under CI=true, where it fails.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace rea::test {

inline std::string sharedDir() {
  const char* env = std::getenv("REA_SHARED_DIR");
  return env ? std::string(env) : std::string(REA_SOURCE_DIR) + "/../shared";
}

inline bool inCi() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}

}  // namespace rea::test

/// Declares `var` as the path of `rel` under the shared directory; skips (fails under CI=true)
/// when the file is missing.
#define REA_REQUIRE_SHARED(var, rel)                                               \
  const std::string var = rea::test::sharedDir() + "/" + (rel);                    \
  if (!std::filesystem::exists(var)) {                                             \
    if (rea::test::inCi()) FAIL() << "shared data file missing under CI: " << var; \
    GTEST_SKIP() << "shared data file not present: " << var;                       \
  }
