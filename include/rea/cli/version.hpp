// The build's version and git commit, for every command's --version and for the provenance
// that summary.json records (generated at build time by cmake/write_version.cmake).
#pragma once

#include <string>

namespace rea::cli {

/// The project version (CMake's project(VERSION)).
const char* version();
/// The git commit the build was made from (12 hex digits, "-dirty" with uncommitted changes to
/// tracked files), or "unknown" outside a git checkout.
const char* commit();
/// "<program> <version> (commit <commit>)".
std::string versionLine(const std::string& program);

}  // namespace rea::cli
