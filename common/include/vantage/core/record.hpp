#pragma once
// The run record (docs/record.md): one JSON object per step k = 0..T, JSON Lines.

#include <Eigen/Core>
#include <iosfwd>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vantage/core/types.hpp"

namespace vantage {

struct RecordRobot {
  std::string id;
  Pose pose;                    ///< x_r(k)
  std::optional<double> omega;  ///< applied from k to k+1; nullopt at k = T (JSON null)
};

struct RecordObservation {
  std::string robot;
  std::string target;
  double bearing = 0.0;
  /// Step the bearing was taken at, when it is not the line's own step: in real-time runs a
  /// late bearing is fused (and recorded) at a later step. JSON key "k", written only then.
  std::optional<int> taken_at;
};

struct RecordTarget {
  std::string id;
  Eigen::Vector2d estimate = Eigen::Vector2d::Zero();
  double information[3] = {0.0, 0.0, 0.0};  ///< Ixx, Ixy, Iyy after fusing step k
  Eigen::Vector2d truth = Eigen::Vector2d::Zero();
};

struct RecordPlan {
  double objective = 0.0;
  std::vector<std::pair<std::string, std::vector<double>>> controls;  ///< robot order
  double seconds = 0.0;
};

struct RecordLine {
  int k = 0;
  std::vector<RecordRobot> robots;  ///< live robots only, scenario order
  std::vector<RecordObservation> observations;
  std::vector<RecordTarget> targets;
  std::optional<RecordPlan> plan;  ///< absent at k = T
};

/// Smallest eigenvalue of a recorded information matrix [Ixx, Ixy, Iyy].
[[nodiscard]] double min_eigenvalue(const RecordTarget& target);

/// One line of JSON (no trailing newline). Doubles are written with the shortest text that
/// reads back to the same double, so a record replays bit for bit.
[[nodiscard]] std::string to_json_line(const RecordLine& line);

/// Parses one line; throws std::runtime_error naming the key on malformed input.
[[nodiscard]] RecordLine parse_record_line(const std::string& text);

/// Reads a whole run.jsonl; errors name the file and the line number.
[[nodiscard]] std::vector<RecordLine> read_record(const std::string& path);

/// Writes lines to a stream, one per line.
void write_record(std::ostream& out, const std::vector<RecordLine>& lines);

}  // namespace vantage
