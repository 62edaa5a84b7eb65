// swirl_rogue: a hostile participant for tests. It publishes on swirl/command, for --duration seconds, commands
// with NaN, Inf and absurd velocities, commands for an unknown id, and commands for a real agent's id from
// another process. The world must refuse and log each kind, and carry on.

#include "wire/adapter.hpp"
#include "wire/node.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <thread>

int main(int argc, char** argv) {
  CLI::App app{"swirl_rogue: publish hostile commands (for tests)"};
  int domain = 0, victim = 1, unknown = 999;
  double duration = 3.0;
  app.add_option("--domain,-d", domain)->check(CLI::Range(0, 232));
  app.add_option("--victim", victim, "a real agent id to impersonate and to send broken values for");
  app.add_option("--unknown", unknown, "an id no agent has");
  app.add_option("--duration", duration, "[s]")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  namespace dds = swirl::wire::dds;
  swirl::wire::Node node({domain, "swirl_rogue", 1.0});
  dds::TypeSupport type(new swirl::msg::CommandSamplePubSubType());
  dds::DataWriter* w = node.writer(node.topic(swirl::wire::kCommandTopic, type), node.commandWriterQos());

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
      swirl::msg::CommandSample m = swirl::wire::toMessage(victim, 0, step, c, false);
      send(m);
    }
    swirl::Command push;
    push.u = swirl::Vec3(5, 5, 0);
    swirl::msg::CommandSample stranger = swirl::wire::toMessage(unknown, 0, step, push, false);
    send(stranger);
    swirl::msg::CommandSample impostor = swirl::wire::toMessage(victim, 0, step, push, false);
    send(impostor);
    swirl::msg::CommandSample leave = swirl::wire::toMessage(victim, 0, step, push, true);
    send(leave);  // a forged "leaving" for the victim
    swirl::msg::CommandSample negative = swirl::wire::toMessage(-5, 0, step, push, false);
    send(negative);  // an id no agent can have
    swirl::msg::CommandSample backwards = swirl::wire::toMessage(victim, 0, ~std::uint64_t{0} - step, push, false);
    send(backwards);  // steps running backwards from the largest
    ++step;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (failed_writes > 0) {  // the test would then prove nothing: say so
    std::fprintf(stderr, "swirl_rogue: fail: %ld of its writes did not go out\n", failed_writes);
    return 1;
  }
  std::_Exit(0);  // no graceful participant removal (see world/world_main.cpp)
}
