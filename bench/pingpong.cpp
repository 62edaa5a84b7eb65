// swirl_pingpong: the raw Fast DDS round trip that a lockstep step is measured against. It uses swirl's own node
// (UDP only), the QoS of the step traffic (best-effort) and the message types: the ping writes a SensingSample, the pong answers with a CommandSample.
//   swirl_pingpong --role pong --domain D &
//   swirl_pingpong --role ping --domain D --count 2000     prints the round trips in microseconds, one a line

#include "wire/adapter.hpp"
#include "wire/node.hpp"

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <thread>

int main(int argc, char** argv) {
  CLI::App app{"swirl_pingpong: raw Fast DDS round trips with swirl's QoS"};
  std::string role;
  int domain = 0, count = 2000;
  double seconds = 60.0;
  app.add_option("--role", role)->required()->check(CLI::IsMember({"ping", "pong"}));
  app.add_option("--domain,-d", domain)->check(CLI::Range(0, 232));
  app.add_option("--count", count, "round trips to time (ping)")->check(CLI::Range(1, 1000000));
  app.add_option("--seconds", seconds, "give up after this long");
  CLI11_PARSE(app, argc, argv);

  namespace dds = swirl::wire::dds;
  using Clock = std::chrono::steady_clock;
  swirl::wire::Wakeup wakeup;
  swirl::wire::SignallingListener listener(wakeup);
  swirl::wire::NodeOptions options;
  options.domain = domain;
  options.name = "swirl_pingpong_" + role;
  swirl::wire::Node node(options);
  dds::TypeSupport sensing_type(new swirl::msg::SensingSamplePubSubType());
  dds::TypeSupport command_type(new swirl::msg::CommandSamplePubSubType());
  dds::Topic* ping_topic = node.topic("swirl_bench/ping", sensing_type);
  dds::Topic* pong_topic = node.topic("swirl_bench/pong", command_type);
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);

  swirl::Sensing sensing;
  sensing.neighbours.push_back({swirl::Vec3(2, 0, 0), 1.0});
  if (role == "pong") {
    dds::DataReader* r = node.reader(ping_topic, node.stepReaderQos(), &listener);
    dds::DataWriter* w = node.writer(pong_topic, node.stepWriterQos());
    swirl::msg::SensingSample in;
    dds::SampleInfo info;
    while (Clock::now() < end) {
      const unsigned long seen = wakeup.count();
      while (r->take_next_sample(&in, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        if (in.agent_id() < 0) return 0;  // the ping is done
        swirl::msg::CommandSample out = swirl::wire::toMessage(in.agent_id(), 0, in.step(), swirl::Command{}, swirl::wire::CommandKind::Move);
        w->write(&out);
      }
      wakeup.waitFor(seen, Clock::now() + std::chrono::milliseconds(100));
    }
    return 0;
  }
  dds::DataWriter* w = node.writer(ping_topic, node.stepWriterQos());
  dds::DataReader* r = node.reader(pong_topic, node.stepReaderQos(), &listener);
  // Wait for both directions to match.
  while (Clock::now() < end) {
    dds::PublicationMatchedStatus pm;
    dds::SubscriptionMatchedStatus sm;
    w->get_publication_matched_status(pm);
    r->get_subscription_matched_status(sm);
    if (pm.current_count > 0 && sm.current_count > 0) break;
    wakeup.waitFor(wakeup.count(), Clock::now() + std::chrono::milliseconds(10));
  }
  swirl::msg::CommandSample in;
  dds::SampleInfo info;
  for (int k = -50; k < count && Clock::now() < end; ++k) {  // 50 warm-up trips
    swirl::msg::SensingSample out = swirl::wire::toMessage(1, static_cast<std::uint64_t>(k + 50), 0.0,
                                                           swirl::Vec3::Zero(), sensing);
    const Clock::time_point sent = Clock::now();
    w->write(&out);
    bool got = false;
    Clock::time_point resend = sent + std::chrono::milliseconds(20);
    while (!got && Clock::now() < end) {
      const unsigned long seen = wakeup.count();
      while (r->take_next_sample(&in, &info) == ReturnCode_t::RETCODE_OK)
        got |= info.valid_data && in.step() == static_cast<std::uint64_t>(k + 50);
      if (got) break;
      if (Clock::now() >= resend) {  // best-effort: a lost ping or pong is sent again, as the world does
        w->write(&out);
        resend = Clock::now() + std::chrono::milliseconds(20);
      }
      wakeup.waitFor(seen, resend);
    }
    if (k >= 0) std::printf("%.3f\n", std::chrono::duration<double, std::micro>(Clock::now() - sent).count());
  }
  swirl::msg::SensingSample done = swirl::wire::toMessage(1, 0, 0.0, swirl::Vec3::Zero(), sensing);
  done.agent_id(-1);
  for (int k = 0; k < 5; ++k) {
    w->write(&done);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return 0;
}
