#include "vantage/protocol/reject.hpp"

#include <algorithm>
#include <vector>

namespace vantage {

const char* to_string(RejectReason reason) {
  switch (reason) {
    case RejectReason::bad_id:
      return "bad id";
    case RejectReason::non_finite:
      return "non-finite value";
    case RejectReason::oversize:
      return "oversize sequence";
    case RejectReason::negative_step:
      return "negative step";
    case RejectReason::out_of_range:
      return "value out of range";
    case RejectReason::duplicate_id:
      return "duplicate id";
    case RejectReason::unknown_id:
      return "unknown id";
    case RejectReason::future_step:
      return "future step";
    case RejectReason::stale_step:
      return "stale step";
    case RejectReason::duplicate_sample:
      return "duplicate sample";
    case RejectReason::unexpected_sender:
      return "unexpected sender";
    case RejectReason::wrong_target_count:
      return "wrong number of targets";
    case RejectReason::bearing_at_prior:
      return "bearing at k=0";
    case RejectReason::observer_at_estimate:
      return "observer at the target estimate";
    case RejectReason::out_of_order_step:
      return "out-of-order step";
  }
  return "?";
}

std::string rejection_line(std::string_view what, const Rejection& rejection) {
  std::string line = "rejected ";
  line += what;
  line += ": ";
  line +=
      rejection.detail.empty() ? std::string_view(to_string(rejection.reason)) : rejection.detail;
  return line;
}

std::uint64_t RejectCounts::total() const {
  std::uint64_t sum = 0;
  for (std::uint64_t n : counts_) sum += n;
  return sum;
}

RejectCounts& RejectCounts::operator+=(const RejectCounts& other) {
  for (std::size_t i = 0; i < kRejectReasonCount; ++i) counts_[i] += other.counts_[i];
  return *this;
}

std::string RejectCounts::summary() const {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < kRejectReasonCount; ++i)
    if (counts_[i] != 0) order.push_back(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return counts_[a] > counts_[b]; });
  std::string out;
  for (std::size_t i : order) {
    if (!out.empty()) out += ", ";
    out += std::to_string(counts_[i]) + " " + to_string(static_cast<RejectReason>(i));
  }
  return out;
}

void RejectTally::reject(std::string_view what, const Rejection& rejection) {
  counts_.add(rejection.reason);
  logger_.warn(rejection_line(what, rejection));
}

}  // namespace vantage
