#include "swirl/world_model.hpp"

#include <cmath>

namespace swirl {

const char* toString(AgentStatus status) {
  switch (status) {
    case AgentStatus::Active: return "active";
    case AgentStatus::Arrived: return "arrived";
    case AgentStatus::Failed: return "failed";
    case AgentStatus::Left: return "left";
    case AgentStatus::Deadlocked: return "deadlocked";
    case AgentStatus::Rejected: return "rejected";
  }
  return "unknown";
}

WorldModel::WorldModel(const Scenario& scenario, ProximityEngine* proximity)
    : scenario_(scenario), grid_(scenario.obstacles.size()), proximity_(proximity ? proximity : &grid_) {
  scenario_.agents.clear();
}

void WorldModel::emit(int id, std::string kind, std::string detail) {
  events_.push_back({step_, time_, id, std::move(kind), std::move(detail)});
}

std::vector<Event> WorldModel::takeEvents() {
  std::vector<Event> out;
  out.swap(events_);
  return out;
}

int WorldModel::addAgent(const AgentParams& params, std::string* reason, bool update) {
  std::string why;
  for (const AgentRecord& a : agents_)
    if (a.params.id == params.id && a.present()) why = "duplicate id " + std::to_string(params.id);
  for (int k = 0; why.empty() && k < scenario_.dimension; ++k)
    if (params.start[k] < scenario_.workspace_min[k] || params.start[k] > scenario_.workspace_max[k])
      why = "start is outside the workspace";
  for (std::size_t o = 0; why.empty() && o < scenario_.obstacles.size(); ++o)
    if (ballHitsObstacle(scenario_.obstacles[o], params.start, params.radius))
      why = "start overlaps obstacle " + std::to_string(o);
  for (const AgentRecord& a : agents_) {
    if (!why.empty()) break;
    if (!a.present()) continue;
    if ((a.position - params.start).norm() < a.params.radius + params.radius)
      why = "start overlaps agent " + std::to_string(a.params.id);
  }
  AgentRecord rec;
  rec.params = params;
  rec.position = params.start;
  if (!why.empty()) {
    rec.status = AgentStatus::Rejected;
    agents_.push_back(rec);
    emit(params.id, "reject", why);
    if (reason) *reason = why;
    return -1;
  }
  rec.best_distance = distanceToGoal(rec);
  rec.best_time = time_;
  agents_.push_back(rec);
  emit(params.id, "admit");
  if (update) updateAdmissions();
  return static_cast<int>(agents_.size() - 1);
}

void WorldModel::updateAdmissions() {
  evaluateContacts();
  updateStatuses();
}

void WorldModel::bodies(std::vector<Body>& out, std::vector<int>& slots,
                        const std::vector<Vec3>* positions_by_slot) const {
  out.clear();
  slots.clear();
  for (std::size_t s = 0; s < agents_.size(); ++s) {
    const AgentRecord& a = agents_[s];
    if (!a.present()) continue;
    // Agents that map what they see (harmonic PRF, unknown map) also get samples of the boundary in their ring.
    const bool maps = a.moving() && mapsWhatItSenses(a.params);
    out.push_back({positions_by_slot ? (*positions_by_slot)[s] : a.position, a.params.radius,
                   a.moving() ? a.params.sensing_range : 0.0, maps ? 0.5 * a.params.purpose.cell : 0.0});
    slots.push_back(static_cast<int>(s));
  }
}

void WorldModel::senseAll(std::vector<Sensing>& by_slot, const std::vector<Vec3>* positions_by_slot) const {
  Candidates& c = last_candidates_;
  bodies(c.bodies, c.slots, positions_by_slot);
  proximity_->query(c.bodies, c.answer);
  senseFromCandidates(c.bodies, c.answer, scenario_.obstacles, sensed_, scenario_.dimension);
  last_candidates_valid_ = true;
  const std::vector<int>& slots = c.slots;
  // Copies into the caller's lists keep their storage from step to step (no allocation per agent per step).
  by_slot.resize(agents_.size());
  for (Sensing& s : by_slot) {
    s.neighbours.clear();
    s.boundary.clear();
    s.surface.clear();
  }
  for (std::size_t k = 0; k < slots.size(); ++k) {
    Sensing& to = by_slot[slots[k]];
    to.neighbours.assign(sensed_[k].neighbours.begin(), sensed_[k].neighbours.end());
    to.boundary.assign(sensed_[k].boundary.begin(), sensed_[k].boundary.end());
    to.surface.assign(sensed_[k].surface.begin(), sensed_[k].surface.end());
  }
}

void WorldModel::step(const std::vector<Vec3>& velocity_by_slot, double dt) {
  const double min_speed = scenario_.run.curvature_min_speed;
  for (std::size_t s = 0; s < agents_.size(); ++s) {
    AgentRecord& a = agents_[s];
    if (!a.moving() || s >= velocity_by_slot.size()) continue;
    const Vec3 dx = velocity_by_slot[s] * dt;
    const double len = dx.norm();
    // Curvature kappa = |d tau / ds| (Case 2): the turn between two steps over the arc between their midpoints.
    if (a.has_last_step) {
      const double prev = a.last_step.norm();
      if (prev >= min_speed * dt && len >= min_speed * dt) {
        const double turn = std::atan2(a.last_step.cross(dx).norm(), a.last_step.dot(dx));
        a.max_curvature = std::max(a.max_curvature, turn / (0.5 * (prev + len)));
      }
    }
    a.last_step = dx;
    a.has_last_step = true;
    a.path_length += len;
    a.position += dx;
  }
  ++step_;
  time_ = static_cast<double>(step_) * dt;
  evaluateContacts();
  updateStatuses();
}

void WorldModel::evaluateContacts() {
  std::vector<Body>& b = contact_bodies_;
  std::vector<int>& slots = contact_slots_;
  bodies(b, slots);
  // Contacts are measured on the bodies' own discs, which the broadphase reach (radius + range) always covers.
  std::set<std::pair<int, int>> now;
  const auto contact = [&](int slot, int other, const std::string& what, double depth) {
    const std::pair<int, int> key{agents_[slot].params.id, other};
    now.insert(key);
    if (!contacts_.count(key)) emit(key.first, "contact", what + ", overlap " + std::to_string(depth) + " m");
  };
  const Candidates& last = last_candidates_;
  bool reuse = last_candidates_valid_ && last.slots == slots;
  for (std::size_t k = 0; reuse && k < b.size(); ++k)
    reuse = (b[k].position - last.bodies[k].position).norm() <= last.bodies[k].sensing_range;
  if (!reuse) proximity_->query(b, contact_answer_);
  const ProximityAnswer& candidates = reuse ? last.answer : contact_answer_;
  for (const auto& [i, j] : candidates.pairs) {
    const double sep = (b[i].position - b[j].position).norm() - b[i].radius - b[j].radius;
    min_separation_ = std::min(min_separation_, sep);
    if (sep < 0.0) {
      ++overlaps_;
      const int a = agents_[slots[i]].params.id, c = agents_[slots[j]].params.id;
      contact(slots[i], c, "agent " + std::to_string(c), -sep);
      contact(slots[j], a, "agent " + std::to_string(a), -sep);
    }
  }
  for (std::size_t k = 0; k < b.size(); ++k) {
    for (int o : candidates.obstacles[k]) {
      const double clearance = nearestBoundary(scenario_.obstacles[o], b[k].position).signed_distance - b[k].radius;
      if (clearance >= b[k].sensing_range) continue;  // out of reach: every engine may leave it out
      min_obstacle_clearance_ = std::min(min_obstacle_clearance_, clearance);
      if (clearance < 0.0) {
        ++obstacle_overlaps_;
        contact(slots[k], -1 - o, "obstacle " + std::to_string(o), -clearance);
      }
    }
  }
  contacts_.swap(now);
  last_candidates_valid_ = false;
}

double WorldModel::distanceToGoal(const AgentRecord& a) const {
  const Vec3 flow = finishDirection(a.params);
  if (flow != Vec3::Zero()) return std::max(0.0, (a.params.goal - a.position).dot(flow));  // to the finish plane
  return (a.params.goal - a.position).norm();
}

void WorldModel::updateStatuses() {
  const RunSettings& run = scenario_.run;
  for (AgentRecord& a : agents_) {
    if (!a.moving()) continue;
    const double d = distanceToGoal(a);
    const AgentStatus before = a.status;
    if (d <= run.arrival_tolerance) {
      if (before != AgentStatus::Arrived) {
        a.status = AgentStatus::Arrived;
        a.arrival_time = time_;
        emit(a.params.id, "arrive");
      }
      continue;
    }
    if (before == AgentStatus::Arrived) {  // pushed out of its goal zone: progress is measured afresh
      a.best_distance = d;
      a.best_time = time_;
      a.arrival_time = std::numeric_limits<double>::quiet_NaN();
    }
    if (d < a.best_distance - run.deadlock_min_progress) {
      a.best_distance = d;
      a.best_time = time_;
    }
    a.status = time_ - a.best_time >= run.deadlock_window ? AgentStatus::Deadlocked : AgentStatus::Active;
    if (a.status == AgentStatus::Deadlocked && before != AgentStatus::Deadlocked)
      emit(a.params.id, "deadlock",
           "no progress of " + std::to_string(run.deadlock_min_progress) + " m in " +
               std::to_string(run.deadlock_window) + " s, " + std::to_string(d) + " m from the goal");
  }
}

int WorldModel::restoreAgent(const AgentParams& params, const Vec3& position, AgentStatus status, bool frozen,
                             double arrival_time, double path_length, double max_curvature) {
  AgentRecord rec;
  rec.params = params;
  rec.position = position;
  rec.status = status;
  rec.frozen = frozen;
  rec.arrival_time = arrival_time;
  rec.path_length = path_length;
  rec.max_curvature = max_curvature;
  rec.best_distance = distanceToGoal(rec);
  rec.best_time = time_;
  agents_.push_back(rec);
  emit(params.id, "restore", toString(status));
  return static_cast<int>(agents_.size() - 1);
}

void WorldModel::resumeAt(long step, double time, double min_separation, long overlaps,
                          double min_obstacle_clearance, long obstacle_overlaps) {
  step_ = step;
  time_ = time;
  min_separation_ = min_separation;
  overlaps_ = overlaps;
  min_obstacle_clearance_ = min_obstacle_clearance;
  obstacle_overlaps_ = obstacle_overlaps;
}

void WorldModel::markFailed(int slot, bool freeze, const std::string& detail) {
  AgentRecord& a = agents_.at(slot);
  a.status = AgentStatus::Failed;
  a.frozen = freeze;
  emit(a.params.id, "fail", detail);
}

void WorldModel::markLeft(int slot, const std::string& detail) {
  AgentRecord& a = agents_.at(slot);
  a.status = AgentStatus::Left;
  emit(a.params.id, "leave", detail);
}

bool WorldModel::settled() const {
  for (const AgentRecord& a : agents_)
    if (a.status == AgentStatus::Active) return false;
  return true;
}

}  // namespace swirl
