#pragma once
// The run plot: trajectories, true targets, final estimates with 95 % ellipses and the
// no-go zones, like the paper's Fig. 1-2. SVG, written without any plotting library.

#include <string>
#include <vector>

#include "vantage/core/record.hpp"
#include "vantage/core/types.hpp"

namespace vantage {

/// Renders the record as a standalone SVG document.
[[nodiscard]] std::string render_svg_plot(const Scenario& scenario,
                                          const std::vector<RecordLine>& record);

/// Writes render_svg_plot() to `path`; throws OutputError (vantage/core/output_error.hpp)
/// naming the path and the reason on failure.
void write_svg_plot(const Scenario& scenario, const std::vector<RecordLine>& record,
                    const std::string& path);

}  // namespace vantage
