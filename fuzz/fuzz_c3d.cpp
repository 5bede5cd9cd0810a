// libFuzzer target: the C3D reader, force platforms included.
#include "fuzz_common.hpp"
#include "rea/io/c3d.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = rea_fuzz::inputFile(data, size, "c3d");
  rea_fuzz::expectOnlyInputErrors([&] { rea::io::readC3d(path); });
  return 0;
}
