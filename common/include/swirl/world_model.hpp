#pragma once
// The ground truth of a run: bodies, first-order integration (eq. 7: x' = u), contacts, statuses and the
// per-agent measures. swirl_sim and swirl_world share it, which is why a lockstep run can match the
// in-process run step for step. Time is passed in; nothing here reads a clock.

#include "swirl/dynamics.hpp"
#include "swirl/scenario.hpp"
#include "swirl/sensing.hpp"

#include <deque>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace swirl {

enum class AgentStatus { Active, Arrived, Failed, Left, Deadlocked, Rejected };
const char* toString(AgentStatus status);
/// The status of that name (as toString gives it), or nullopt.
std::optional<AgentStatus> statusNamed(const std::string& name);

/// What happened to an agent. toString gives the name events.csv and the wire use.
enum class EventKind {
  Join,              ///< its announcement came (world)
  Absent,            ///< listed, but it did not announce itself before the run started (world)
  Admit,             ///< it is in the run
  Reject,            ///< refused: a start that overlaps, outside the workspace, a duplicate id, ...
  AnnounceRejected,  ///< an announcement the world cannot take (invalid, or from another identity)
  AnnounceWaiting,   ///< an announcement whose writer discovery has not reported yet
  Contact,           ///< two bodies, or a body and an obstacle, touch
  Stall,             ///< no progress for the deadlock window
  Unstall,           ///< moving again
  Deadlock,          ///< a verdict, with its reason
  Arrive,
  Fail,              ///< killed, frozen, or lost
  Freeze,            ///< held still for a while (a fault)
  Leave,
  Restore,           ///< put back by a resumed run
  Resume,            ///< the run resumes from its record
  Rematch,           ///< the world re-made a silent agent's sensing writer
  Lapse,             ///< liveliness lost before the first answer: a grace starts
  IncompatibleQos,   ///< a writer that cannot match the world's reader
  CommandRejected,   ///< a command the world refused
};
const char* toString(EventKind kind);

/// Something that happened to one agent: join, admit, reject, leave, fail, arrive, stall, unstall, deadlock.
struct Event {
  long step;
  double time;  ///< [s]
  int id;
  EventKind kind;
  std::string detail;
};

struct AgentRecord {
  AgentParams params;
  Vec3 position = Vec3::Zero();
  MotionState motion;  ///< velocity, heading and turn rate, for the models that carry them (dynamics.hpp)
  AgentStatus status = AgentStatus::Active;
  bool frozen = false;  ///< a failed body left in place: it is sensed and collided with, but never moves
  double arrival_time = std::numeric_limits<double>::quiet_NaN();  ///< when it last entered its goal zone [s]
  double path_length = 0.0;    ///< [m]
  double max_curvature = 0.0;  ///< max of d(tangent)/ds over the path, above the speed threshold [1/m]

  // Progress bookkeeping for the deadlock detector.
  double best_distance = std::numeric_limits<double>::infinity();
  double best_time = 0.0;
  /// No progress for run.deadlock_window: a stall, which keeps the run going until it ends, is shown to be a
  /// deadlock (status Deadlocked, with the reason) or ends in progress.
  bool stalled = false;
  /// Deadlocked because a frozen body covers its goal: it may still come closer, but it can never arrive.
  bool goal_covered = false;
  int withdrawn_verdicts = 0;  ///< deadlock verdicts on it that the run disproved (it moved on, or arrived)
  Vec3 last_step = Vec3::Zero();
  bool has_last_step = false;

  /// In the workspace as a body (sensed, collided with).
  bool present() const {
    return status != AgentStatus::Left && status != AgentStatus::Rejected && (status != AgentStatus::Failed || frozen);
  }
  /// Driven by a controller.
  bool moving() const { return present() && !frozen && status != AgentStatus::Failed; }
};

/// When an admission's contacts and statuses are brought up to date: at once, or by one updateAdmissions() after a
/// batch (admitting N agents then costs one broadphase query instead of N).
enum class Admissions { UpdateNow, Batched };

class WorldModel {
 public:
  /// `proximity`, if given, answers the broadphase (it must outlive the model); else a GridProximity does.
  explicit WorldModel(const Scenario& scenario, ProximityEngine* proximity = nullptr);

  /// Admits an agent if its start is inside the workspace and free of obstacles and bodies.
  /// Returns its slot, or -1 with `reason` set; a refused agent is recorded as rejected.
  int addAgent(const AgentParams& params, std::string* reason = nullptr, Admissions update = Admissions::UpdateNow);
  /// Contacts and statuses after addAgent(..., Admissions::Batched) calls.
  void updateAdmissions();

  /// The bodies present now, and the slot each came from. `positions_by_slot`, when given, replaces the
  /// recorded positions (the intermediate stages of RK4).
  void bodies(std::vector<Body>& out, std::vector<int>& slots, const std::vector<Vec3>* positions_by_slot = nullptr) const;

  /// Ring sensing for every present agent, by slot (empty for the others), at the recorded positions or at
  /// `positions_by_slot`.
  void senseAll(std::vector<Sensing>& by_slot, const std::vector<Vec3>* positions_by_slot = nullptr) const;

  /// Spreads the per-agent parts of sensing and of the step with `parallel`; any executor gives the same bits.
  void setParallel(ParallelFor parallel) {
    if (proximity_) proximity_->setParallel(parallel);
    parallel_ = std::move(parallel);
  }

  /// Advances by dt with the given command per slot (Command::actuation: for a single integrator the velocity,
  /// x += u dt as in eq. 7; ignored for non-moving agents), then updates contacts, statuses and measures, and time.
  void step(const std::vector<Vec3>& command_by_slot, double dt);

  /// Brings an agent's velocity and turn rate to zero at once (a body held still, or killed); its heading stays.
  void holdStill(int slot);

  /// Puts back an agent as a resumed run recorded it: at `position`, with its status and measures, and without the
  /// admission checks (it was admitted before). Returns its slot.
  /// `frozen`: a failed body left in place.
  int restoreAgent(const AgentParams& params, const Vec3& position, AgentStatus status, bool frozen,
                   double arrival_time, double path_length, double max_curvature);
  /// Continues a run from a recorded step: the step index, the time and the run's measures so far.
  void resumeAt(long step, double time, double min_separation, long overlaps, double min_obstacle_clearance,
                long obstacle_overlaps);

  /// Whether the run is a deterministic map from one step's state to the next, as in-process and in lockstep with
  /// every answer in: only then do a fixed point and a repeating cycle show a deadlock. Default true.
  void setRepeatable(bool repeatable);

  /// Calls a stalled agent deadlocked, for `reason`: something shown to hold it for good (a stable equilibrium,
  /// a goal covered by a body that never moves). Its status becomes Deadlocked and the event says why.
  void confirmDeadlock(int slot, const std::string& reason);

  /// Marks an agent failed (kept as a frozen body when `freeze`) or gone; records the event.
  void markFailed(int slot, bool freeze, const std::string& detail);
  void markLeft(int slot, const std::string& detail);

  /// Records an event from outside the model (a join, a refused command).
  void note(int id, EventKind kind, std::string detail = {}) { emit(id, kind, std::move(detail)); }

  /// True when every agent is settled: arrived, deadlocked, failed, left or rejected.
  bool settled() const;

  const std::vector<AgentRecord>& agents() const { return agents_; }
  const Scenario& scenario() const { return scenario_; }
  long stepIndex() const { return step_; }
  double time() const { return time_; }

  /// Events since the last call.
  std::vector<Event> takeEvents();

  double minSeparation() const { return min_separation_; }  ///< min over pairs and steps of |xi-xj| - rho_i - rho_j
  long overlaps() const { return overlaps_; }                ///< pair-steps with an overlap
  /// min over agents, obstacles and steps of the surface-to-boundary gap, counted while within the agent's ring.
  double minObstacleClearance() const { return min_obstacle_clearance_; }
  long obstacleOverlaps() const { return obstacle_overlaps_; }  ///< agent-obstacle pair-steps with an overlap

 private:
  /// The broadphase answer of the last senseAll. The contact pass that follows reuses it when no body has moved
  /// farther than its sensing range since: a pair of discs that touch now was then closer than the sum of their
  /// reaches, so it is among these candidates (and likewise for obstacles). One query per step instead of two.
  struct Candidates {
    std::vector<int> slots;
    std::vector<Body> bodies;  ///< as they were then; sensing_range is how far each may move before a re-query
    ProximityAnswer answer;
  };
  mutable Candidates last_candidates_;  ///< kept for its storage
  mutable bool last_candidates_valid_ = false;
  std::vector<Body> contact_bodies_;
  std::vector<int> contact_slots_;
  ProximityAnswer contact_answer_;
  ParallelFor parallel_ = serialFor;

  void evaluateContacts();
  void updateStatuses();
  double distanceToGoal(const AgentRecord& a) const;
  /// Why `a` can never arrive, from the ground truth alone, or empty: a frozen body covers its goal, so that its
  /// centre cannot come within run.arrival_tolerance of it without an overlap.
  std::string goalCovered(const AgentRecord& a) const;
  /// Records the state while an agent is stalled and, every half window, confirms the stalls of a fixed point or a
  /// cycle (docs/design.md, "Deadlock verdicts").
  void confirmRepeats();
  /// The shortest T for which the whole last T of the history repeats the T before it, within 1 um for every
  /// driven agent, while some agent moves at least 1 mm within it [s]; 0 for none, and for a state at rest.
  double period() const;
  bool repeatable_ = true;
  /// While an agent is stalled: the positions of every driven agent at each step of the last two deadlock
  /// windows, oldest first, with their times [s, m].
  std::deque<std::pair<double, std::vector<Vec3>>> history_;
  double repeat_check_at_ = 0.0;   ///< when confirmRepeats() looks for repeats again [s]
  double covered_check_at_ = 0.0;  ///< and for covered goals [s]
  /// For a stall: the free widths beside each dead (frozen) body within a diameter of `a`'s ring, to the obstacles
  /// and the other dead bodies, those narrower than twice `a`'s diameter, and the width `a` needs; empty for none.
  std::string passagesBeside(const AgentRecord& a) const;
  /// Calls a stalled agent deadlocked when a frozen body covers its goal.
  void confirmCoveredGoal(AgentRecord& a);
  void withdrawVerdict(AgentRecord& a);
  void emit(int id, EventKind kind, std::string detail = {});

  Scenario scenario_;
  GridProximity grid_;
  ProximityEngine* proximity_;
  std::vector<AgentRecord> agents_;
  std::vector<Event> events_;
  long step_ = 0;
  double time_ = 0.0;
  double min_separation_ = std::numeric_limits<double>::infinity();
  long overlaps_ = 0;
  double min_obstacle_clearance_ = std::numeric_limits<double>::infinity();
  long obstacle_overlaps_ = 0;
  /// Contacts in force at the last evaluation, (id, other id) for agents and (id, -1 - obstacle) for obstacles:
  /// each new one is logged as a "contact" event.
  std::set<std::pair<int, int>> contacts_;
};

}  // namespace swirl
