#include "vantage/view/record_view.hpp"

#include <map>

namespace vantage::view {

McapRecordWriter::McapRecordWriter(const Scenario& scenario, const std::string& path)
    : messages_(scenario), file_(path, "vantage") {
  std::map<std::string, std::uint16_t> schema_ids;  // the robots' pose channels share one
  for (const ViewChannel& c : messages_.channels()) {
    auto [it, added] = schema_ids.try_emplace(c.schema_name, 0);
    if (added) it->second = file_.add_schema({c.schema_name, "jsonschema", c.schema});
    channel_ids_.push_back(file_.add_channel({c.topic, it->second, "json"}));
  }
}

void McapRecordWriter::append(const RecordLine& line) {
  // Publish time = log time: the record holds no wall time, and so `vantage run` and
  // `vantage sim` write the same file (docs/view.md).
  for (const ViewMessage& m : messages_.of_line(line))
    file_.add_message(channel_ids_[m.channel], m.log_time, m.log_time, m.data);
  file_.flush_chunk("at line k=" + std::to_string(line.k));
}

void McapRecordWriter::finish() { file_.finish(); }

}  // namespace vantage::view
