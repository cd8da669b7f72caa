#include "xml_scan.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <vector>

namespace quadmpc::dds::security {
namespace {

int lineAt(std::string_view xml, std::size_t pos) {
  return 1 +
         static_cast<int>(std::count(xml.begin(), xml.begin() + std::min(pos, xml.size()), '\n'));
}

bool isNameChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' ||
         c == ':';
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

}  // namespace

std::string xmlProblem(std::string_view xml) {
  std::vector<std::string_view> open;
  bool had_root = false;
  std::size_t i = 0;
  while (i < xml.size()) {
    if (xml[i] != '<') {
      if (open.empty() && !std::isspace(static_cast<unsigned char>(xml[i])))
        return fmt::format("text outside the root element on line {}", lineAt(xml, i));
      ++i;
      continue;
    }
    // Where the construct opened at i ends (just past `end`), or npos.
    const auto closeOf = [&](std::string_view end) -> std::size_t {
      const auto at = xml.find(end, i);
      return at == std::string_view::npos ? at : at + end.size();
    };
    if (xml.substr(i, 4) == "<!--") {
      const auto next = closeOf("-->");
      if (next == std::string_view::npos)
        return fmt::format("comment opened on line {} is never closed", lineAt(xml, i));
      i = next;
    } else if (xml.substr(i, 2) == "<?" || xml.substr(i, 2) == "<!") {
      const auto next = closeOf(xml[i + 1] == '?' ? "?>" : ">");
      if (next == std::string_view::npos)
        return fmt::format("declaration opened on line {} is never closed", lineAt(xml, i));
      i = next;
    } else {
      const auto end = xml.find('>', i);
      if (end == std::string_view::npos)
        return fmt::format("tag opened on line {} is never closed", lineAt(xml, i));
      const bool closing = i + 1 < xml.size() && xml[i + 1] == '/';
      std::size_t n = i + (closing ? 2 : 1);
      const std::size_t name_start = n;
      while (n < end && isNameChar(xml[n])) ++n;
      const std::string_view name = xml.substr(name_start, n - name_start);
      if (name.empty()) return fmt::format("a tag without a name on line {}", lineAt(xml, i));
      const bool self_closing = xml[end - 1] == '/';
      if (closing) {
        if (open.empty() || open.back() != name)
          return fmt::format(
              "</{}> on line {} closes {}", name, lineAt(xml, i),
              open.empty() ? std::string("nothing") : fmt::format("<{}>", open.back()));
        open.pop_back();
      } else if (!self_closing) {
        if (open.empty() && had_root)
          return fmt::format("a second root element <{}> on line {}", name, lineAt(xml, i));
        open.push_back(name);
        had_root = true;
      } else if (open.empty()) {
        had_root = true;
      }
      i = end + 1;
    }
  }
  if (!open.empty()) return fmt::format("<{}> is never closed", open.back());
  if (!had_root) return "no root element";
  return {};
}

std::optional<std::string> xmlElementText(std::string_view xml, std::string_view name) {
  const std::string open = fmt::format("<{}>", name), close = fmt::format("</{}>", name);
  const auto start = xml.find(open);
  if (start == std::string_view::npos) return std::nullopt;
  const auto end = xml.find(close, start + open.size());
  if (end == std::string_view::npos) return std::nullopt;
  return std::string(trim(xml.substr(start + open.size(), end - start - open.size())));
}

}  // namespace quadmpc::dds::security
