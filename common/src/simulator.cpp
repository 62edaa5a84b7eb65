#include "swirl/simulator.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <limits>

namespace swirl {

Simulator::Simulator(const Scenario& scenario) : world_(scenario) {
  for (const AgentParams& a : scenario.agents) admit(a, Admissions::Batched);
  world_.updateAdmissions();
}

void Simulator::admit(const AgentParams& a, Admissions update) {
  world_.addAgent(a, nullptr, update);  // every attempt takes a slot, a refused one too
  memories_.emplace_back(a, world_.scenario().run.deadlock_window);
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
      admit(f.agent, Admissions::UpdateNow);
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
        world_.note(f.id, EventKind::Freeze, "holds still for " + std::to_string(f.seconds) + " s (" + f.text + ")");
        break;
      case FaultKind::Add: break;
    }
  }
}

void Simulator::evaluate(const std::vector<Vec3>* positions_by_slot, std::vector<Command>& out) const {
  std::vector<Sensing>& sensing = stage_sensing_;
  world_.senseAll(sensing, positions_by_slot);
  const auto& agents = world_.agents();
  out.resize(agents.size());
  parallel_(agents.size(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t s = begin; s < end; ++s) {
      if (!agents[s].moving() || held(s)) {
        out[s] = Command{};
        continue;
      }
      const Vec3& x = positions_by_slot ? (*positions_by_slot)[s] : agents[s].position;
      const HarmonicPlanner* planner = planners_[s].get();
      out[s] = commandFromMemory(agents[s].params, x, sensing[s], planner, world_.scenario().run.dt, memories_[s]);
      if (planner) out[s].replans = planner->replans();
    }
  });
}

void Simulator::commands(std::vector<Command>& by_slot) {
  std::vector<Sensing>& sensing = sensing_;
  world_.senseAll(sensing);
  const auto& agents = world_.agents();
  by_slot.resize(agents.size());
  parallel_(agents.size(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t s = begin; s < end; ++s) {
      if (!agents[s].moving() || held(s)) {
        by_slot[s] = Command{};
        continue;
      }
      HarmonicPlanner* planner = planners_[s].get();
      const AgentParams& p = agents[s].params;
      const Vec3& x = agents[s].position;
      if (planner) planner->observe(x, sensing[s]);
      by_slot[s] = commandFromSample(p, x, agents[s].motion, world_.time(), sensing[s], planner,
                                     world_.scenario().run.dt, memories_[s]);
      if (planner) by_slot[s].replans = planner->replans();
    }
  });
}

void Simulator::step(const std::vector<Command>* first_stage) {
  const RunSettings& run = world_.scenario().run;
  const double dt = run.dt;
  if (!first_stage) {
    commands(own_first_stage_);
    first_stage = &own_first_stage_;
  }
  const std::vector<Command>& k1 = *first_stage;
  const auto& agents = world_.agents();
  const std::size_t n = agents.size();
  std::vector<Vec3>& actuation = next_actuation_;  // velocities for single integrators
  actuation.resize(n);
  if (run.integrator == Integrator::Euler) {
    for (std::size_t s = 0; s < n; ++s) actuation[s] = k1[s].actuation;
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
    for (std::size_t s = 0; s < n; ++s) actuation[s] = (k1[s].u + 2.0 * k2[s].u + 2.0 * k3[s].u + k4[s].u) / 6.0;
  }
  // A held agent or a fault still to come will change the run: until then a repeat proves nothing.
  bool someone_held = false;
  for (std::size_t s = 0; s < n; ++s)
    if (held(s)) {
      someone_held = true;
      world_.holdStill(static_cast<int>(s));
    }
  world_.setRepeatable(!someone_held && pending_.empty());
  world_.step(actuation, dt);
}

std::vector<std::size_t> Simulator::clusterOf(std::size_t slot) const {
  const auto& agents = world_.agents();
  std::vector<char> in(agents.size(), 0);
  std::vector<std::size_t> cluster{slot};
  in[slot] = 1;
  for (std::size_t next = 0; next < cluster.size(); ++next) {
    const AgentRecord& a = agents[cluster[next]];
    for (std::size_t s = 0; s < agents.size(); ++s) {
      const AgentRecord& b = agents[s];
      if (in[s] || !b.moving()) continue;
      const double apart = (a.position - b.position).norm() - a.params.radius - b.params.radius;
      if (apart < std::max(a.params.sensing_range, b.params.sensing_range)) {
        in[s] = 1;
        cluster.push_back(s);
      }
    }
  }
  return cluster;
}

double Simulator::stepGrowth(const std::vector<std::size_t>& cluster) const {
  const int dims = world_.scenario().dimension;
  const double dt = world_.scenario().run.dt;
  const double h = 1e-5;  // [m]: well inside the stillness tolerance, well above rounding
  const auto& agents = world_.agents();
  std::vector<Vec3> at(agents.size());
  for (std::size_t s = 0; s < agents.size(); ++s) at[s] = agents[s].position;
  const Eigen::Index n = static_cast<Eigen::Index>(cluster.size()) * dims;
  Eigen::MatrixXd step = Eigen::MatrixXd::Identity(n, n);
  std::vector<Command> plus, minus;
  for (std::size_t b = 0; b < cluster.size(); ++b) {
    for (int l = 0; l < dims; ++l) {
      std::vector<Vec3> moved = at;
      moved[cluster[b]][l] += h;
      evaluate(&moved, plus);
      moved[cluster[b]][l] -= 2.0 * h;
      evaluate(&moved, minus);
      for (std::size_t a = 0; a < cluster.size(); ++a)
        for (int k = 0; k < dims; ++k)
          step(static_cast<Eigen::Index>(a) * dims + k, static_cast<Eigen::Index>(b) * dims + l) +=
              dt * (plus[cluster[a]].u[k] - minus[cluster[a]].u[k]) / (2.0 * h);
    }
  }
  return Eigen::EigenSolver<Eigen::MatrixXd>(step, false).eigenvalues().cwiseAbs().maxCoeff();
}

void Simulator::confirmStalls() {
  constexpr double kRest = 1e-4;          // [m/s]: slower than this, a body is at rest
  constexpr std::size_t kLargest = 40;    // clusters above this are not examined (the cost grows as its cube)
  const RunSettings& run = world_.scenario().run;
  if (run.integrator != Integrator::Euler) return;
  const auto& agents = world_.agents();
  const auto stalled = [&](std::size_t s) { return agents[s].stalled && agents[s].status == AgentStatus::Active; };
  bool any = false;
  for (std::size_t s = 0; s < agents.size(); ++s) any = any || stalled(s);
  if (!any || world_.time() < next_check_) return;
  next_check_ = world_.time() + 0.5 * run.deadlock_window;
  if (!pending_.empty()) return;  // a fault still to come will change the run
  for (std::size_t s = 0; s < agents.size(); ++s)
    if (held(s)) return;
  // An equilibrium of the whole run: no body that is driven moves, so nothing can come to free the cluster.
  for (std::size_t s = 0; s < agents.size(); ++s)
    if (agents[s].moving() && (agents[s].motion.velocity.norm() > kRest || std::abs(agents[s].motion.turn_rate) > kRest))
      return;
  std::vector<char> seen(agents.size(), 0);
  for (std::size_t s = 0; s < agents.size(); ++s) {
    if (!stalled(s) || seen[s]) continue;
    const std::vector<std::size_t> cluster = clusterOf(s);
    for (std::size_t c : cluster) seen[c] = 1;
    if (cluster.size() > kLargest) continue;
    // The test below linearises positions alone: a body with inertia has more state than that.
    if (std::any_of(cluster.begin(), cluster.end(), [&](std::size_t c) { return hasInertia(agents[c].params); }))
      continue;
    // Every memory must have settled: a neighbour not yet seen still, or a give-way to come, would change the field.
    if (!std::all_of(cluster.begin(), cluster.end(), [&](std::size_t c) { return memories_[c].settled(); })) continue;
    const double growth = stepGrowth(cluster);
    if (!(growth < 1.0 - 1e-6)) continue;
    // The equilibrium itself is within |v| dt / (1 - growth) of here: it must lie within the progress that counts.
    double fastest = 0.0;
    for (std::size_t c : cluster) fastest = std::max(fastest, agents[c].motion.velocity.norm());
    if (fastest * run.dt / (1.0 - growth) >= run.deadlock_min_progress) continue;
    for (std::size_t c : cluster) {
      if (!stalled(c)) continue;
      char text[240];
      std::snprintf(text, sizeof text,
                    "a stable equilibrium of %zu agent(s): every small displacement dies out, the slowest by a "
                    "factor %.6f per step; %.3f m from the goal",
                    cluster.size(), growth, (agents[c].params.goal - agents[c].position).norm());
      world_.confirmDeadlock(static_cast<int>(c), text);
    }
  }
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
    confirmStalls();
    if (observer) observer->onEvents(world_.takeEvents());
  }
}

}  // namespace swirl
