// Limits every XML input (URDF, ExternalLoads) is checked against before any parser sees it.
//
// Why: XML parsers recurse per nesting level and expand entities; a file with 100,000 nested
// elements or an entity bomb must be refused in linear time with a byte offset, not crash or
// hang inside a library. The check is a single forward scan that only tracks tags, comments,
// CDATA, processing instructions and declarations; well-formedness is left to the parser.
// Header only, so rea_lib_model can use it without depending on rea_lib_io.
#pragma once

#include <algorithm>
#include <cstddef>
#include <string>

namespace rea::io {

struct XmlLimits {
  std::size_t max_bytes = 16u << 20;  ///< 16 MiB: far above any URDF or ExternalLoads seen
  int max_depth = 64;                 ///< element nesting; real files nest fewer than 10 deep
};

namespace detail {

inline std::string xmlPosition(const std::string& text, std::size_t offset) {
  const auto line = 1 + std::count(text.begin(), text.begin() + long(offset), '\n');
  return "byte " + std::to_string(offset) + " (line " + std::to_string(line) + ")";
}

/// End of the construct starting at `from` that closes with `end`, or npos.
inline std::size_t xmlSkipPast(const std::string& text, std::size_t from, const char* end) {
  const std::size_t e = text.find(end, from);
  return e == std::string::npos ? e : e + std::char_traits<char>::length(end);
}

/// Position just past the '>' closing the tag at `from`, honouring quoted attribute values.
inline std::size_t xmlTagEnd(const std::string& text, std::size_t from) {
  char quote = 0;
  for (std::size_t i = from; i < text.size(); ++i) {
    const char c = text[i];
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '>') {
      return i + 1;
    }
  }
  return std::string::npos;
}

}  // namespace detail

/// Empty if `text` is within the limits, else what is wrong and where ("byte N (line L): ...").
/// Refuses document type declarations with an internal subset (where entities are declared).
inline std::string xmlLimitViolation(const std::string& text, const XmlLimits& limits = {}) {
  using namespace detail;
  if (text.size() > limits.max_bytes)
    return std::to_string(text.size()) + " bytes, more than the limit of " + std::to_string(limits.max_bytes) +
           " bytes for an XML file";
  int depth = 0;
  std::size_t i = text.find('<');
  while (i != std::string::npos && i < text.size()) {
    std::size_t next = std::string::npos;
    if (text.compare(i, 4, "<!--") == 0) {
      next = xmlSkipPast(text, i + 4, "-->");
    } else if (text.compare(i, 9, "<![CDATA[") == 0) {
      next = xmlSkipPast(text, i + 9, "]]>");
    } else if (text.compare(i, 2, "<?") == 0) {
      next = xmlSkipPast(text, i + 2, "?>");
    } else if (text.compare(i, 2, "<!") == 0) {
      next = xmlTagEnd(text, i);
      const std::size_t bracket = text.find('[', i);
      if (bracket != std::string::npos && (next == std::string::npos || bracket < next))
        return xmlPosition(text, i) + ": a DOCTYPE with declarations (entities are not accepted)";
    } else if (text.compare(i, 2, "</") == 0) {
      --depth;
      next = xmlTagEnd(text, i);
    } else {
      next = xmlTagEnd(text, i);
      const bool empty_element = next != std::string::npos && text[next - 2] == '/';
      if (!empty_element && ++depth > limits.max_depth)
        return xmlPosition(text, i) + ": elements nested more than " + std::to_string(limits.max_depth) + " deep";
    }
    if (next == std::string::npos) break;  // unterminated: the parser reports it
    i = text.find('<', next);
  }
  return {};
}

}  // namespace rea::io
