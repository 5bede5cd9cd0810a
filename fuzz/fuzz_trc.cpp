// libFuzzer target: the TRC reader.
#include "fuzz_common.hpp"
#include "rea/io/trc.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = rea_fuzz::inputFile(data, size, "trc");
  rea_fuzz::expectOnlyInputErrors([&] { rea::io::readTrc(path); });
  return 0;
}
