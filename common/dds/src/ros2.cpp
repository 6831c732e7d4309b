#include "vantage/dds/ros2.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <stdexcept>

#include "vantage/dds/qos.hpp"

namespace vantage::dds::ros2 {

namespace fdds = eprosima::fastdds::dds;

std::string topic_name(const std::string& ns, const std::string& name) {
  if (ns.empty() || ns == "/") return "rt/" + name;
  return "rt" + ns + "/" + name;
}

builtin_interfaces::msg::dds_::Time_ to_stamp(std::chrono::system_clock::time_point t) {
  const auto ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
  builtin_interfaces::msg::dds_::Time_ stamp;
  stamp.sec_(static_cast<std::int32_t>(ns / 1000000000));
  stamp.nanosec_(static_cast<std::uint32_t>(ns % 1000000000));
  return stamp;
}

std::chrono::system_clock::time_point from_stamp(
    const builtin_interfaces::msg::dds_::Time_& stamp) {
  return std::chrono::system_clock::time_point(
      std::chrono::duration_cast<std::chrono::system_clock::duration>(
          std::chrono::seconds(stamp.sec_()) + std::chrono::nanoseconds(stamp.nanosec_())));
}

fdds::TypeSupport untyped_support(fdds::TopicDataType* type) {
  // As for the Vantage types (profiles.cpp): Cyclone DDS rejects Fast DDS 2.9's type information.
  type->auto_fill_type_information(false);
  type->auto_fill_type_object(false);
  return fdds::TypeSupport(type);
}

Ros2Participant::Ros2Participant(const ParticipantOptions& options) : logger_(options.logger) {
  BusOptions bus;
  bus.domain = options.domain;
  bus.profile_file = options.profile_file;
  // Dynamic endpoint discovery (the BusOptions default): a ROS 2 node announces its
  // endpoints over SEDP and is in no static table (docs/ros2.md, "Discovery").
  const fdds::DomainParticipantQos qos = participant_qos(bus, options.name);
  participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(
      static_cast<fdds::DomainId_t>(options.domain), qos);
  if (participant_ == nullptr)
    throw std::runtime_error(
        "vantage::dds::ros2: cannot create the ROS 2 participant on DDS domain " +
        std::to_string(options.domain));
  // The default partition: ROS 2 endpoints use no partition.
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr)
    throw std::runtime_error("vantage::dds::ros2: cannot create the ROS 2 publisher or subscriber");
  logger_.info("ROS 2 endpoints: participant '" + options.name + "' on DDS domain " +
               std::to_string(options.domain) +
               ", dynamic endpoint discovery, default partition, ROS 2 default QoS (reliable, "
               "volatile, keep last 10)");
}

Ros2Participant::~Ros2Participant() {
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic& Ros2Participant::topic(const std::string& name, fdds::TypeSupport type) {
  if (fdds::TopicDescription* existing = participant_->lookup_topicdescription(name))
    return *static_cast<fdds::Topic*>(existing);
  if (participant_->find_type(type.get_type_name()).empty()) type.register_type(participant_);
  fdds::Topic* topic =
      participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw std::runtime_error("vantage::dds::ros2: cannot create topic " + name);
  return *topic;
}

fdds::DataWriterQos Ros2Participant::writer_qos() const {
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 10;
  return qos;
}

fdds::DataReaderQos Ros2Participant::reader_qos() const {
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 10;
  return qos;
}

}  // namespace vantage::dds::ros2
