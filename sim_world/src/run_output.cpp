#include "vantage/world/run_output.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "vantage/io/output_error.hpp"
#include "vantage/plot/plot.hpp"

namespace vantage::world {

RunOutputs run_outputs_in(const std::string& dir) {
  const std::filesystem::path base(dir);
  return {(base / "run.jsonl").string(), (base / "run.mcap").string(),
          (base / "plot.svg").string()};
}

RunWriter::RunWriter(const Scenario& scenario, const std::string& dir, bool mcap)
    : scenario_(scenario), paths_(run_outputs_in(dir)) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw OutputError(dir, "cannot create the output directory: " + ec.message());
  errno = 0;
  record_.open(paths_.record, std::ios::trunc);
  if (!record_) throw OutputError(paths_.record, OutputError::last_system_error("cannot open it"));
  if (mcap)
    mcap_ = std::make_unique<view::McapRecordWriter>(scenario, paths_.mcap);
  else
    paths_.mcap.clear();
}

void RunWriter::append(const RecordLine& line) {
  // One line and a flush per step: a failed write (a full disk) is seen at the step it
  // happens, and a run that dies leaves every line it completed.
  errno = 0;
  record_ << to_json_line(line) << '\n' << std::flush;
  if (!record_)
    throw OutputError(paths_.record, OutputError::last_system_error("the write failed") +
                                         " (at line k=" + std::to_string(line.k) + ")");
  if (mcap_) mcap_->append(line);
  plot_.add(line);
}

const RunOutputs& RunWriter::finish() {
  errno = 0;
  record_.close();
  if (!record_)
    throw OutputError(paths_.record, OutputError::last_system_error("closing it failed"));
  if (mcap_) mcap_->finish();
  write_svg_plot(scenario_, plot_, paths_.plot);
  return paths_;
}

RunOutputs write_outputs(const Scenario& scenario, const std::vector<RecordLine>& record,
                         const std::string& dir, bool mcap) {
  RunWriter writer(scenario, dir, mcap);
  for (const RecordLine& line : record) writer.append(line);
  return writer.finish();
}

std::string fixed(double value, int digits) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(digits) << value;
  return os.str();
}

std::string progress_line(const Scenario& scenario, const RecordLine& line) {
  std::ostringstream os;
  os << "k=" << std::setw(3) << line.k << "/" << scenario.steps;
  double j = std::numeric_limits<double>::infinity();
  for (const auto& t : line.targets) j = std::min(j, min_eigenvalue(t));
  os << "  min lambda_min " << std::setw(10) << fixed(j, 3);
  os << "  bearings " << line.observations.size();
  if (line.plan)
    os << "  plan J " << fixed(line.plan->objective, 3) << " in "
       << fixed(line.plan->seconds * 1e3, 3) << " ms";
  if (line.robots.size() != scenario.robots.size())
    os << "  (" << line.robots.size() << "/" << scenario.robots.size() << " robots live)";
  return os.str();
}

namespace {
constexpr std::string_view kRobotLostOpen = "robot '";
constexpr std::string_view kRobotLostAt = "' lost at step ";
}  // namespace

std::string robot_lost_message(const std::string& robot_id, int k) {
  return std::string(kRobotLostOpen) + robot_id + std::string(kRobotLostAt) + std::to_string(k);
}

std::optional<RobotLostAt> robot_lost_in_log_line(std::string_view line) {
  const std::size_t open = line.find(kRobotLostOpen);
  if (open == std::string_view::npos) return std::nullopt;
  const std::size_t id_begin = open + kRobotLostOpen.size();
  const std::size_t at = line.find(kRobotLostAt, id_begin);
  if (at == std::string_view::npos || at == id_begin) return std::nullopt;
  RobotLostAt lost{std::string(line.substr(id_begin, at - id_begin)), 0};
  const char* digits = line.data() + at + kRobotLostAt.size();
  const auto [end, error] = std::from_chars(digits, line.data() + line.size(), lost.step);
  if (error != std::errc() || end == digits || lost.step < 0) return std::nullopt;
  return lost;
}

}  // namespace vantage::world
