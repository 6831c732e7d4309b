#pragma once
// `vantage export --scenario F --record R --mcap OUT`: the MCAP file of an existing record
// (docs/view.md), the same file the run wrote beside it. Only of a record `vantage check`
// accepts: the view would otherwise show a run that did not happen.

#include <iosfwd>
#include <string>

#include "vantage/cli/check_command.hpp"
#include "vantage/model/types.hpp"

namespace vantage::cli {

/// Checks `record_path` against `scenario` and writes its MCAP file to `mcap_path`.
/// Throws std::invalid_argument (exit 2) naming the record and the first problem (its line)
/// when the record cannot be read or `vantage check` rejects it, OutputError (exit 5) when
/// the file cannot be written. Prints one line on `out` naming the file.
void export_mcap(const Scenario& scenario, const std::string& record_path,
                 const std::string& mcap_path, const CheckOptions& options, std::ostream& out);

}  // namespace vantage::cli
