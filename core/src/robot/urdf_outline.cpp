#include "urdf_outline.h"

#include <algorithm>
#include <cctype>

namespace vgrasp::internal {
namespace {

// The value of attribute `name` inside one start tag's text, or "".
std::string AttributeValue(const std::string& tag, const std::string& name) {
  for (size_t at = tag.find(name); at != std::string::npos; at = tag.find(name, at + 1)) {
    if (at > 0 && !std::isspace(static_cast<unsigned char>(tag[at - 1]))) continue;
    size_t p = at + name.size();
    while (p < tag.size() && std::isspace(static_cast<unsigned char>(tag[p]))) ++p;
    if (p >= tag.size() || tag[p] != '=') continue;
    ++p;
    while (p < tag.size() && std::isspace(static_cast<unsigned char>(tag[p]))) ++p;
    if (p >= tag.size() || (tag[p] != '"' && tag[p] != '\'')) continue;
    const size_t end = tag.find(tag[p], p + 1);
    if (end == std::string::npos) return "";
    return tag.substr(p + 1, end - p - 1);
  }
  return "";
}

}  // namespace

UrdfOutline OutlineUrdf(const std::string& xml) {
  UrdfOutline out;
  int depth = 0, line = 1;
  size_t i = 0;
  auto skip_to = [&](const std::string& end) {
    const size_t stop = xml.find(end, i);
    const size_t to = stop == std::string::npos ? xml.size() : stop + end.size();
    line += static_cast<int>(std::count(xml.begin() + static_cast<long>(i), xml.begin() + static_cast<long>(to), '\n'));
    i = to;
  };
  while (i < xml.size()) {
    if (xml[i] == '\n') ++line;
    if (xml[i] != '<') {
      ++i;
      continue;
    }
    if (xml.compare(i, 4, "<!--") == 0) { skip_to("-->"); continue; }
    if (xml.compare(i, 9, "<![CDATA[") == 0) { skip_to("]]>"); continue; }
    if (xml.compare(i, 2, "<?") == 0) { skip_to("?>"); continue; }
    if (xml.compare(i, 2, "<!") == 0) { skip_to(">"); continue; }
    // A tag: find its end outside quoted attribute values.
    const int tag_line = line;
    size_t j = i + 1;
    char quote = 0;
    for (; j < xml.size(); ++j) {
      const char c = xml[j];
      if (c == '\n') ++line;
      if (quote) {
        if (c == quote) quote = 0;
      } else if (c == '"' || c == '\'') {
        quote = c;
      } else if (c == '>') {
        break;
      }
    }
    const std::string tag = xml.substr(i + 1, j - i - 1);
    i = j + 1;
    if (!tag.empty() && tag[0] == '/') {
      depth = std::max(0, depth - 1);
      continue;
    }
    const bool self_closing = !tag.empty() && tag.back() == '/';
    ++depth;
    if (depth > out.max_depth) {
      out.max_depth = depth;
      out.deepest_line = tag_line;
    }
    if (depth == 2) {  // children of <robot>
      const size_t name_end = tag.find_first_of(" \t\r\n/");
      const std::string element = tag.substr(0, name_end);
      auto& lines = element == "link" ? out.link_lines : out.joint_lines;
      if (element == "link" || element == "joint") lines.emplace(AttributeValue(tag, "name"), tag_line);
    }
    if (self_closing) --depth;
  }
  return out;
}

ErrorContext LocateMessage(const std::string& message, const UrdfOutline& outline, const std::string& file) {
  ErrorContext where;
  where.file = file;
  // urdfdom quotes names as [name] or 'name'; the word before says which kind.
  for (size_t open = message.find_first_of("['"); open != std::string::npos;
       open = message.find_first_of("['", open + 1)) {
    const char close_char = message[open] == '[' ? ']' : '\'';
    const size_t close = message.find(close_char, open + 1);
    if (close == std::string::npos) break;
    const std::string name = message.substr(open + 1, close - open - 1);
    const std::string before = message.substr(0, open);
    const bool says_link = before.size() >= 5 && before.compare(before.size() - 5, 5, "link ") == 0;
    const auto joint = outline.joint_lines.find(name);
    const auto link = outline.link_lines.find(name);
    if (joint != outline.joint_lines.end() && !(says_link && link != outline.link_lines.end())) {
      where.key = "joint '" + name + "'";
      where.line = joint->second;
      return where;
    }
    if (link != outline.link_lines.end()) {
      where.key = "link '" + name + "'";
      where.line = link->second;
      return where;
    }
    open = close;
  }
  return where;
}

}  // namespace vgrasp::internal
