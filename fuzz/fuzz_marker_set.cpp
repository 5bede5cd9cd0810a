// libFuzzer target: the marker-set YAML reader.
#include "fuzz_common.hpp"
#include "rea/model/marker_set.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = rea_fuzz::inputFile(data, size, "yaml");
  rea_fuzz::expectOnlyInputErrors([&] { rea::model::loadMarkerSet(path); });
  return 0;
}
