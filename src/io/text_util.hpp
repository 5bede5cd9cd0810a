// Internal helpers shared by the text readers (TRC, MOT/STO, XML). Not installed.
#pragma once

#include "rea/io/error.hpp"

#include <optional>
#include <string>
#include <vector>

namespace rea::io::detail {

/// Reads a whole file into memory; throws InputError if it cannot be opened.
std::string readWholeFile(const std::string& path);

/// Splits text into lines, accepting \n, \r\n and \r endings (the terminators are dropped).
std::vector<std::string> splitLines(const std::string& text);

/// Splits on every tab (empty cells kept: blank TRC cells are meaningful).
std::vector<std::string> splitTabs(const std::string& line);

/// Splits on runs of spaces and tabs (no empty cells).
std::vector<std::string> splitWhitespace(const std::string& line);

std::string trim(const std::string& s);
std::string toLower(std::string s);
bool isBlank(const std::string& s);

/// Parses a whole cell as a double (surrounding blanks allowed). Accepts "nan"/"NaN" only if
/// allowNan. Returns nullopt for anything else (caller reports where).
std::optional<double> parseNumber(const std::string& cell, bool allowNan = false);

/// Parses a decimal integer cell; nullopt if it is not one.
std::optional<long> parseInteger(const std::string& cell);

/// "file:line: " prefix for messages (line is 1-based).
std::string at(const std::string& path, std::size_t line);

/// Quoted cell for messages, shortened if long.
std::string quote(const std::string& s);

}  // namespace rea::io::detail
