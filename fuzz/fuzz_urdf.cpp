// libFuzzer target: the URDF loader (limits, tinyxml2 index, urdfdom, tree building).
#include "fuzz_common.hpp"
#include "rea/model/urdf_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  rea_fuzz::expectOnlyInputErrors([&] { rea::model::loadUrdfString(rea_fuzz::text(data, size), "fuzz.urdf"); });
  return 0;
}
