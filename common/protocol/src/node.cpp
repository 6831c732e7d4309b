#include "vantage/protocol/node.hpp"

#include <deque>
#include <utility>

namespace vantage {

namespace {

class QueueOutbox final : public Outbox {
 public:
  QueueOutbox(std::deque<std::pair<std::size_t, Message>>& queue, std::size_t sender)
      : queue_(queue), sender_(sender) {}
  void send(const Message& message) override { queue_.emplace_back(sender_, message); }

 private:
  std::deque<std::pair<std::size_t, Message>>& queue_;
  std::size_t sender_;
};

}  // namespace

bool admit(const Event& event, const KnownIds& known, RejectTally& tally) {
  const std::optional<Rejection> bad = validate_event(event, known);
  if (bad) tally.reject(sample_name(event), *bad);
  return !bad;
}

Status run_in_memory(const std::vector<Node*>& nodes, const std::vector<std::string>& names,
                     const Node& until) {
  std::deque<std::pair<std::size_t, Message>> queue;
  std::vector<QueueOutbox> outboxes;
  for (std::size_t i = 0; i < nodes.size(); ++i) outboxes.emplace_back(queue, i);
  for (std::size_t i = 0; i < nodes.size(); ++i) nodes[i]->start(outboxes[i]);
  while (!until.finished()) {
    for (std::size_t i = 0; i < nodes.size(); ++i)
      if (const Status s = nodes[i]->status(); !s.ok())
        return Status::failure(names.at(i) + ": " + s.message());
    if (queue.empty()) return Status::failure("in-memory run stalled: no message left to deliver");
    auto [sender, message] = std::move(queue.front());
    queue.pop_front();
    const Event event = to_event(message);
    for (std::size_t i = 0; i < nodes.size(); ++i)
      if (i != sender) nodes[i]->handle(event, outboxes[i]);
  }
  return {};
}

}  // namespace vantage
