// libFuzzer target: the MOT/STO reader.
#include "fuzz_common.hpp"
#include "rea/io/storage.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = rea_fuzz::inputFile(data, size, "mot");
  rea_fuzz::expectOnlyInputErrors([&] { rea::io::readStorage(path); });
  return 0;
}
