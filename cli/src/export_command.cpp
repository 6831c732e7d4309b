#include "vantage/cli/export_command.hpp"

#include <ostream>
#include <stdexcept>

#include "vantage/io/record.hpp"
#include "vantage/view/record_view.hpp"

namespace vantage::cli {

void export_mcap(const Scenario& scenario, const std::string& record_path,
                 const std::string& mcap_path, const CheckOptions& options, std::ostream& out) {
  std::vector<RecordLine> record;
  try {
    record = read_record(record_path);
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(std::string("export: ") + e.what());
  }
  const CheckReport report = check_record(scenario, record, options);
  if (!report.ok())
    throw std::invalid_argument("export: " + record_path +
                                " is not a record `vantage check` accepts (" +
                                std::to_string(report.problems.size()) +
                                " problem(s)), the first: " + report.problems.front());
  view::McapRecordWriter writer(scenario, mcap_path);
  for (const RecordLine& line : record) writer.append(line);
  writer.finish();
  out << "export: " << record.size() << " lines of " << record_path << " written to " << mcap_path
      << "\n";
}

}  // namespace vantage::cli
