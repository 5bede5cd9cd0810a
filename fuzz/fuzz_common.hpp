// Shared by the libFuzzer targets: readers that take a path get the input through a file of
// this process, and the errors a reader is meant to raise for bad input are not findings.
// Anything else -- a crash, a sanitizer report, another exception, a hang or runaway memory --
// is (scripts/fuzz.sh turns each into a regression test).
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "rea/config/config.hpp"
#include "rea/io/error.hpp"
#include "rea/model/model.hpp"

namespace rea_fuzz {

/// Writes the input to a per-process file with extension `ext` and returns its path.
inline std::string inputFile(const std::uint8_t* data, std::size_t size, const std::string& ext) {
  const std::string path = "/tmp/rea_fuzz_" + std::to_string(::getpid()) + "." + ext;
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), long(size));
  return path;
}

inline std::string text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// Runs `f`, ignoring the error types that report bad input.
template <class F>
void expectOnlyInputErrors(F&& f) {
  try {
    f();
  } catch (const rea::io::InputError&) {
  } catch (const rea::model::ModelError&) {
  } catch (const rea::config::ConfigError&) {}
}

}  // namespace rea_fuzz
