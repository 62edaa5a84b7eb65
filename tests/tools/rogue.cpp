// swirl_rogue: a hostile participant for tests. It publishes on swirl/command, for --duration seconds, commands
// with NaN, Inf and absurd velocities, commands for an unknown id, and commands for a real agent's id from
// another process. The world must refuse and log each kind, and carry on. With --forge-incarnation the commands
// for the victim carry its real incarnation, read from the announce topic as any participant can: then only the
// world's check of the sending participant tells them from the victim's own.
// With --secure it joins a secure domain with an identity and a partition of scripts/make-security; it also
// counts the world states it receives and the readers its writer matched, and prints both at the end.
// Exit: 0, 1 when its writes did not go out (plain mode), 3 when it may not even make its writer.

#include "wire/adapter.hpp"
#include "wire/node.hpp"

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <thread>

int main(int argc, char** argv) {
  CLI::App app{"swirl_rogue: publish hostile commands (for tests)"};
  int domain = 0, victim = 1, unknown = 999;
  double duration = 3.0, wait_match = 0.0;
  app.add_option("--domain,-d", domain)->check(CLI::Range(0, 232));
  app.add_option("--victim", victim, "a real agent id to impersonate and to send broken values for");
  app.add_option("--unknown", unknown, "an id no agent has");
  app.add_option("--duration", duration, "[s]")->check(CLI::PositiveNumber);
  app.add_option("--wait-match", wait_match, "first wait up to this long for a reader to match [s]")
      ->check(CLI::NonNegativeNumber);
  std::string secure, identity, partition;
  app.add_option("--secure", secure, "join a secure domain with the files of scripts/make-security");
  app.add_option("--identity", identity, "with --secure: the identity to use (e.g. agent_3)");
  app.add_option("--partition", partition, "the publisher's partition (e.g. agent_5)");
  int announce_as = 0;
  app.add_option("--announce-as", announce_as, "announce itself as this agent id (at --start), then send as above");
  std::vector<double> start{0.0, 0.0};
  app.add_option("--start", start, "with --announce-as: the announced start, X Y [m]")->expected(2);
  bool forge = false;
  app.add_flag("--forge-incarnation", forge, "read the victim's incarnation from swirl/announce and use it");
  CLI11_PARSE(app, argc, argv);

  namespace dds = swirl::wire::dds;
  swirl::wire::NodeOptions options;
  options.domain = domain;
  options.name = "swirl_rogue";
  options.security_dir = secure;
  options.identity = identity;
  options.publish_partition = partition;
  // Its participant, command writer and world-state reader, made again when a secure handshake never completes
  // (as the agent does, agent/main.cpp).
  swirl::wire::Wakeup wakeup;
  swirl::wire::SignallingListener listener(wakeup);
  std::unique_ptr<swirl::wire::Node> node;
  dds::DataWriter* w = nullptr;
  dds::DataReader* states = nullptr;
  dds::DataWriter* announcer = nullptr;  // with --announce-as
  const auto participate = [&] {
    w = nullptr;
    states = nullptr;
    announcer = nullptr;
    node.reset();
    node = std::make_unique<swirl::wire::Node>(options);
    dds::TypeSupport type(new swirl::msg::CommandSamplePubSubType());
    try {
      w = node->writer(node->topic(swirl::wire::kCommandTopic, type), node->commandWriterQos());
    } catch (const std::exception& e) {
      std::printf("swirl_rogue: refused: %s\n", e.what());
      std::fflush(stdout);
      std::_Exit(3);
    }
    // What it can see of the run: the world's state, which every participant of the domain could read.
    dds::TypeSupport state_type(new swirl::msg::WorldStatePubSubType());
    try {
      states = node->reader(node->topic(swirl::wire::kWorldStateTopic, state_type),
                            node->stateReaderQos(swirl::wire::Durability::Volatile, 1), &listener);
    } catch (const std::exception& e) {  // a secure identity without the right to read it
      std::printf("swirl_rogue: may not read the world state: %s\n", e.what());
    }
    if (announce_as != 0) {
      dds::TypeSupport announce_type(new swirl::msg::AnnouncementPubSubType());
      announcer = node->writer(node->topic(swirl::wire::kAnnounceTopic, announce_type),
                               node->stateWriterQos(swirl::wire::Durability::TransientLocal, 1));
    }
  };
  participate();
  // A secure participant can take seconds to authenticate under load: the duration starts once it is matched. A
  // secure handshake that Fast DDS 2.9 never completes shows as no match: then a new participant, as the agent's.
  const auto now = [] { return std::chrono::steady_clock::now(); };
  swirl::wire::HandshakeRetry handshake;
  for (const auto give_up = now() + std::chrono::duration<double>(wait_match); now() < give_up;) {
    dds::PublicationMatchedStatus commands, announcements;
    w->get_publication_matched_status(commands);
    if (announcer) announcer->get_publication_matched_status(announcements);
    if (commands.current_count > 0 && (!announcer || announcements.current_count > 0)) break;
    if (!secure.empty() && handshake.due(now())) {
      std::printf("swirl_rogue: no reader matched in %.0f s; a new participant\n", handshake.waited(now()));
      handshake.failed();
      participate();
      handshake.made(now());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  long received = 0;
  std::uint64_t incarnation = 0;
  if (announce_as != 0) {  // an announcement as another agent would write it, repeated as agents repeat theirs
    swirl::AgentParams p;
    p.id = announce_as;
    p.start = swirl::Vec3(start[0], start[1], 0.0);
    p.goal = p.start + swirl::Vec3(1.0, 0.0, 0.0);
    incarnation = 0x5eed;
    swirl::msg::Announcement a = swirl::wire::toMessage(p, incarnation);
    for (int k = 0; k < 20; ++k) {
      announcer->write(&a);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    std::printf("swirl_rogue: announced as agent %d\n", announce_as);
    std::fflush(stdout);
  }
  if (forge) {  // the victim's announcement, as every participant of a plain domain can read it
    dds::TypeSupport announce_type(new swirl::msg::AnnouncementPubSubType());
    dds::DataReader* announcements =
        node->reader(node->topic(swirl::wire::kAnnounceTopic, announce_type), node->stateReaderQos(swirl::wire::Durability::TransientLocal, 1), nullptr);
    bool found = false;
    for (const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
         !found && std::chrono::steady_clock::now() < give_up;) {
      swirl::msg::Announcement a;
      dds::SampleInfo info;
      while (announcements->take_next_sample(&a, &info) == ReturnCode_t::RETCODE_OK)
        if (info.valid_data && a.agent_id() == victim) {
          incarnation = a.incarnation();
          found = true;
        }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (!found) {
      std::fprintf(stderr, "swirl_rogue: fail: no announcement of agent %d within 10 s\n", victim);
      return 1;
    }
    std::printf("swirl_rogue: agent %d's incarnation is %llu\n", victim, static_cast<unsigned long long>(incarnation));
  }

  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(duration);
  std::uint64_t step = 0;
  long failed_writes = 0;
  const auto send = [&](swirl::msg::CommandSample& m) { failed_writes += !w->write(&m); };
  while (std::chrono::steady_clock::now() < end) {
    for (const swirl::Vec3& u : {swirl::Vec3(nan, 0, 0), swirl::Vec3(0, inf, 0), swirl::Vec3(1e9, 0, 0)}) {
      swirl::Command c;
      c.u = u;
      swirl::msg::CommandSample m = swirl::wire::toMessage(victim, incarnation, step, c, swirl::wire::CommandKind::Move);
      send(m);
    }
    swirl::Command push;
    push.u = swirl::Vec3(5, 5, 0);
    swirl::msg::CommandSample stranger = swirl::wire::toMessage(unknown, 0, step, push, swirl::wire::CommandKind::Move);
    send(stranger);
    swirl::msg::CommandSample impostor = swirl::wire::toMessage(victim, incarnation, step, push, swirl::wire::CommandKind::Move);
    send(impostor);
    swirl::msg::CommandSample leave = swirl::wire::toMessage(victim, incarnation, step, push, swirl::wire::CommandKind::Leave);
    send(leave);  // a forged "leaving" for the victim
    swirl::msg::CommandSample negative = swirl::wire::toMessage(-5, 0, step, push, swirl::wire::CommandKind::Move);
    send(negative);  // an id no agent can have
    swirl::msg::CommandSample backwards = swirl::wire::toMessage(victim, incarnation, ~std::uint64_t{0} - step, push, swirl::wire::CommandKind::Move);
    send(backwards);  // steps running backwards from the largest
    ++step;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    swirl::msg::WorldState st;
    dds::SampleInfo info;
    while (states && states->take_next_sample(&st, &info) == ReturnCode_t::RETCODE_OK) received += info.valid_data;
  }
  dds::PublicationMatchedStatus matched;
  w->get_publication_matched_status(matched);
  std::printf("swirl_rogue: received %ld world states; its command writer matched %d reader(s)\n", received,
              matched.total_count);
  std::fflush(stdout);
  if (!secure.empty() || matched.total_count == 0) std::_Exit(0);  // the test judges what got through
  if (failed_writes > 0) {  // the test would then prove nothing: say so
    std::fprintf(stderr, "swirl_rogue: fail: %ld of its writes did not go out\n", failed_writes);
    return 1;
  }
  std::_Exit(0);  // no graceful participant removal (see world/world_main.cpp)
}
