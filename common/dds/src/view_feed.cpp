#include "vantage/dds/view_feed.hpp"

#include <vantage_view.h>
#include <vantage_viewPubSubTypes.h>

#include <algorithm>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <stdexcept>

#include "vantage/dds/qos.hpp"
#include "vantage/dds/ros2.hpp"
#include "vantage/protocol/run_id.hpp"

namespace vantage::dds {

namespace fdds = eprosima::fastdds::dds;

namespace {

// The feed's own participant (docs/protocol.md, "The view feed"), with a publisher and a
// subscriber in the run's partition.
struct FeedParticipant {
  fdds::DomainParticipant* participant = nullptr;
  fdds::Publisher* publisher = nullptr;
  fdds::Subscriber* subscriber = nullptr;
  fdds::Topic* scenario_topic = nullptr;
  fdds::Topic* lines_topic = nullptr;

  FeedParticipant(const ViewFeedOptions& o, const std::string& name) {
    BusOptions bus;
    bus.domain = o.domain;
    bus.profile_file = o.profile_file;
    participant = fdds::DomainParticipantFactory::get_instance()->create_participant(
        static_cast<fdds::DomainId_t>(o.domain), participant_qos(bus, name));
    if (participant == nullptr)
      throw std::runtime_error("view feed: cannot create its participant on DDS domain " +
                               std::to_string(o.domain));
    fdds::PublisherQos pq = fdds::PUBLISHER_QOS_DEFAULT;
    pq.partition().push_back(run_partition(o.run_id).c_str());
    fdds::SubscriberQos sq = fdds::SUBSCRIBER_QOS_DEFAULT;
    sq.partition().push_back(run_partition(o.run_id).c_str());
    publisher = participant->create_publisher(pq);
    subscriber = participant->create_subscriber(sq);
    scenario_topic = topic(kViewScenarioTopic, new vantage_msgs::ViewScenarioPubSubType());
    lines_topic = topic(kViewLinesTopic, new vantage_msgs::ViewLinePubSubType());
    if (publisher == nullptr || subscriber == nullptr || scenario_topic == nullptr ||
        lines_topic == nullptr) {
      release();
      throw std::runtime_error("view feed: cannot create its publisher, subscriber or topics");
    }
  }
  ~FeedParticipant() { release(); }
  void release() {
    if (participant == nullptr) return;
    participant->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
    participant = nullptr;
  }
  FeedParticipant(const FeedParticipant&) = delete;
  FeedParticipant& operator=(const FeedParticipant&) = delete;

  fdds::Topic* topic(const char* name, fdds::TopicDataType* type) {
    fdds::TypeSupport support = ros2::untyped_support(type);
    support.register_type(participant);
    return participant->create_topic(name, support.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  }
};

// Reliable, transient-local, keep last `depth`; samples allocated at their size (a line of
// 16 robots is kilobytes, the generated type's maximum a guess).
template <class Qos>
Qos feed_qos(Qos qos, std::size_t depth) {
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = static_cast<std::int32_t>(depth);
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  return qos;
}

std::string feed_name(const std::string& role, const std::string& run_id) {
  // No '@': a participant of no run, which the run's Buses ignore (docs/protocol.md, "Runs").
  return "vantage-view/" + role + "/" + run_id;
}

}  // namespace

struct ViewFeedWriter::Impl {
  FeedParticipant p;
  fdds::DataWriter* scenario = nullptr;
  fdds::DataWriter* lines = nullptr;
  std::string run_id;
  explicit Impl(const ViewFeedOptions& o) : p(o, feed_name("feed", o.run_id)), run_id(o.run_id) {
    scenario =
        p.publisher->create_datawriter(p.scenario_topic, feed_qos(fdds::DATAWRITER_QOS_DEFAULT, 1));
    lines = p.publisher->create_datawriter(p.lines_topic,
                                           feed_qos(fdds::DATAWRITER_QOS_DEFAULT, kViewLinesKept));
    if (scenario == nullptr || lines == nullptr)
      throw std::runtime_error("view feed: cannot create its writers");
  }
};

ViewFeedWriter::ViewFeedWriter(const ViewFeedOptions& options)
    : impl_(std::make_unique<Impl>(options)) {
  options.logger.debug("view feed: participant '" + feed_name("feed", options.run_id) +
                       "' publishes the scenario and the record lines on " + kViewLinesTopic);
}

ViewFeedWriter::~ViewFeedWriter() = default;

void ViewFeedWriter::publish_scenario(const std::string& scenario_yaml) {
  vantage_msgs::ViewScenario sample;
  sample.run_id(impl_->run_id);
  sample.scenario_yaml(scenario_yaml);
  if (!impl_->scenario->write(&sample))
    throw std::runtime_error("view feed: the scenario could not be written");
}

void ViewFeedWriter::publish_line(const ViewLineSample& line) {
  vantage_msgs::ViewLine sample;
  sample.run_id(line.run_id.empty() ? impl_->run_id : line.run_id);
  sample.k(line.k);
  sample.line_json(line.line_json);
  for (const ViewNoteSample& n : line.notes) {
    vantage_msgs::ViewNote note;
    note.level(static_cast<std::int32_t>(n.level));
    note.text(n.text);
    sample.notes().push_back(std::move(note));
  }
  if (!impl_->lines->write(&sample))
    throw std::runtime_error("view feed: line k=" + std::to_string(line.k) +
                             " could not be written");
}

std::size_t ViewFeedWriter::matched_readers() const {
  // A viewer counts once both of its readers matched (the scenario's and the lines').
  fdds::PublicationMatchedStatus scenario, lines;
  impl_->scenario->get_publication_matched_status(scenario);
  impl_->lines->get_publication_matched_status(lines);
  return static_cast<std::size_t>(std::min(scenario.current_count, lines.current_count));
}

void ViewFeedWriter::wait_acknowledged(std::chrono::milliseconds timeout) {
  const eprosima::fastrtps::Duration_t d(0, static_cast<std::uint32_t>(timeout.count() * 1000000));
  impl_->scenario->wait_for_acknowledgments(d);
  impl_->lines->wait_for_acknowledgments(d);
}

namespace {

// Validates each sample on the receiving thread before the viewer sees it (docs/view.md,
// "Joining a run"): the run id, the text sizes, the note levels.
class FeedListener final : public fdds::DataReaderListener {
 public:
  FeedListener(std::string run_id, ViewFeedCallbacks& callbacks)
      : run_id_(std::move(run_id)), callbacks_(callbacks) {}

  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    if (reader->get_topicdescription()->get_name() == kViewScenarioTopic) {
      vantage_msgs::ViewScenario s;
      while (reader->take_next_sample(&s, &info) == ReturnCode::RETCODE_OK) {
        if (!info.valid_data) continue;
        if (const std::string why = problem(s.run_id(), s.scenario_yaml().size()); !why.empty())
          callbacks_.on_reject({"scenario: " + why});
        else
          callbacks_.on_scenario(s.scenario_yaml());
      }
      return;
    }
    vantage_msgs::ViewLine s;
    while (reader->take_next_sample(&s, &info) == ReturnCode::RETCODE_OK) {
      if (!info.valid_data) continue;
      const std::string where = "line k=" + std::to_string(s.k()) + ": ";
      std::string why = problem(s.run_id(), s.line_json().size());
      if (why.empty() && s.k() < 0) why = "negative step";
      ViewLineSample line{s.run_id(), s.k(), s.line_json(), {}};
      for (const vantage_msgs::ViewNote& n : s.notes()) {
        if (!why.empty()) break;
        if (n.level() != static_cast<std::int32_t>(LogLevel::warn) &&
            n.level() != static_cast<std::int32_t>(LogLevel::error))
          why = "a note of level " + std::to_string(n.level()) + " (3 warning, 4 error)";
        else if (n.text().size() > kMaxViewTextLength)
          why = "a note longer than " + std::to_string(kMaxViewTextLength) + " bytes";
        else
          line.notes.push_back({static_cast<LogLevel>(n.level()), n.text()});
      }
      if (why.empty())
        callbacks_.on_line(std::move(line));
      else
        callbacks_.on_reject({where + why});
    }
  }

 private:
  using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;
  [[nodiscard]] std::string problem(const std::string& run_id, std::size_t text_size) const {
    // The partition already keeps other runs apart; a sample naming another run in this
    // one's partition is a stranger's.
    if (run_id != run_id_) return "of run '" + printable_id(run_id) + "', not '" + run_id_ + "'";
    if (text_size > kMaxViewTextLength)
      return "longer than " + std::to_string(kMaxViewTextLength) + " bytes";
    return {};
  }
  static std::string printable_id(const std::string& id) {
    std::string out;
    for (const char c : id.substr(0, 64)) out += (c >= 0x20 && c < 0x7f) ? c : '?';
    return out;
  }
  std::string run_id_;
  ViewFeedCallbacks& callbacks_;
};

}  // namespace

struct ViewFeedReader::Impl {
  ViewFeedCallbacks callbacks;
  FeedListener listener;
  FeedParticipant p;
  fdds::DataReader* scenario = nullptr;
  fdds::DataReader* lines = nullptr;
  Impl(const ViewFeedOptions& o, ViewFeedCallbacks c)
      : callbacks(std::move(c)),
        listener(o.run_id, callbacks),
        p(o, feed_name("viewer", o.run_id)) {
    scenario = p.subscriber->create_datareader(
        p.scenario_topic, feed_qos(fdds::DATAREADER_QOS_DEFAULT, 1), &listener);
    lines = p.subscriber->create_datareader(
        p.lines_topic, feed_qos(fdds::DATAREADER_QOS_DEFAULT, kViewLinesKept), &listener);
    if (scenario == nullptr || lines == nullptr)
      throw std::runtime_error("view feed: cannot create its readers");
  }
  ~Impl() {
    // No callback after the reader is gone.
    if (scenario != nullptr) scenario->set_listener(nullptr);
    if (lines != nullptr) lines->set_listener(nullptr);
  }
};

ViewFeedReader::ViewFeedReader(const ViewFeedOptions& options, ViewFeedCallbacks callbacks)
    : impl_(std::make_unique<Impl>(options, std::move(callbacks))) {}

ViewFeedReader::~ViewFeedReader() = default;

std::size_t ViewFeedReader::matched_writers() const {
  fdds::SubscriptionMatchedStatus status;
  impl_->lines->get_subscription_matched_status(status);
  return static_cast<std::size_t>(status.current_count);
}

}  // namespace vantage::dds
