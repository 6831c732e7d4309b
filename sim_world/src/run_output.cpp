#include "vantage/world/run_output.hpp"

#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "vantage/core/plot.hpp"

namespace vantage::world {

RunOutputs run_outputs_in(const std::string& dir) {
  const std::filesystem::path base(dir);
  return {(base / "run.jsonl").string(), (base / "plot.svg").string()};
}

RunWriter::RunWriter(const Scenario& scenario, const std::string& dir)
    : scenario_(scenario), paths_(run_outputs_in(dir)) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create output directory " + dir + ": " + ec.message());
  record_.open(paths_.record, std::ios::trunc);
  if (!record_) throw std::runtime_error("cannot write " + paths_.record);
}

void RunWriter::append(const RecordLine& line) {
  record_ << to_json_line(line) << '\n' << std::flush;
  if (!record_) throw std::runtime_error("cannot write " + paths_.record);
  lines_.push_back(line);
}

const RunOutputs& RunWriter::finish() {
  record_.close();
  if (!record_) throw std::runtime_error("cannot write " + paths_.record);
  write_svg_plot(scenario_, lines_, paths_.plot);
  return paths_;
}

RunOutputs write_outputs(const Scenario& scenario, const std::vector<RecordLine>& record, const std::string& dir) {
  RunWriter writer(scenario, dir);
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
  if (line.plan) os << "  plan J " << fixed(line.plan->objective, 3) << " in " << fixed(line.plan->seconds * 1e3, 3) << " ms";
  if (line.robots.size() != scenario.robots.size())
    os << "  (" << line.robots.size() << "/" << scenario.robots.size() << " robots live)";
  return os.str();
}

}  // namespace vantage::world
