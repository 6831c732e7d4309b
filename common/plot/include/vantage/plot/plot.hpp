#pragma once
// The run plot: trajectories, true targets, final estimates with 95 % ellipses and the
// no-go zones, like the paper's Fig. 1-2. SVG, written without any plotting library.

#include <string>
#include <vector>

#include "vantage/io/record.hpp"
#include "vantage/model/types.hpp"

namespace vantage {

/// What the plot shows of a record, gathered line by line: every robot's poses, each
/// target's lambda_min per line and the last line's targets, a few numbers per robot and
/// target and step. The world writes a long run's record line by line without keeping its
/// lines (docs/protocol.md, "QoS": no process grows with the mission beyond this).
class PlotTrace {
 public:
  struct Trajectory {
    std::string id;
    std::vector<Pose> poses;  ///< the finite ones, in record order
  };
  struct LambdaSeries {
    std::string id;  ///< of the first line's targets, in their order
    std::vector<double> k, lambda_min;
  };
  void add(const RecordLine& line);
  [[nodiscard]] static PlotTrace of(const std::vector<RecordLine>& record);
  [[nodiscard]] bool empty() const { return lines_ == 0; }
  [[nodiscard]] int first_k() const { return first_k_; }
  [[nodiscard]] int last_k() const { return last_k_; }
  /// In the order the robots first appear in the record.
  [[nodiscard]] const std::vector<Trajectory>& trajectories() const { return trajectories_; }
  [[nodiscard]] const std::vector<LambdaSeries>& lambda_series() const { return lambda_; }
  [[nodiscard]] const std::vector<RecordTarget>& last_targets() const { return last_targets_; }

 private:
  std::size_t lines_ = 0;
  int first_k_ = 0, last_k_ = 0;
  std::vector<Trajectory> trajectories_;
  std::vector<LambdaSeries> lambda_;
  std::vector<RecordTarget> last_targets_;
};

/// Renders the record as a standalone SVG document.
[[nodiscard]] std::string render_svg_plot(const Scenario& scenario,
                                          const std::vector<RecordLine>& record);
/// The same, from what a PlotTrace gathered of the record.
[[nodiscard]] std::string render_trace_svg(const Scenario& scenario, const PlotTrace& trace);

/// Writes render_svg_plot() to `path`; throws OutputError (vantage/io/output_error.hpp)
/// naming the path and the reason on failure.
void write_svg_plot(const Scenario& scenario, const std::vector<RecordLine>& record,
                    const std::string& path);
void write_svg_plot(const Scenario& scenario, const PlotTrace& trace, const std::string& path);

}  // namespace vantage
