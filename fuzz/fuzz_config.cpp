// libFuzzer target: the run-config layer: parse, then read every value every way the schema
// readers do (numbers, integers, booleans, strings, paths, sequences, unknown-key checks).
#include <vector>

#include "fuzz_common.hpp"

namespace {

void readAll(const rea::config::ConfigNode& root) {
  std::vector<rea::config::ConfigNode> todo{root};
  for (std::size_t visited = 0; !todo.empty() && visited < 10000; ++visited) {
    const rea::config::ConfigNode n = todo.back();
    todo.pop_back();
    if (n.isMap()) {
      n.rejectUnknownKeys({"trial", "ik", "scale", "markers", "filter", "window"});
      for (const auto& entry : n.entries()) todo.push_back(entry.second);
    } else if (n.isSequence()) {
      for (const auto& e : n.elements()) todo.push_back(e);
    } else if (n.isScalar()) {
      for (int how = 0; how < 6; ++how) {
        rea_fuzz::expectOnlyInputErrors([&] {
          switch (how) {
            case 0:
              n.number();
              break;
            case 1:
              n.integer();
              break;
            case 2:
              n.boolean();
              break;
            case 3:
              n.string();
              break;
            case 4:
              n.path();
              break;
            default:
              n.positive();
              break;
          }
        });
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  rea_fuzz::expectOnlyInputErrors(
      [&] { readAll(rea::config::ConfigNode::parse(rea_fuzz::text(data, size), "fuzz.yaml")); });
  return 0;
}
