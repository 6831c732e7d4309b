#pragma once
// A record's MCAP file (docs/view.md): the view's messages of each line, one chunk per line,
// log time k x step_duration. Written beside run.jsonl by the world and `vantage sim`, and
// by `vantage export` from a record.

#include <string>

#include "vantage/io/record.hpp"
#include "vantage/model/types.hpp"
#include "vantage/view/mcap_writer.hpp"
#include "vantage/view/view_messages.hpp"

namespace vantage::view {

class McapRecordWriter {
 public:
  /// Truncates `path` and writes the schemas and channels; throws OutputError.
  McapRecordWriter(const Scenario& scenario, const std::string& path);
  /// One chunk per line, flushed: a failed write throws OutputError naming the file and
  /// the line ("at line k=25").
  void append(const RecordLine& line);
  /// A warning the run logged, for /vantage/events (ViewMessages::note).
  void note(LogLevel level, std::string_view text) { messages_.note(level, text); }
  /// Writes the summary and the footer.
  void finish();
  [[nodiscard]] const std::string& path() const { return file_.path(); }

 private:
  ViewMessages messages_;
  McapWriter file_;
  std::vector<std::uint16_t> channel_ids_;
};

}  // namespace vantage::view
