#pragma once
// XML text escaping, shared by the SVG plots (common/plot) and the static-discovery XML the
// DDS layer writes (common/dds): the one place both may include (docs/architecture.md).

#include <string>

namespace vantage {

/// Text with & < > " ' escaped for XML.
[[nodiscard]] std::string xml_escape(const std::string& text);

}  // namespace vantage
