#pragma once
// ROS 2 over plain DDS (docs/ros2.md). A ROS 2 node is a foreign DDS peer: ROS topic
// "/r1/odom" is DDS topic "rt/r1/odom" of type "nav_msgs::msg::dds_::Odometry_" (idl/ros2/),
// keyless, in the default partition, with ROS 2's default QoS (reliable, volatile, keep last
// 10). Ros2Participant is a participant of its own for these endpoints: dynamic endpoint
// discovery whatever the run uses (a ROS 2 node is in no static table), no run partition,
// no Vantage name (the Bus of every process ignores participants of no run), and the same
// profile as the process's Bus (the built-in one is localhost-only). Includes the Fast DDS
// headers: for the DDS layer only.

#include <builtin_interfaces.h>

#include <chrono>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <functional>
#include <memory>
#include <string>

#include "vantage/protocol/log.hpp"

namespace vantage::dds::ros2 {

/// The DDS topic of ROS 2 topic `name` in namespace `ns`: "rt" + ns + "/" + name
/// ("rt/r1/odom"; ns "" or "/": "rt/<name>").
[[nodiscard]] std::string topic_name(const std::string& ns, const std::string& name);

/// A ROS 2 stamp from a wall-clock time and back (ROS 2 stamps are the system clock).
[[nodiscard]] builtin_interfaces::msg::dds_::Time_ to_stamp(
    std::chrono::system_clock::time_point t);
[[nodiscard]] std::chrono::system_clock::time_point from_stamp(
    const builtin_interfaces::msg::dds_::Time_& stamp);

struct ParticipantOptions {
  int domain = 0;
  std::string
      profile_file;  ///< as BusOptions::profile_file (empty: the built-in localhost-only profile)
  std::string name;  ///< announced participant name (no '@': of no Vantage run)
  Logger logger;
};

class Ros2Participant {
 public:
  /// Throws std::runtime_error naming what could not be created.
  explicit Ros2Participant(const ParticipantOptions& options);
  ~Ros2Participant();
  Ros2Participant(const Ros2Participant&) = delete;
  Ros2Participant& operator=(const Ros2Participant&) = delete;

  [[nodiscard]] eprosima::fastdds::dds::DomainParticipant& participant() { return *participant_; }
  [[nodiscard]] eprosima::fastdds::dds::Publisher& publisher() { return *publisher_; }
  [[nodiscard]] eprosima::fastdds::dds::Subscriber& subscriber() { return *subscriber_; }
  /// The topic of this name and type (created once; `type` registered once by its name).
  eprosima::fastdds::dds::Topic& topic(const std::string& name,
                                       eprosima::fastdds::dds::TypeSupport type);
  /// ROS 2's default QoS: reliable, volatile, keep last 10.
  [[nodiscard]] eprosima::fastdds::dds::DataWriterQos writer_qos() const;
  [[nodiscard]] eprosima::fastdds::dds::DataReaderQos reader_qos() const;
  [[nodiscard]] const Logger& logger() const { return logger_; }

 private:
  Logger logger_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
};

/// Type support of a generated ROS 2 type, without XTypes type information (as ROS 2's
/// rmw_fastrtps and Cyclone DDS expect none).
eprosima::fastdds::dds::TypeSupport untyped_support(eprosima::fastdds::dds::TopicDataType* type);

/// A writer of one ROS 2 topic. `PubSub` is the fastddsgen PubSubType of `Sample`.
template <class PubSub, class Sample>
class Writer {
 public:
  Writer(Ros2Participant& p, const std::string& topic_name) : p_(p) {
    auto& topic = p.topic(topic_name, untyped_support(new PubSub()));
    writer_ = p.publisher().create_datawriter(&topic, p.writer_qos());
    if (writer_ == nullptr)
      throw std::runtime_error("vantage::dds::ros2: cannot create the writer of " + topic_name);
  }
  ~Writer() { p_.publisher().delete_datawriter(writer_); }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  bool write(const Sample& sample) { return writer_->write(const_cast<Sample*>(&sample)); }
  /// Waits up to `timeout` for the readers to acknowledge what was written.
  void wait_acknowledged(std::chrono::milliseconds timeout) {
    writer_->wait_for_acknowledgments(
        eprosima::fastrtps::Duration_t(0, static_cast<std::uint32_t>(timeout.count() * 1000000)));
  }
  [[nodiscard]] std::size_t matched() const {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return static_cast<std::size_t>(status.current_count);
  }

 private:
  Ros2Participant& p_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

/// A reader of one ROS 2 topic: `on_sample` is called on a Fast DDS thread for every valid
/// sample, in order, with the sample's source timestamp.
template <class PubSub, class Sample>
class Reader final : public eprosima::fastdds::dds::DataReaderListener {
 public:
  using Callback = std::function<void(const Sample&)>;
  Reader(Ros2Participant& p, const std::string& topic_name, Callback on_sample)
      : p_(p), on_sample_(std::move(on_sample)) {
    auto& topic = p.topic(topic_name, untyped_support(new PubSub()));
    reader_ = p.subscriber().create_datareader(&topic, p.reader_qos(), this);
    if (reader_ == nullptr)
      throw std::runtime_error("vantage::dds::ros2: cannot create the reader of " + topic_name);
  }
  ~Reader() override {
    reader_->set_listener(nullptr);
    p_.subscriber().delete_datareader(reader_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    Sample sample;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode::RETCODE_OK)
      if (info.valid_data) on_sample_(sample);
  }
  [[nodiscard]] std::size_t matched() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return static_cast<std::size_t>(status.current_count);
  }

 private:
  using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;
  Ros2Participant& p_;
  Callback on_sample_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

}  // namespace vantage::dds::ros2
