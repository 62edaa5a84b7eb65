#pragma once
// The in-process simulator: every agent's controller called directly, on the shared WorldModel.

#include "swirl/faults.hpp"
#include "swirl/parallel.hpp"
#include "swirl/planner.hpp"
#include "swirl/agent_memory.hpp"
#include "swirl/world_model.hpp"

#include <memory>

#include <vector>

namespace swirl {

/// Receives each recorded step. Row k holds the state at t_k and the command computed there.
class StepObserver {
 public:
  virtual ~StepObserver() = default;
  virtual void onStep(const WorldModel& world, const std::vector<Command>& commands_by_slot) = 0;
  virtual void onEvents(const std::vector<Event>& events) = 0;
};

class Simulator {
 public:
  /// Admits every agent of the scenario in file order.
  explicit Simulator(const Scenario& scenario);

  WorldModel& world() { return world_; }
  const WorldModel& world() const { return world_; }

  /// u_i of every moving agent at the current state, by slot. Agents with a harmonic PRF first add what their
  /// ring sees to their map (and re-plan if it is new).
  void commands(std::vector<Command>& by_slot);

  /// One step of run.dt with run.integrator. `first_stage`, if given, is the command at the current state.
  void step(const std::vector<Command>* first_stage = nullptr);

  /// Steps until every agent is settled or run.duration is reached, reporting to `observer` if not null.
  /// Scheduled faults are applied at the first step at or after their times.
  void run(StepObserver* observer);

  /// Spreads each step's per-agent work (the controllers, their memories and maps) with `parallel`. The run is
  /// the same, to the last bit, whatever the executor.
  void setParallel(ParallelFor parallel) {
    world_.setParallel(parallel);
    parallel_ = std::move(parallel);
  }

  /// Faults for run() to apply (checkFaults() should have passed them).
  void schedule(std::vector<ScheduledFault> faults);
  /// Applies the scheduled faults whose time has come.
  void applyDueFaults();

 private:
  int slotOf(int id) const;  ///< the slot of the present agent with this id, or -1
  /// Confirms the stalls that are stable equilibria (docs/design.md, "Deadlock verdicts"), every half window.
  /// (Fixed points and cycles are the world model's.)
  void confirmStalls();
  /// The moving agents that hold `slot` where it is: it and every moving agent within the ring of one of them,
  /// transitively.
  std::vector<std::size_t> clusterOf(std::size_t slot) const;
  /// The spectral radius of the Euler step's Jacobian over the cluster's positions, by central differences: below
  /// 1, every small displacement of the cluster dies out.
  double stepGrowth(const std::vector<std::size_t>& cluster) const;
  bool held(std::size_t slot) const { return slot < held_until_.size() && world_.time() < held_until_[slot]; }
  void admit(const AgentParams& a, Admissions update);

  void evaluate(const std::vector<Vec3>* positions_by_slot, std::vector<Command>& out) const;

  WorldModel world_;
  std::vector<std::unique_ptr<HarmonicPlanner>> planners_;  ///< by slot; null for the other PRF kinds
  std::vector<AgentMemory> memories_;  ///< by slot: what each agent keeps from its own samples
  std::vector<Sensing> sensing_;                ///< by slot, kept for its storage: a warm step allocates little
  mutable std::vector<Sensing> stage_sensing_;  ///< the same for RK4's stages
  std::vector<ScheduledFault> pending_;  ///< by time
  std::vector<double> held_until_;       ///< by slot: a frozen agent holds still until then [s]
  std::vector<Vec3> next_actuation_;     ///< the step's commands (Command::actuation), kept for their storage
  std::vector<Command> own_first_stage_;  ///< step()'s commands when it is given none, kept for their storage
  double next_check_ = 0.0;              ///< when confirmStalls() looks again [s]
  ParallelFor parallel_ = serialFor;
};

}  // namespace swirl
