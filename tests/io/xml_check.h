#pragma once
// Just enough XML for the SVG writers' tests: a well-formedness check (one root, tags
// nested and closed, attribute values quoted, only the predefined or numeric entities)
// that reads elements and their attributes back.

#include <cctype>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace tippick::testing {

struct Element {
  std::string name;
  std::map<std::string, std::string> attrs;
  int parent = -1;
  std::string text;  // character data directly inside
};

inline bool IsNameChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == ':' ||
         c == '.';
}

inline void CheckEntities(const std::string& s) {
  for (std::size_t i = s.find('&'); i != std::string::npos; i = s.find('&', i + 1)) {
    const std::size_t end = s.find(';', i);
    if (end == std::string::npos) throw std::runtime_error("bare &");
    const std::string e = s.substr(i + 1, end - i - 1);
    if (e != "amp" && e != "lt" && e != "gt" && e != "quot" && e != "apos" && e[0] != '#') {
      throw std::runtime_error("unknown entity &" + e + ";");
    }
  }
}

/// The document's elements in document order; throws std::runtime_error where it is not
/// well-formed.
inline std::vector<Element> ParseXml(const std::string& xml) {
  std::vector<Element> elements;
  std::vector<int> open;
  int roots = 0;
  std::size_t i = 0;
  auto fail = [&](const std::string& what) {
    throw std::runtime_error(what + " at offset " + std::to_string(i));
  };
  auto name_at = [&]() {
    const std::size_t start = i;
    while (i < xml.size() && IsNameChar(xml[i])) ++i;
    if (i == start) fail("expected a name");
    return xml.substr(start, i - start);
  };
  auto skip_space = [&]() {
    while (i < xml.size() && std::isspace(static_cast<unsigned char>(xml[i]))) ++i;
  };
  while (i < xml.size()) {
    const std::size_t lt = xml.find('<', i);
    const std::string chars = xml.substr(i, lt == std::string::npos ? std::string::npos : lt - i);
    CheckEntities(chars);
    if (open.empty() && chars.find_first_not_of(" \t\r\n") != std::string::npos) {
      fail("text outside the root");
    }
    if (!open.empty()) elements[open.back()].text += chars;
    if (lt == std::string::npos) break;
    i = lt;
    if (xml.compare(i, 5, "<?xml") == 0) {
      if (i != 0) fail("misplaced declaration");
      i = xml.find("?>", i);
      if (i == std::string::npos) fail("unterminated declaration");
      i += 2;
    } else if (xml.compare(i, 4, "<!--") == 0) {
      i = xml.find("-->", i);
      if (i == std::string::npos) fail("unterminated comment");
      i += 3;
    } else if (xml.compare(i, 2, "</") == 0) {
      i += 2;
      const std::string name = name_at();
      skip_space();
      if (i >= xml.size() || xml[i] != '>') fail("bad end tag");
      ++i;
      if (open.empty() || elements[open.back()].name != name) fail("mismatched </" + name + ">");
      open.pop_back();
    } else {
      ++i;
      Element e;
      e.name = name_at();
      e.parent = open.empty() ? -1 : open.back();
      if (open.empty() && ++roots > 1) fail("second root");
      for (;;) {
        skip_space();
        if (i >= xml.size()) fail("unterminated tag");
        if (xml[i] == '>' || xml.compare(i, 2, "/>") == 0) break;
        const std::string key = name_at();
        skip_space();
        if (i >= xml.size() || xml[i] != '=') fail("expected =");
        ++i;
        skip_space();
        if (i >= xml.size() || (xml[i] != '"' && xml[i] != '\'')) fail("unquoted value");
        const char quote = xml[i++];
        const std::size_t end = xml.find(quote, i);
        if (end == std::string::npos) fail("unterminated value");
        const std::string value = xml.substr(i, end - i);
        if (value.find('<') != std::string::npos) fail("< in a value");
        CheckEntities(value);
        if (!e.attrs.emplace(key, value).second) fail("duplicate attribute " + key);
        i = end + 1;
      }
      const bool empty = xml[i] == '/';
      i += empty ? 2 : 1;
      elements.push_back(e);
      if (!empty) open.push_back(static_cast<int>(elements.size()) - 1);
    }
  }
  if (!open.empty()) throw std::runtime_error("unclosed <" + elements[open.back()].name + ">");
  if (roots != 1) throw std::runtime_error("no root element");
  return elements;
}

}  // namespace tippick::testing
