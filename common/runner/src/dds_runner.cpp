#include "vantage/runner/dds_runner.hpp"

#include <csignal>
#include <thread>

#include "vantage/app/command_line.hpp"
#include "vantage/app/logging.hpp"
#include "vantage/core/identities.hpp"
#include "vantage/core/scenario.hpp"
#include "vantage/dds/bus.hpp"
#include "vantage/dds/fastdds_log.hpp"

namespace vantage::runner {

void add_process_flags(CLI::App& app, ProcessFlags& flags) {
  app.add_option("--scenario", flags.scenario, "Scenario file (YAML or JSON)")->required();
  app.add_option("--domain", flags.domain,
                 "DDS domain id (0.." + std::to_string(kMaxDomainId) + "); all processes of a run share it")
      ->capture_default_str()
      ->check(CLI::Range(0, kMaxDomainId));
  app.add_option("--dds-profile", flags.profile,
                 "Fast DDS XML profile file (default: built-in localhost-only profile; "
                 "deploy/profiles/udp-multihost.xml for real hosts). Also VANTAGE_DDS_PROFILE.");
  app.add_option("--mode", flags.mode, "Override planner.mode: centralised | decentralised");
  app.add_option("--method", flags.method, "Override planner.method: eets | eets+sqp");
  app.add_flag("--realtime", flags.realtime,
               "Pace steps by the wall clock (step_duration each) instead of lockstep; late "
               "observations are fused at the next step. Every process of a run must agree.");
  app::add_log_level_option(app, flags.log_level);
  app.add_option("--secure", flags.secure,
                 "DDS Security: directory made by deploy/security/make-certs.sh holding this process's "
                 "identity (world, planner or agent.<robot id>): authenticated, encrypted, access-controlled. "
                 "Every process of a run must agree.");
}

Scenario load_for_process(const ProcessFlags& flags) {
  Scenario s = load_scenario(flags.scenario);
  if (!flags.mode.empty() && !parse_mode(flags.mode, s.planner.mode))
    throw std::invalid_argument("--mode: expected centralised or decentralised, got '" + flags.mode + "'");
  if (!flags.method.empty() && !parse_method(flags.method, s.planner.method))
    throw std::invalid_argument("--method: expected eets or eets+sqp, got '" + flags.method + "'");
  return s;
}

std::atomic<bool>& stop_requested() {
  static std::atomic<bool> flag{false};
  return flag;
}

namespace {
extern "C" void on_signal(int) { stop_requested().store(true); }
}  // namespace

void install_signal_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

namespace {

std::string security_identity(Role role, const std::string& robot) {
  switch (role) {
    case Role::agent: return agent_identity(robot);
    case Role::planner: return kPlannerIdentity;
    case Role::world: return kWorldIdentity;
  }
  return {};
}

}  // namespace

RunOptions run_options(Role role, std::string participant_name, const ProcessFlags& flags,
                       const Scenario& scenario, const std::string& robot) {
  RunOptions run;
  run.role = role;
  run.participant_name = std::move(participant_name);
  run.domain = flags.domain;
  run.profile = flags.profile;
  for (const auto& r : scenario.robots) run.known_robot_ids.push_back(r.id);
  for (const auto& t : scenario.targets) run.known_target_ids.push_back(t.id);
  run.mode = scenario.planner.mode;
  run.robot_id = robot;
  run.security_dir = flags.secure;
  run.security_identity = security_identity(role, robot);
  run.logger = app::logger();
  run.log_level = flags.log_level;
  return run;
}

namespace {

class BusOutbox final : public Outbox {
 public:
  explicit BusOutbox(dds::Bus& bus) : bus_(bus) {}
  void send(const Message& message) override {
    std::visit([this](const auto& m) { bus_.publish(m); }, message);
  }

 private:
  dds::Bus& bus_;
};

// What each process reads and writes: exactly what the permissions of its identity grant
// (deploy/security/make-certs.sh), so a secured Bus asks for nothing it would be refused.
std::vector<dds::Topic> subscriptions(Role role, PlanningMode mode) {
  using dds::Topic;
  switch (role) {
    case Role::agent:  // centralised: its plans; decentralised: every robot's bearings, to fuse
      if (mode == PlanningMode::centralised) return {Topic::clock, Topic::truth, Topic::plan};
      return {Topic::clock, Topic::truth, Topic::observations};
    case Role::planner: return {Topic::clock, Topic::observations};
    case Role::world:
      return {Topic::robot_description, Topic::observations, Topic::plan, Topic::targets, Topic::done};
  }
  return {};
}

std::vector<dds::Topic> publications(Role role, PlanningMode mode) {
  using dds::Topic;
  switch (role) {
    case Role::agent:  // decentralised: also its own plans and fused targets
      if (mode == PlanningMode::centralised) return {Topic::robot_description, Topic::observations, Topic::done};
      return {Topic::robot_description, Topic::observations, Topic::plan, Topic::targets, Topic::done};
    case Role::planner: return {Topic::plan, Topic::targets};
    case Role::world: return {Topic::clock, Topic::truth};
  }
  return {};
}

/// The participant names whose loss the nodes act on (PeerLost), with the identity each
/// must be authenticated as.
std::vector<std::pair<std::string, std::string>> authenticated_names(const std::vector<std::string>& robots) {
  std::vector<std::pair<std::string, std::string>> names{{kWorldParticipantName, kWorldIdentity},
                                                         {kPlannerParticipantName, kPlannerIdentity}};
  for (const auto& robot : robots) names.emplace_back(agent_participant_name(robot), agent_identity(robot));
  return names;
}

}  // namespace

int run_over_dds(Node& node, const RunOptions& options) {
  const Logger& log = options.logger;
  try {
    // Before the Bus and outliving it: Fast DDS logs while entities are created and deleted.
    const dds::FastDdsLogRoute fastdds_log(app::log_sink(), options.log_level);
    dds::BusOptions bo;
    bo.domain = options.domain;
    bo.profile_file = options.profile;
    bo.participant_name = options.participant_name;
    bo.subscriptions = subscriptions(options.role, options.mode);
    bo.publications = publications(options.role, options.mode);
    bo.known_robot_ids = options.known_robot_ids;
    bo.known_target_ids = options.known_target_ids;
    bo.own_robot_id = options.robot_id;
    bo.topic_layout = dds::process_topic_layout(!options.security_dir.empty());
    if (!options.security_dir.empty()) {
      bo.security = dds::security_files_in(options.security_dir, options.security_identity);
      bo.authenticated_names = authenticated_names(options.known_robot_ids);
      if (const std::string problem = bo.security.validate(); !problem.empty()) {
        log.error(problem);  // bad input, like a missing scenario file
        return app::exit_code::bad_input;
      }
    }
    bo.logger = log;
    dds::Bus bus(bo);
    BusOutbox out(bus);
    node.start(out);
    Event event;
    while (!node.finished()) {
      if (stop_requested().load()) {
        log.warn("interrupted");
        return app::exit_code::interrupted;
      }
      if (bus.wait(event, std::chrono::milliseconds(20))) {
        node.handle(event, out);
        while (!node.finished() && bus.wait(event, std::chrono::milliseconds(0))) node.handle(event, out);
      }
      node.tick(Node::Clock::now(), out);
      if (const Status status = node.status(); !status.ok()) {
        log.error(status.message());
        return app::exit_code::failed;
      }
    }
    std::this_thread::sleep_for(options.linger);
    RejectCounts rejected = bus.rejects().all();
    rejected += node.rejected();
    if (rejected.total() != 0)
      log.warn(std::to_string(rejected.total()) + " samples rejected during the run: " + rejected.summary());
    if (node.plan_failures() != 0) log.warn(std::to_string(node.plan_failures()) + " plans failed during the run");
    return app::exit_code::ok;
  } catch (const std::exception& e) {
    log.error(e.what());
    return app::exit_code::failed;
  }
}

}  // namespace vantage::runner
