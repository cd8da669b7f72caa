#pragma once
// Just enough XML for checking DDS Security documents before Cyclone reads them: whether a
// document is well formed (so a broken file gets a line number instead of a refused
// participant), and the text of the first element of a name.
#include <optional>
#include <string>
#include <string_view>

namespace quadmpc::dds::security {

// Empty when `xml` is well formed (one root element, tags nested and closed, comments and
// declarations closed); otherwise what is wrong and on which line.
std::string xmlProblem(std::string_view xml);

// The text between <name> and </name> of the first such element, trimmed; nothing if absent.
std::optional<std::string> xmlElementText(std::string_view xml, std::string_view name);

}  // namespace quadmpc::dds::security
