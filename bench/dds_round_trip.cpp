// The round trip of a bare Fast DDS ping-pong (dds_round_trip.hpp): what vantage_bench_dds
// divides its latencies by.

#include "dds_round_trip.hpp"

#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vantagePubSubTypes.h>

#include <csignal>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include "vantage/dds/qos.hpp"

namespace vantage::bench {
namespace {

namespace fdds = eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

constexpr const char* kPingTopic = "vantage_bench/ping";
constexpr const char* kPongTopic = "vantage_bench/pong";

/// One side of the ping-pong: a participant with the Vantage participant QoS, writing one
/// topic and reading the other, both with the clock topic's type and QoS (a small reliable
/// sample, as every Vantage topic is).
class Side {
 public:
  Side(int domain, const std::string& name, const char* write_topic, const char* read_topic) {
    dds::BusOptions options;
    options.domain = domain;
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    participant_ = factory->create_participant(domain, dds::participant_qos(options, name));
    if (participant_ == nullptr) throw std::runtime_error("cannot create the participant " + name);
    type_ = dds::make_type_support(dds::Topic::clock);
    if (type_.register_type(participant_) != ReturnCode::RETCODE_OK)
      throw std::runtime_error("cannot register the clock type");
    publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    if (publisher_ == nullptr || subscriber_ == nullptr)
      throw std::runtime_error("cannot create the publisher and subscriber of " + name);
    fdds::Topic* out =
        participant_->create_topic(write_topic, type_.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    fdds::Topic* in =
        participant_->create_topic(read_topic, type_.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    if (out == nullptr || in == nullptr) throw std::runtime_error("cannot create the topics");
    writer_ = publisher_->create_datawriter(out, dds::writer_qos(*publisher_, dds::Topic::clock));
    reader_ = subscriber_->create_datareader(in, dds::reader_qos(*subscriber_, dds::Topic::clock));
    if (writer_ == nullptr || reader_ == nullptr)
      throw std::runtime_error("cannot create the writer and reader of " + name);
  }
  ~Side() {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  Side(const Side&) = delete;
  Side& operator=(const Side&) = delete;

  /// Whether the other side's reader and writer have matched ours, within `timeout`.
  bool wait_matched(std::chrono::milliseconds timeout) {
    const auto end = Clock::now() + timeout;
    while (Clock::now() < end) {
      fdds::PublicationMatchedStatus written;
      fdds::SubscriptionMatchedStatus read;
      writer_->get_publication_matched_status(written);
      reader_->get_subscription_matched_status(read);
      if (written.current_count > 0 && read.current_count > 0) return true;
      std::this_thread::sleep_for(1ms);
    }
    return false;
  }

  void send(long k) {
    sample_.k(k);
    if (!writer_->write(&sample_)) throw std::runtime_error("write failed");
  }

  /// The k of the next sample taken, nullopt after `timeout` without one.
  std::optional<long> receive(std::chrono::milliseconds timeout) {
    const auto end = Clock::now() + timeout;
    for (;;) {
      vantage_msgs::Clock sample;
      fdds::SampleInfo info;
      while (reader_->take_next_sample(&sample, &info) == ReturnCode::RETCODE_OK)
        if (info.valid_data) return sample.k();
      const auto left = end - Clock::now();
      if (left <= Clock::duration::zero()) return std::nullopt;
      const auto left_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
      reader_->wait_for_unread_message(
          eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(left_ns / 1000000000),
                                         static_cast<std::uint32_t>(left_ns % 1000000000)));
    }
  }

 private:
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  fdds::TypeSupport type_;
  fdds::DataWriter* writer_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
  vantage_msgs::Clock sample_;
};

}  // namespace

int run_pong(int domain, std::chrono::milliseconds idle) {
  try {
    Side side(domain, "vantage_bench_pong", kPongTopic, kPingTopic);
    for (;;) {
      const auto k = side.receive(idle);
      if (!k) {
        std::cerr << "vantage_bench_dds pong: no ping for " << idle.count() << " ms\n";
        return 1;
      }
      if (*k < 0) return 0;
      side.send(*k);
    }
  } catch (const std::exception& e) {
    std::cerr << "vantage_bench_dds pong: " << e.what() << "\n";
    return 1;
  }
}

std::vector<double> measure_round_trips(const std::filesystem::path& self, const char* pong_flag,
                                        int domain, int count, int warmup) {
  const std::string exe = self.string();
  const std::string domain_arg = std::to_string(domain);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    execl(exe.c_str(), exe.c_str(), pong_flag, domain_arg.c_str(), static_cast<char*>(nullptr));
    std::perror("vantage_bench_dds: execl (pong)");
    _exit(127);
  }
  std::vector<double> round_trips;
  std::string failure;
  bool reaped = false;
  try {
    Side side(domain, "vantage_bench_ping", kPingTopic, kPongTopic);
    if (!side.wait_matched(15s)) throw std::runtime_error("the pong process did not match");
    for (long k = 0; k < warmup + count; ++k) {
      const auto sent = Clock::now();
      side.send(k);
      std::optional<long> got;
      while ((got = side.receive(5s)) && *got != k) {
      }
      if (!got) throw std::runtime_error("no pong " + std::to_string(k) + " within 5 s");
      if (k >= warmup)
        round_trips.push_back(
            std::chrono::duration<double, std::milli>(Clock::now() - sent).count());
    }
    side.send(-1);
    // Reliable: the final ping reaches the echo process before our participant goes.
    for (auto end = Clock::now() + 5s; Clock::now() < end;) {
      int status = 0;
      if (waitpid(pid, &status, WNOHANG) == pid) {
        reaped = true;
        if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
          throw std::runtime_error("the pong process exited with status " + std::to_string(status));
        return round_trips;
      }
      std::this_thread::sleep_for(1ms);
    }
    failure = "the pong process did not exit after the final ping";
  } catch (const std::exception& e) {
    failure = e.what();
  }
  if (!reaped) {
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
  }
  throw std::runtime_error("DDS round trip: " + failure);
}

}  // namespace vantage::bench
