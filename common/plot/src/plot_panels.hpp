#pragma once
// Two additions to the run plot (vantage/plot/plot.hpp) so that a reader can read the final
// uncertainty: on the map a final 95 % ellipse is a couple of pixels, hidden under its
// estimate dot. Rendered by render_svg_plot; separate so they can be tested and reused.

#include <string>
#include <vector>

#include "vantage/io/record.hpp"
#include "vantage/plot/plot.hpp"
#include "vantage/plot/svg_chart.hpp"

namespace vantage::detail {

/// Height [px] of the lambda_min panel below the map.
inline constexpr double kLambdaPanelHeight = 320.0;

/// Height [px] of the column of `targets` insets drawn by render_uncertainty_insets.
[[nodiscard]] double uncertainty_insets_height(std::size_t targets);

/// One inset per target, stacked from (x, y) down in a column `width` px wide: the final
/// estimate, its 95 % ellipse and the true target, magnified so the ellipse fills the inset,
/// with a scale bar in metres, the magnification against the map (`map_px_per_m`) and the
/// semi-axes and error written out. <g class="uncertainty-insets"> with one
/// <ellipse class="inset-ellipse" data-target=...> per target with a positive definite I.
[[nodiscard]] std::string render_uncertainty_insets(const std::vector<RecordTarget>& targets,
                                                    double x, double y, double width,
                                                    double map_px_per_m);

/// lambda_min(I_j(k)) of every target against the step k (log scale), in `area`.
[[nodiscard]] std::string render_lambda_panel(const PlotTrace& trace, const svg::Rect& area);

}  // namespace vantage::detail
