#include "swirl/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace swirl {

Simulator::Simulator(const Scenario& scenario) : world_(scenario) {
  for (const AgentParams& a : scenario.agents) admit(a, false);
  world_.updateAdmissions();
}

void Simulator::admit(const AgentParams& a, bool update) {
  world_.addAgent(a, nullptr, update);  // every attempt takes a slot, a refused one too
  memories_.emplace_back(a.radius);
  const Scenario& s = world_.scenario();
  planners_.push_back(a.purpose.kind == PurposeKind::Harmonic
                          ? std::make_unique<HarmonicPlanner>(a, s.workspace_min, s.workspace_max, s.dimension,
                                                              s.obstacles)
                          : nullptr);
}

void Simulator::schedule(std::vector<ScheduledFault> faults) {
  pending_ = std::move(faults);
  std::stable_sort(pending_.begin(), pending_.end(),
                   [](const ScheduledFault& a, const ScheduledFault& b) { return a.time < b.time; });
}

int Simulator::slotOf(int id) const {
  const auto& agents = world_.agents();
  for (std::size_t s = agents.size(); s-- > 0;)
    if (agents[s].params.id == id && agents[s].present()) return static_cast<int>(s);
  return -1;
}

void Simulator::applyDueFaults() {
  const double now = world_.time() + 1e-9 * world_.scenario().run.dt;
  while (!pending_.empty() && pending_.front().time <= now) {
    const ScheduledFault f = pending_.front();
    pending_.erase(pending_.begin());
    if (f.kind == FaultKind::Add) {
      admit(f.agent, true);
      continue;
    }
    const int slot = slotOf(f.id);
    if (slot < 0 || !world_.agents()[slot].moving()) continue;  // gone already: nothing to do
    switch (f.kind) {
      case FaultKind::Kill: world_.markFailed(slot, true, "killed (" + f.text + ")"); break;
      case FaultKind::Leave: world_.markLeft(slot, "left (" + f.text + ")"); break;
      case FaultKind::Freeze:
        held_until_.resize(world_.agents().size(), -std::numeric_limits<double>::infinity());
        held_until_[slot] = f.time + f.seconds;
        world_.note(f.id, "freeze", "holds still for " + std::to_string(f.seconds) + " s (" + f.text + ")");
        break;
      case FaultKind::Add: break;
    }
  }
}

void Simulator::evaluate(const std::vector<Vec3>* positions_by_slot, std::vector<Command>& out) const {
  std::vector<Sensing> sensing;
  world_.senseAll(sensing, positions_by_slot);
  const auto& agents = world_.agents();
  out.assign(agents.size(), Command{});
  for (std::size_t s = 0; s < agents.size(); ++s) {
    if (!agents[s].moving() || held(s)) continue;
    const Vec3& x = positions_by_slot ? (*positions_by_slot)[s] : agents[s].position;
    const HarmonicPlanner* planner = planners_[s].get();
    memories_[s].mark(x, sensing[s]);
    out[s] = computeCommand(agents[s].params, x, sensing[s], planner, world_.scenario().run.dt);
    if (planner) out[s].replans = planner->replans();
  }
}

void Simulator::commands(std::vector<Command>& by_slot) {
  std::vector<Sensing> sensing;
  world_.senseAll(sensing);
  const auto& agents = world_.agents();
  by_slot.assign(agents.size(), Command{});
  for (std::size_t s = 0; s < agents.size(); ++s) {
    if (!agents[s].moving() || held(s)) continue;
    HarmonicPlanner* planner = planners_[s].get();
    const AgentParams& p = agents[s].params;
    const Vec3& x = agents[s].position;
    if (planner) planner->observe(x, sensing[s]);
    memories_[s].observe(x, world_.time(), purposeVelocity(p, x, planner), p.crf.axis, sensing[s]);
    by_slot[s] = computeCommand(p, x, sensing[s], planner, world_.scenario().run.dt);
    if (planner) by_slot[s].replans = planner->replans();
  }
}

void Simulator::step(const std::vector<Command>* first_stage) {
  const RunSettings& run = world_.scenario().run;
  const double dt = run.dt;
  std::vector<Command> k1;
  if (first_stage) {
    k1 = *first_stage;
  } else {
    commands(k1);
  }
  const auto& agents = world_.agents();
  const std::size_t n = agents.size();
  std::vector<Vec3> velocity(n, Vec3::Zero());
  if (run.integrator == Integrator::Euler) {
    for (std::size_t s = 0; s < n; ++s) velocity[s] = k1[s].u;
  } else {
    // Classic RK4 on x' = u(X), every stage re-sensed at its own positions.
    std::vector<Vec3> x(n);
    std::vector<Command> k2, k3, k4;
    const auto stage = [&](const std::vector<Command>& k, double h, std::vector<Command>& out) {
      for (std::size_t s = 0; s < n; ++s) x[s] = agents[s].position + h * k[s].u;
      evaluate(&x, out);
    };
    stage(k1, 0.5 * dt, k2);
    stage(k2, 0.5 * dt, k3);
    stage(k3, dt, k4);
    for (std::size_t s = 0; s < n; ++s) velocity[s] = (k1[s].u + 2.0 * k2[s].u + 2.0 * k3[s].u + k4[s].u) / 6.0;
  }
  world_.step(velocity, dt);
}

void Simulator::run(StepObserver* observer) {
  const RunSettings& run = world_.scenario().run;
  const long max_steps = std::lround(run.duration / run.dt);
  std::vector<Command> cmds;
  if (observer) observer->onEvents(world_.takeEvents());
  while (true) {
    applyDueFaults();
    if (observer) observer->onEvents(world_.takeEvents());
    commands(cmds);
    if (observer) observer->onStep(world_, cmds);
    const bool joins_pending = std::any_of(pending_.begin(), pending_.end(),
                                           [](const ScheduledFault& f) { return f.kind == FaultKind::Add; });
    if ((world_.settled() && !joins_pending) || world_.stepIndex() >= max_steps) break;
    step(&cmds);
    if (observer) observer->onEvents(world_.takeEvents());
  }
}

}  // namespace swirl
