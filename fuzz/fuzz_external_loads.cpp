// libFuzzer target: the ExternalLoads XML reader (tinyxml2 behind the XML limits).
#include "fuzz_common.hpp"
#include "rea/io/external_loads.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = rea_fuzz::inputFile(data, size, "xml");
  rea_fuzz::expectOnlyInputErrors([&] { rea::io::readExternalLoads(path); });
  return 0;
}
