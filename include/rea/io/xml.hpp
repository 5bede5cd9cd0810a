// XML for OpenSim setup files such as ExternalLoads, read with tinyxml2 (Debian's, maintained)
// into a small owned tree: elements, attributes, text, comments, CDATA, the XML declaration and
// the five predefined entities (plus numeric character references). Before parsing, the text
// is checked against XmlLimits (size, nesting depth, no DOCTYPE declarations); unknown
// entities are refused. No namespaces or validation.
#pragma once

#include "rea/io/error.hpp"

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace rea::io {

struct XmlElement {
  std::string name;
  std::vector<std::pair<std::string, std::string>> attributes;
  std::string text;  ///< concatenated character data directly inside this element
  std::vector<std::unique_ptr<XmlElement>> children;
  int line = 0;  ///< line of the start tag (1-based)

  /// First child element with this name, or nullptr.
  const XmlElement* child(const std::string& name) const;
  /// All child elements with this name.
  std::vector<const XmlElement*> childrenNamed(const std::string& name) const;
  /// Attribute value, or empty string.
  std::string attribute(const std::string& name) const;
  /// Text with leading/trailing white space removed.
  std::string trimmedText() const;
};

/// Parses XML text; `source` names the input in error messages (file:line: ...).
std::unique_ptr<XmlElement> parseXml(const std::string& text, const std::string& source);
/// Reads and parses an XML file.
std::unique_ptr<XmlElement> readXmlFile(const std::string& path);

}  // namespace rea::io
