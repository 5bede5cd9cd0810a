// The `rea:` section's schema (src/elim/run_schema.cpp): parseRunConfig (run.hpp) reads with it,
// and the effective config and the reference docs are printed from it.
#pragma once

#include <string>

#include "rea/config/schema.hpp"
#include "rea/elim/run.hpp"

namespace rea::elim {

const config::Schema<RunConfig>& runConfigSchema();

/// The effective config as YAML (every key, defaults filled): --print-config.
std::string printRunConfig(const RunConfig& c);

/// docs/config.md: the reference table of every key of the rea: and ik: sections.
std::string runConfigMarkdown();

}  // namespace rea::elim
