#include "swirl/world_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace swirl {

namespace {
constexpr const char* kVerdictDidNotHold = "moving again: the deadlock verdict did not hold";

/// The least of some gaps [m], and how many of them are negative (overlaps).
struct Gaps {
  double least = std::numeric_limits<double>::infinity();
  long negative = 0;
  void add(double gap) {
    least = std::min(least, gap);
    negative += gap < 0.0;
  }
};

/// `add(k, gaps)` for k in [0, n), in slices on `parallel`, then the slices together (a minimum and a count: the
/// same whatever the split).
template <class Add>
Gaps gapsOver(const ParallelFor& parallel, std::size_t n, const Add& add) {
  std::array<Gaps, kSlices> by_slice{};
  const std::size_t slices = inSlices(parallel, n, [&](std::size_t begin, std::size_t end, std::size_t s) {
    for (std::size_t k = begin; k < end; ++k) add(k, by_slice[s]);
  });
  Gaps all;
  for (std::size_t s = 0; s < slices; ++s) {
    all.least = std::min(all.least, by_slice[s].least);
    all.negative += by_slice[s].negative;
  }
  return all;
}
}  // namespace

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

std::optional<AgentStatus> statusNamed(const std::string& name) {
  for (AgentStatus st : {AgentStatus::Active, AgentStatus::Arrived, AgentStatus::Failed, AgentStatus::Left,
                         AgentStatus::Deadlocked, AgentStatus::Rejected})
    if (name == toString(st)) return st;
  return std::nullopt;
}

const char* toString(EventKind kind) {
  switch (kind) {
    case EventKind::Absent: return "absent";
    case EventKind::Admit: return "admit";
    case EventKind::Reject: return "reject";
    case EventKind::Contact: return "contact";
    case EventKind::Stall: return "stall";
    case EventKind::Unstall: return "unstall";
    case EventKind::Deadlock: return "deadlock";
    case EventKind::Arrive: return "arrive";
    case EventKind::Restore: return "restore";
    case EventKind::Fail: return "fail";
    case EventKind::Leave: return "leave";
    case EventKind::Freeze: return "freeze";
    case EventKind::Join: return "join";
    case EventKind::Resume: return "resume";
    case EventKind::Rematch: return "rematch";
    case EventKind::Lapse: return "lapse";
    case EventKind::AnnounceRejected: return "announce_rejected";
    case EventKind::AnnounceWaiting: return "announce_waiting";
    case EventKind::IncompatibleQos: return "incompatible_qos";
    case EventKind::CommandRejected: return "command_rejected";
  }
  return "unknown";
}

WorldModel::WorldModel(const Scenario& scenario, ProximityEngine* proximity)
    : scenario_(scenario), grid_(scenario.obstacles.size()), proximity_(proximity ? proximity : &grid_) {
  scenario_.agents.clear();
}

void WorldModel::emit(int id, EventKind kind, std::string detail) {
  events_.push_back({step_, time_, id, std::move(kind), std::move(detail)});
}

std::vector<Event> WorldModel::takeEvents() {
  std::vector<Event> out;
  out.swap(events_);
  return out;
}

int WorldModel::addAgent(const AgentParams& params, std::string* reason, Admissions update) {
  std::string why;
  for (const AgentRecord& a : agents_)
    if (a.params.id == params.id && a.present()) why = "duplicate id " + std::to_string(params.id);
  for (int k = 0; why.empty() && k < scenario_.dimension; ++k)
    if (params.start[k] < scenario_.workspace_min[k] || params.start[k] > scenario_.workspace_max[k])
      why = "start is outside the workspace";
  const bool disc = params.shape.kind == ShapeKind::Disc;
  const Body body = bodyOf(params, params.start);
  for (std::size_t o = 0; why.empty() && o < scenario_.obstacles.size(); ++o)
    if (disc ? ballHitsObstacle(scenario_.obstacles[o], params.start, params.radius)
             : obstacleGap(body, scenario_.obstacles[o]) <= 0.0)
      why = "start overlaps obstacle " + std::to_string(o);
  for (const AgentRecord& a : agents_) {
    if (!why.empty()) break;
    if (!a.present()) continue;
    if (disc && a.params.shape.kind == ShapeKind::Disc ? (a.position - params.start).norm() < a.params.radius + params.radius
                                                       : bodyGap(bodyOf(a.params, a.position, a.motion.heading), body) < 0.0)
      why = "start overlaps agent " + std::to_string(a.params.id);
  }
  AgentRecord rec;
  rec.params = params;
  rec.position = params.start;
  rec.motion = initialMotion(params);
  if (!why.empty()) {
    rec.status = AgentStatus::Rejected;
    agents_.push_back(rec);
    emit(params.id, EventKind::Reject, why);
    if (reason) *reason = why;
    return -1;
  }
  rec.best_distance = distanceToGoal(rec);
  rec.best_time = time_;
  agents_.push_back(rec);
  emit(params.id, EventKind::Admit);
  if (update == Admissions::UpdateNow) updateAdmissions();
  return static_cast<int>(agents_.size() - 1);
}

void WorldModel::updateAdmissions() {
  evaluateContacts();
  updateStatuses();
}

void WorldModel::bodies(std::vector<Body>& out, std::vector<int>& slots,
                        const std::vector<Vec3>* positions_by_slot) const {
  slots.clear();
  for (std::size_t s = 0; s < agents_.size(); ++s)
    if (agents_[s].present()) slots.push_back(static_cast<int>(s));
  out.resize(slots.size());
  parallelIfMany(parallel_, slots.size(), kManyLightItems, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      const std::size_t s = static_cast<std::size_t>(slots[k]);
      const AgentRecord& a = agents_[s];
      // Agents that map what they see (harmonic PRF, unknown map) also get samples of the boundary in their ring.
      const bool maps = a.moving() && mapsWhatItSenses(a.params);
      Body& b = out[k] = bodyOf(a.params, positions_by_slot ? (*positions_by_slot)[s] : a.position, a.motion.heading);
      b.sensing_range = a.moving() ? a.params.sensing_range : 0.0;
      b.surface_spacing = maps ? 0.5 * a.params.purpose.cell : 0.0;
      b.stopping_distance = a.moving() ? stoppingDistance(a.params, a.motion, scenario_.run.dt) : 0.0;
    }
  });
}

void WorldModel::senseAll(std::vector<Sensing>& by_slot, const std::vector<Vec3>* positions_by_slot) const {
  Candidates& c = last_candidates_;
  bodies(c.bodies, c.slots, positions_by_slot);
  proximity_->query(c.bodies, c.answer);
  last_candidates_valid_ = true;
  // Into the caller's lists, which keep their storage from step to step when the caller keeps them.
  by_slot.resize(agents_.size());
  for (std::size_t s = 0, k = 0; s < by_slot.size(); ++s) {  // the slots of absent agents; the others are filled
    if (k < c.slots.size() && static_cast<std::size_t>(c.slots[k]) == s) {
      ++k;
      continue;
    }
    by_slot[s].neighbours.clear();
    by_slot[s].boundary.clear();
    by_slot[s].surface.clear();
    by_slot[s].contacts.clear();
  }
  senseFromCandidates(c.bodies, c.answer, scenario_.obstacles, by_slot, scenario_.dimension, parallel_, &c.slots);
}

void WorldModel::holdStill(int slot) {
  AgentRecord& a = agents_.at(slot);
  const double heading = a.motion.heading;
  a.motion = MotionState{};
  a.motion.heading = heading;
}

void WorldModel::step(const std::vector<Vec3>& command_by_slot, double dt) {
  const double min_speed = scenario_.run.curvature_min_speed;
  parallelIfMany(parallel_, agents_.size(), kManyLightItems, [&](std::size_t begin, std::size_t end) {
    for (std::size_t s = begin; s < end; ++s) {
      AgentRecord& a = agents_[s];
      if (!a.moving() || s >= command_by_slot.size()) continue;
      const Vec3 dx = advance(a.params, command_by_slot[s], dt, a.position, a.motion);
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
    }
  });
  ++step_;
  time_ = static_cast<double>(step_) * dt;
  evaluateContacts();
  updateStatuses();
  confirmRepeats();
}

void WorldModel::evaluateContacts() {
  std::vector<Body>& b = contact_bodies_;
  std::vector<int>& slots = contact_slots_;
  bodies(b, slots);
  // Contacts are measured on the bodies' true outlines, which the broadphase reach (radius + range) always covers.
  std::set<std::pair<int, int>> now;
  const auto contact = [&](int slot, int other, const std::string& what, double depth) {
    const std::pair<int, int> key{agents_[slot].params.id, other};
    now.insert(key);
    if (!contacts_.count(key)) emit(key.first, EventKind::Contact, what + ", overlap " + std::to_string(depth) + " m");
  };
  const Candidates& last = last_candidates_;
  bool reuse = last_candidates_valid_ && last.slots == slots;
  for (std::size_t k = 0; reuse && k < b.size(); ++k)
    reuse = (b[k].position - last.bodies[k].position).norm() <= last.bodies[k].sensing_range;
  if (!reuse) proximity_->query(b, contact_answer_);
  const ProximityAnswer& candidates = reuse ? last.answer : contact_answer_;
  // The gaps first, on the executor; the contacts' events, in order, only when some gap is negative.
  const auto separation = [&](std::size_t p) {
    const auto [i, j] = candidates.pairs[p];
    return bodyGap(b[i], b[j]);
  };
  const Gaps pairs = gapsOver(parallel_, candidates.pairs.size(),
                              [&](std::size_t p, Gaps& gaps) { gaps.add(separation(p)); });
  min_separation_ = std::min(min_separation_, pairs.least);
  overlaps_ += pairs.negative;
  for (std::size_t p = 0; pairs.negative > 0 && p < candidates.pairs.size(); ++p) {
    const double sep = separation(p);
    if (sep >= 0.0) continue;
    const auto [i, j] = candidates.pairs[p];
    const int a = agents_[slots[i]].params.id, c = agents_[slots[j]].params.id;
    contact(slots[i], c, "agent " + std::to_string(c), -sep);
    contact(slots[j], a, "agent " + std::to_string(a), -sep);
  }
  // Each obstacle within reach of body k; out of reach, every engine may leave it out.
  const auto clearances = [&](std::size_t k, const auto& take) {
    for (int o : candidates.obstacles[k]) {
      const double clearance = obstacleGap(b[k], scenario_.obstacles[o]);
      if (clearance < b[k].sensing_range) take(o, clearance);
    }
  };
  const Gaps walls = gapsOver(parallel_, b.size(), [&](std::size_t k, Gaps& gaps) {
    clearances(k, [&](int, double clearance) { gaps.add(clearance); });
  });
  min_obstacle_clearance_ = std::min(min_obstacle_clearance_, walls.least);
  obstacle_overlaps_ += walls.negative;
  for (std::size_t k = 0; walls.negative > 0 && k < b.size(); ++k)
    clearances(k, [&](int o, double clearance) {
      if (clearance < 0.0) contact(slots[k], -1 - o, "obstacle " + std::to_string(o), -clearance);
    });
  contacts_.swap(now);
  last_candidates_valid_ = false;
}

double WorldModel::distanceToGoal(const AgentRecord& a) const {
  return goalDistance(a.params.goal, finishDirection(a.params), a.position);
}

std::string WorldModel::goalCovered(const AgentRecord& a) const {
  if (finishDirection(a.params) != Vec3::Zero()) return {};  // a finish plane is never covered
  const double tolerance = scenario_.run.arrival_tolerance;
  for (const AgentRecord& b : agents_) {
    if (!b.frozen || !b.present()) continue;
    const bool discs = a.params.shape.kind == ShapeKind::Disc && b.params.shape.kind == ShapeKind::Disc;
    // A unicycle may reach its goal facing any way: it is covered only where even the disc inside its shape at
    // every heading (of its contact radius) overlaps.
    Body arriving = bodyOf(a.params, a.params.goal);
    if (a.params.dynamics.kind == DynamicsKind::Unicycle) {
      arriving.shape = nullptr;
      arriving.radius = contactRadius(a.params.shape, a.params.radius);
    }
    const double room = discs ? (b.position - a.params.goal).norm() - a.params.radius - b.params.radius
                              : bodyGap(arriving, bodyOf(b.params, b.position, b.motion.heading));
    if (room < -tolerance) {
      char text[200];
      std::snprintf(text, sizeof text, "its goal is covered by the body of agent %d at (%.2f, %.2f, %.2f), which never "
                    "moves: it cannot come within %.2f m of it", b.params.id, b.position.x(), b.position.y(),
                    b.position.z(), tolerance);
      return text;
    }
  }
  return {};
}

double WorldModel::period() const {
  const auto same = [&](std::size_t a, std::size_t b) {
    const std::vector<Vec3>& x = history_[a].second;
    const std::vector<Vec3>& y = history_[b].second;
    if (x.size() != y.size()) return false;
    for (std::size_t k = 0; k < x.size(); ++k)
      if ((x[k] - y[k]).norm() > 1e-6) return false;
    return true;
  };
  // The shortest lag over which the whole last stretch of that length repeats the stretch before it.
  const std::size_t n = history_.size();
  for (std::size_t lag = 1; 2 * lag <= n; ++lag) {
    if (!same(n - 1, n - 1 - lag)) continue;
    bool repeats = true;
    double excursion = 0.0;  // how far the state goes within the stretch: a cycle, not a rest
    for (std::size_t j = n - lag; repeats && j < n; ++j) {
      repeats = same(j, j - lag);
      for (std::size_t k = 0; k < history_[j].second.size(); ++k)
        excursion = std::max(excursion, (history_[j].second[k] - history_[n - 1].second[k]).norm());
    }
    if (repeats && excursion >= 1e-3) return history_[n - 1].first - history_[n - 1 - lag].first;
    if (repeats) return 0.0;  // at rest (or creeping): for the stability test, not a cycle
  }
  return 0.0;
}

void WorldModel::setRepeatable(bool repeatable) {
  repeatable_ = repeatable;
  if (!repeatable) history_.clear();
}

void WorldModel::confirmRepeats() {
  constexpr std::size_t kRemembered = 200;  // runs with more driven agents keep no history
  const RunSettings& run = scenario_.run;
  const auto stalled = [](const AgentRecord& a) { return a.stalled && a.status == AgentStatus::Active; };
  if (std::none_of(agents_.begin(), agents_.end(), stalled)) {
    history_.clear();
    return;
  }
  if (time_ >= covered_check_at_) {  // a body killed since the stall began may cover a goal now
    covered_check_at_ = time_ + 0.5 * run.deadlock_window;
    for (AgentRecord& a : agents_)
      if (stalled(a)) confirmCoveredGoal(a);
  }
  if (!repeatable_) {
    history_.clear();
    return;
  }
  std::vector<Vec3> state;
  for (const AgentRecord& a : agents_)
    if (a.moving()) state.push_back(a.position);
  if (state.size() > kRemembered) return;
  history_.emplace_back(time_, std::move(state));
  const std::size_t keep = static_cast<std::size_t>(std::lround(2.0 * run.deadlock_window / run.dt)) + 1;
  while (history_.size() > keep) history_.pop_front();
  if (time_ < repeat_check_at_) return;
  repeat_check_at_ = time_ + 0.5 * run.deadlock_window;
  char text[160] = "";
  // Nothing driven has moved, to the last bit, for a whole window: the step maps the state onto itself, and so
  // it will at every step from here on.
  const std::size_t window = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(run.deadlock_window / run.dt)));
  if (history_.size() > window &&
      std::all_of(history_.end() - static_cast<long>(window) - 1, history_.end(),
                  [&](const auto& h) { return h.second == history_.back().second; })) {
    std::snprintf(text, sizeof text, "a fixed point: no driven agent has moved at all, to the last bit, for %g s",
                  run.deadlock_window);
  } else if (const double t = period(); t > 0.0) {
    // The whole state comes back: the run repeats itself from here on, and every stalled agent with it.
    std::snprintf(text, sizeof text, "a cycle without progress: every driven agent has repeated its last %.3f s, "
                  "within 1 um", t);
  }
  if (text[0] == '\0') return;
  for (AgentRecord& a : agents_) {
    if (!stalled(a)) continue;
    a.status = AgentStatus::Deadlocked;
    emit(a.params.id, EventKind::Deadlock, text);
  }
}

std::string WorldModel::passagesBeside(const AgentRecord& a) const {
  const auto metres = [](double w) {
    char text[32];
    std::snprintf(text, sizeof text, "%.2f m", w);
    return std::string(text);
  };
  const double near = 4.0 * a.params.radius;  // wider gaps are not the question
  std::string out;
  for (const AgentRecord& b : agents_) {
    if (!b.frozen || !b.present()) continue;
    const double apart = (b.position - a.position).norm() - a.params.radius - b.params.radius;
    if (apart >= 2.0 * a.params.radius + a.params.sensing_range) continue;  // not where a's way is
    std::string widths;
    for (std::size_t o = 0; o < scenario_.obstacles.size(); ++o) {
      const double w = nearestBoundary(scenario_.obstacles[o], b.position).signed_distance - b.params.radius;
      if (w < near) widths += (widths.empty() ? " " : ", ") + metres(w) + " to obstacles[" + std::to_string(o) + "]";
    }
    for (const AgentRecord& c : agents_) {
      if (&c == &b || !c.frozen || !c.present()) continue;
      const double w = (c.position - b.position).norm() - b.params.radius - c.params.radius;
      if (w < near) widths += (widths.empty() ? " " : ", ") + metres(w) + " to the body of agent " +
                              std::to_string(c.params.id);
    }
    if (widths.empty()) continue;
    char place[120];
    std::snprintf(place, sizeof place, "; beside the dead body of agent %d at (%.2f, %.2f, %.2f), the free widths are",
                  b.params.id, b.position.x(), b.position.y(), b.position.z());
    out += place + widths + " (it needs " + metres(2.0 * a.params.radius) + ")";
  }
  return out;
}

/// A deadlock verdict that running on disproved: counted, and reported as such. It should never happen.
void WorldModel::withdrawVerdict(AgentRecord& a) {
  ++a.withdrawn_verdicts;
  emit(a.params.id, EventKind::Unstall, kVerdictDidNotHold);
}

void WorldModel::confirmCoveredGoal(AgentRecord& a) {
  const std::string why = goalCovered(a);
  if (why.empty() || a.status != AgentStatus::Active) return;
  a.status = AgentStatus::Deadlocked;
  a.goal_covered = true;
  emit(a.params.id, EventKind::Deadlock, why);
}

void WorldModel::confirmDeadlock(int slot, const std::string& reason) {
  AgentRecord& a = agents_.at(slot);
  if (a.status != AgentStatus::Active) return;
  a.status = AgentStatus::Deadlocked;
  emit(a.params.id, EventKind::Deadlock, reason);
}

void WorldModel::updateStatuses() {
  const RunSettings& run = scenario_.run;
  for (AgentRecord& a : agents_) {
    if (!a.moving()) continue;
    const double d = distanceToGoal(a);
    const AgentStatus before = a.status;
    if (d <= run.arrival_tolerance) {
      if (before != AgentStatus::Arrived) {
        if (before == AgentStatus::Deadlocked) withdrawVerdict(a);
        a.status = AgentStatus::Arrived;
        a.arrival_time = time_;
        a.stalled = false;
        emit(a.params.id, EventKind::Arrive);
      }
      continue;
    }
    if (before == AgentStatus::Arrived) {  // pushed out of its goal zone: progress is measured afresh
      a.status = AgentStatus::Active;
      a.best_distance = d;
      a.best_time = time_;
      a.arrival_time = std::numeric_limits<double>::quiet_NaN();
    }
    if (d < a.best_distance - run.deadlock_min_progress) {
      a.best_distance = d;
      a.best_time = time_;
      if (a.stalled && !a.goal_covered) {
        a.stalled = false;
        if (a.status == AgentStatus::Deadlocked) withdrawVerdict(a);
        else emit(a.params.id, EventKind::Unstall, "moving again");
        a.status = AgentStatus::Active;
      }
    }
    if (!a.stalled && time_ - a.best_time >= run.deadlock_window) {
      a.stalled = true;
      char text[200];
      std::snprintf(text, sizeof text, "no progress of %g m in %g s, %.3f m from the goal", run.deadlock_min_progress,
                    run.deadlock_window, d);
      emit(a.params.id, EventKind::Stall, text + passagesBeside(a));
      confirmCoveredGoal(a);
    }
  }
}

int WorldModel::restoreAgent(const AgentParams& params, const Vec3& position, AgentStatus status, bool frozen,
                             double arrival_time, double path_length, double max_curvature) {
  AgentRecord rec;
  rec.params = params;
  rec.position = position;
  rec.motion = initialMotion(params);
  rec.status = status;
  rec.frozen = frozen;
  rec.arrival_time = arrival_time;
  rec.path_length = path_length;
  rec.max_curvature = max_curvature;
  rec.best_distance = distanceToGoal(rec);
  rec.best_time = time_;
  agents_.push_back(rec);
  emit(params.id, EventKind::Restore, toString(status));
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
  holdStill(slot);
  emit(a.params.id, EventKind::Fail, detail);
}

void WorldModel::markLeft(int slot, const std::string& detail) {
  AgentRecord& a = agents_.at(slot);
  a.status = AgentStatus::Left;
  emit(a.params.id, EventKind::Leave, detail);
}

bool WorldModel::settled() const {
  for (const AgentRecord& a : agents_)
    if (a.status == AgentStatus::Active) return false;
  return true;
}

}  // namespace swirl
