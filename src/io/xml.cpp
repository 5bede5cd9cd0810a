#include "rea/io/xml.hpp"

#include "text_util.hpp"

#include <cctype>
#include <cstdint>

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

class Parser {
 public:
  Parser(const std::string& text, const std::string& source) : s_(text), src_(source) {}

  std::unique_ptr<XmlElement> document() {
    skipMisc();
    if (!startsWith("<") || startsWith("</"))
      fail("expected the root element");
    auto root = element(0);
    skipMisc();
    if (pos_ < s_.size()) fail("unexpected content after the root element </" + root->name + ">");
    return root;
  }

 private:
  const std::string& s_;
  const std::string& src_;
  std::size_t pos_ = 0;
  int line_ = 1;

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(src_ + ":" + std::to_string(line_) + ": malformed XML: " + what);
  }
  bool startsWith(const char* p) const { return s_.compare(pos_, std::char_traits<char>::length(p), p) == 0; }
  void advance(std::size_t n) {
    for (std::size_t i = 0; i < n && pos_ < s_.size(); ++i, ++pos_)
      if (s_[pos_] == '\n') ++line_;
  }
  void skipSpace() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) advance(1);
  }
  void skipUntil(const char* end, const char* what) {
    const std::size_t e = s_.find(end, pos_);
    if (e == std::string::npos) fail(std::string("unterminated ") + what);
    advance(e - pos_ + std::char_traits<char>::length(end));
  }
  // Prolog, comments, processing instructions, DOCTYPE, white space.
  void skipMisc() {
    while (true) {
      skipSpace();
      if (startsWith("<?")) skipUntil("?>", "processing instruction");
      else if (startsWith("<!--")) skipUntil("-->", "comment");
      else if (startsWith("<!DOCTYPE")) skipUntil(">", "DOCTYPE");
      else break;
    }
  }
  static bool nameChar(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' ||
           c == ':' || (static_cast<unsigned char>(c) >= 0x80);
  }
  std::string name() {
    const std::size_t b = pos_;
    while (pos_ < s_.size() && nameChar(s_[pos_])) ++pos_;
    if (pos_ == b) fail("expected a name");
    return s_.substr(b, pos_ - b);
  }
  std::string decode(const std::string& raw) {
    std::string out;
    for (std::size_t i = 0; i < raw.size(); ++i) {
      if (raw[i] != '&') {
        out.push_back(raw[i]);
        continue;
      }
      const std::size_t semi = raw.find(';', i);
      if (semi == std::string::npos) fail("'&' without ';' (unescaped ampersand?)");
      const std::string ent = raw.substr(i + 1, semi - i - 1);
      if (ent == "lt") out += '<';
      else if (ent == "gt") out += '>';
      else if (ent == "amp") out += '&';
      else if (ent == "quot") out += '"';
      else if (ent == "apos") out += '\'';
      else if (ent.size() > 1 && ent[0] == '#') {
        unsigned long cp = 0;
        try {
          cp = ent[1] == 'x' ? std::stoul(ent.substr(2), nullptr, 16) : std::stoul(ent.substr(1));
        } catch (const std::exception&) {
          fail("bad character reference &" + ent + ";");
        }
        if (cp < 0x80) out.push_back(static_cast<char>(cp));
        else if (cp < 0x800) {
          out.push_back(static_cast<char>(0xC0 | (cp >> 6)));
          out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
        } else if (cp < 0x10000) {
          out.push_back(static_cast<char>(0xE0 | (cp >> 12)));
          out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
          out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
        } else if (cp < 0x110000) {
          out.push_back(static_cast<char>(0xF0 | (cp >> 18)));
          out.push_back(static_cast<char>(0x80 | ((cp >> 12) & 0x3F)));
          out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
          out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
        } else {
          fail("character reference &" + ent + "; out of range");
        }
      } else {
        fail("unknown entity &" + ent + ";");
      }
      i = semi;
    }
    return out;
  }
  std::unique_ptr<XmlElement> element(int depth) {
    if (depth > 256) fail("elements nested more than 256 deep");
    auto el = std::make_unique<XmlElement>();
    el->line = line_;
    advance(1);  // '<'
    el->name = name();
    while (true) {
      skipSpace();
      if (pos_ >= s_.size()) fail("unterminated start tag <" + el->name);
      if (startsWith("/>")) {
        advance(2);
        return el;
      }
      if (s_[pos_] == '>') {
        advance(1);
        break;
      }
      const std::string an = name();
      skipSpace();
      if (pos_ >= s_.size() || s_[pos_] != '=') fail("attribute " + an + " has no '='");
      advance(1);
      skipSpace();
      if (pos_ >= s_.size() || (s_[pos_] != '"' && s_[pos_] != '\''))
        fail("attribute " + an + " value must be quoted");
      const char q = s_[pos_];
      advance(1);
      const std::size_t e = s_.find(q, pos_);
      if (e == std::string::npos) fail("unterminated value of attribute " + an);
      const std::string raw = s_.substr(pos_, e - pos_);
      advance(e - pos_ + 1);
      el->attributes.emplace_back(an, decode(raw));
    }
    // Content.
    while (true) {
      if (pos_ >= s_.size()) fail("element <" + el->name + "> (line " + std::to_string(el->line) +
                                  ") is not closed before the end of the input");
      if (startsWith("<!--")) {
        skipUntil("-->", "comment");
      } else if (startsWith("<![CDATA[")) {
        advance(9);
        const std::size_t e = s_.find("]]>", pos_);
        if (e == std::string::npos) fail("unterminated CDATA section");
        el->text += s_.substr(pos_, e - pos_);
        advance(e - pos_ + 3);
      } else if (startsWith("<?")) {
        skipUntil("?>", "processing instruction");
      } else if (startsWith("</")) {
        advance(2);
        const std::string closing = name();
        if (closing != el->name)
          fail("</" + closing + "> closes <" + el->name + "> opened on line " +
               std::to_string(el->line));
        skipSpace();
        if (pos_ >= s_.size() || s_[pos_] != '>') fail("expected '>' after </" + closing);
        advance(1);
        return el;
      } else if (s_[pos_] == '<') {
        el->children.push_back(element(depth + 1));
      } else {
        const std::size_t e = s_.find('<', pos_);
        const std::size_t end = e == std::string::npos ? s_.size() : e;
        const std::string raw = s_.substr(pos_, end - pos_);
        advance(end - pos_);
        el->text += decode(raw);
      }
    }
  }
};

}  // namespace

std::unique_ptr<XmlElement> parseXml(const std::string& text, const std::string& source) {
  return Parser(text, source).document();
}

std::unique_ptr<XmlElement> readXmlFile(const std::string& path) {
  return parseXml(readWholeFile(path), path);
}

}  // namespace rea::io
