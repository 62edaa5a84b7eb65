#include "command_inbox.hpp"

#include "wire/type_support.hpp"

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <algorithm>

namespace swirl {

CommandInbox::CommandInbox(const WorldOptions& options, const std::atomic<bool>& stop, WorldModel& model,
                           wire::Node& node, AgentLinks& links, Liveness& liveness, wire::Wakeup& wakeup,
                           wire::SignallingListener& listener, bool robots, double dt)
    : options_(options),
      stop_(stop),
      model_(model),
      links_(links),
      liveness_(liveness),
      wakeup_(wakeup),
      robots_(robots),
      dt_(dt),
      command_type_(wire::commandType(robots)) {
  reader_ = node.reader(node.topic(wire::commandTopic(robots), command_type_), node.commandReaderQos(), &listener);
}

/// Logs the first ten refusals of each kind for each id, and counts them all.
void CommandInbox::refuse(int id, const std::string& why) {
  if (++refusals_[{id, why.substr(0, why.find(" (got"))}] <= 10) model_.note(id, EventKind::CommandRejected, why);
  ++refused_total_;
}

void CommandInbox::drainCommands(std::uint64_t step) {
  if (robots_) drainCommandsOf<msg::RobotCommandSample>(step);
  else drainCommandsOf<msg::CommandSample>(step);
}

template <class Sample>
void CommandInbox::drainCommandsOf(std::uint64_t step) {
  Sample sample;
  wire::dds::SampleInfo info;
  while (reader_->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    wire::CommandIn c;
    try {
      c = wire::fromMessage(sample, {1e6, options_.max_command_speed, 1e3});
    } catch (const wire::InvalidSample& e) {
      refuse(sample.agent_id(), e.what());
      continue;
    }
    auto it = links_.all().find(c.id);
    if (it == links_.all().end()) {
      // The other copies of a leave already done (an agent writes five, since commands are best-effort).
      if (c.leaving && gone_.count({c.id, c.incarnation})) continue;
      refuse(c.id, "no admitted agent has id " + std::to_string(c.id));
      continue;
    }
    Link& link = it->second;
    if (c.incarnation != link.incarnation || wire::participantOf(info.publication_handle) != link.participant) {
      refuse(c.id, "command from another process than the admitted agent " + std::to_string(c.id));
      continue;
    }
    if (c.leaving) {
      model_.markLeft(link.slot, "the agent left");
      gone_.insert({c.id, c.incarnation});
      links_.drop(it);
      continue;
    }
    if (model_.agents()[link.slot].moving()) takeCommand(link, c, step);
  }
}

void CommandInbox::takeCommand(Link& link, const wire::CommandIn& c, std::uint64_t step) {
  link.awaited_since.reset();
  link.heard = true;
  link.lapsed_at.reset();
  link.rematches = 0;
  if (options_.realtime) {
    link.latest = c.command;
    link.latest_at = Clock::now();
    link.has_latest = true;
  } else if (c.step == step) {
    // On the robot wire: the command the body's model takes must keep its limits (a single integrator's is u).
    const AgentRecord& body = model_.agents()[link.slot];
    const std::string why = !robots_ ? std::string()
                            : hasInertia(body.params) ? actuationFault(body.params, body.motion, c.command.actuation, dt_)
                            : c.command.actuation != c.command.u ? std::string("must equal u for a single integrator")
                                                                 : std::string();
    if (!why.empty()) refuse(c.id, "RobotCommandSample.actuation: " + why);  // it brakes this step (chooseCommands)
    else link.step_command = c.command;
  } else if (c.step > step) {  // an answer to a step not yet sent: corrupt or out of order
    refuse(c.id, "command for step " + std::to_string(c.step) + ", ahead of the world's step " + std::to_string(step));
  } else {
    ++late_total_;  // an answer to an older step (a re-send crossed it): harmless, counted
  }
}

bool CommandInbox::everyoneAnswered() const {
  for (const auto& [id, link] : links_.all())
    if (model_.agents()[link.slot].moving() && !link.step_command) return false;
  return true;
}

void CommandInbox::collectUntil(Clock::time_point deadline, Collect collect) {
  constexpr double kResend = 0.02;  // [s]
  const bool until_all = collect == Collect::UntilAllAnswered;
  const auto step = static_cast<std::uint64_t>(model_.stepIndex());
  Clock::time_point resend = std::min(deadline, after(kResend));
  while (!stop_) {
    const unsigned long seen = wakeup_.count();
    drainCommands(step);
    liveness_.handleLostWriters();
    liveness_.reviveSilentLinks();
    if (until_all && everyoneAnswered()) return;
    const Clock::time_point now = Clock::now();
    if (now >= deadline) return;
    if (until_all && now >= resend) {
      for (auto& [id, link] : links_.all())
        if (model_.agents()[link.slot].moving() && !link.step_command) links_.resendSensing(id);
      resend = std::min(deadline, after(kResend));
    }
    wakeup_.waitFor(seen, resend);
  }
}

void CommandInbox::chooseCommands(std::vector<Command>& out) {
  out.assign(model_.agents().size(), Command{});
  const Clock::time_point now = Clock::now();
  bool every_answer = !options_.realtime;  // a lockstep step with every live agent's answer is repeatable
  for (auto& [id, link] : links_.all()) {
    if (model_.agents()[link.slot].moving() && !link.step_command) every_answer = false;
    if (options_.realtime) {
      if (!link.has_latest) continue;
      // A stale command is held for `hold`, then decays linearly to zero over `decay`.
      const double age = std::chrono::duration<double>(now - link.latest_at).count();
      const double gain = std::clamp(1.0 - (age - options_.hold) / options_.decay, 0.0, 1.0);
      Command c = link.latest;
      c.u *= gain;
      c.actuation *= gain;
      out[link.slot] = c;
    } else if (link.step_command) {
      out[link.slot] = *link.step_command;
      link.step_command.reset();
    } else if (robots_ && model_.agents()[link.slot].moving()) {  // no answer by the deadline: it brakes
      const AgentRecord& body = model_.agents()[link.slot];
      out[link.slot].actuation = brakingCommand(body.params, body.motion, dt_);
    }  // a single integrator without an answer holds still this step
  }
  // Only then is the step a deterministic map of the state, so that a fixed point or a cycle shows a deadlock.
  model_.setRepeatable(every_answer);
}

int CommandInbox::matchedWriters() const {
  wire::dds::SubscriptionMatchedStatus status;
  reader_->get_subscription_matched_status(status);
  return status.current_count;
}

void CommandInbox::countInto(RunRecorder& recorder) const {
  recorder.setCounter("commands_refused", refused_total_);
  recorder.setCounter("commands_late", late_total_);
}

}  // namespace swirl
