#include "rea/io/xml.hpp"

#include "rea/io/xml_limits.hpp"
#include "text_util.hpp"

#include <tinyxml2.h>

#include <algorithm>

namespace rea::io {

using namespace detail;

const XmlElement* XmlElement::child(const std::string& n) const {
  for (const auto& c : children)
    if (c->name == n) return c.get();
  return nullptr;
}

std::vector<const XmlElement*> XmlElement::childrenNamed(const std::string& n) const {
  std::vector<const XmlElement*> out;
  for (const auto& c : children)
    if (c->name == n) out.push_back(c.get());
  return out;
}

std::string XmlElement::attribute(const std::string& n) const {
  for (const auto& a : attributes)
    if (a.first == n) return a.second;
  return {};
}

std::string XmlElement::trimmedText() const { return trim(text); }

namespace {

std::string plainReason(tinyxml2::XMLError e) {
  switch (e) {
    case tinyxml2::XML_ERROR_EMPTY_DOCUMENT:
      return "expected the root element";
    case tinyxml2::XML_ERROR_MISMATCHED_ELEMENT:
      return "element not closed, or closed by the wrong end tag";
    case tinyxml2::XML_ERROR_PARSING_ELEMENT:
      return "element not closed or malformed";
    case tinyxml2::XML_ERROR_PARSING_ATTRIBUTE:
      return "malformed attribute (values must be quoted)";
    case tinyxml2::XML_ERROR_PARSING_COMMENT:
      return "unterminated comment";
    case tinyxml2::XML_ERROR_PARSING_CDATA:
      return "unterminated CDATA section";
    case tinyxml2::XML_ELEMENT_DEPTH_EXCEEDED:
      return "elements nested too deep";
    default:
      return "not well-formed";
  }
}

/// tinyxml2 leaves an unknown entity as literal text; refuse it instead (no DTD, so no
/// entity other than the five predefined ones and character references can be meant).
void rejectUnknownEntities(const std::string& text, const std::string& source) {
  std::size_t i = 0;
  while ((i = text.find_first_of("&<", i)) != std::string::npos) {
    if (text.compare(i, 4, "<!--") == 0 || text.compare(i, 9, "<![CDATA[") == 0) {
      const std::size_t e = text.find(text[i + 2] == '-' ? "-->" : "]]>", i);
      if (e == std::string::npos) return;  // the parser reports it
      i = e;
      continue;
    }
    if (text[i++] == '<') continue;
    const std::size_t semi = text.find(';', i);
    const std::string name = text.substr(i, semi == std::string::npos ? 12 : std::min<std::size_t>(semi - i, 12));
    const bool known = name == "lt" || name == "gt" || name == "amp" || name == "quot" || name == "apos" ||
                       (name.size() > 1 && name[0] == '#');
    if (!known || semi == std::string::npos || semi - i > 11) {
      const auto line = 1 + std::count(text.begin(), text.begin() + long(i), '\n');
      throw InputError(source + ":" + std::to_string(line) + ": malformed XML: unknown entity &" + name +
                       "; or unescaped '&'");
    }
  }
}

/// Copies tinyxml2's tree; depth is bounded by the limits checked before parsing.
std::unique_ptr<XmlElement> convert(const tinyxml2::XMLElement& in) {
  auto el = std::make_unique<XmlElement>();
  el->name = in.Name();
  el->line = in.GetLineNum();
  for (const auto* a = in.FirstAttribute(); a; a = a->Next()) el->attributes.emplace_back(a->Name(), a->Value());
  for (const auto* n = in.FirstChild(); n; n = n->NextSibling()) {
    if (const auto* e = n->ToElement())
      el->children.push_back(convert(*e));
    else if (const auto* t = n->ToText())
      el->text += t->Value();
  }
  return el;
}

}  // namespace

std::unique_ptr<XmlElement> parseXml(const std::string& text, const std::string& source) {
  if (const std::string why = xmlLimitViolation(text); !why.empty()) throw InputError(source + ": " + why);
  rejectUnknownEntities(text, source);
  tinyxml2::XMLDocument doc(true, tinyxml2::PRESERVE_WHITESPACE);
  doc.Parse(text.c_str(), text.size());
  if (doc.Error())
    throw InputError(source + ":" + std::to_string(std::max(1, doc.ErrorLineNum())) +
                     ": malformed XML: " + plainReason(doc.ErrorID()) + " (" + doc.ErrorStr() + ")");
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (!root) throw InputError(source + ":1: malformed XML: expected the root element");
  if (const auto* extra = root->NextSiblingElement())
    throw InputError(source + ":" + std::to_string(extra->GetLineNum()) +
                     ": malformed XML: unexpected content after the root element </" + root->Name() + ">");
  return convert(*root);
}

std::unique_ptr<XmlElement> readXmlFile(const std::string& path) { return parseXml(readWholeFile(path), path); }

}  // namespace rea::io
