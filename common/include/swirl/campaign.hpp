#pragma once
// A campaign: many seeded scenes, drawn over every generator kind, sizes, radii, time steps and fault schedules,
// each run in-process and judged on swirl's three promises: no overlap, the living get past the dead, and
// deadlock verdicts that a longer run does not disprove (docs/guarantees.md). One scene is one pure computation;
// the caller runs scenes in parallel.

#include "swirl/faults.hpp"
#include "swirl/generators.hpp"

#include <string>
#include <vector>

namespace swirl {

/// One scene of a campaign, as drawn from the campaign's seed and the scene's index.
struct CampaignScene {
  int index = 0;
  unsigned seed = 0;          ///< the generator's seed
  GeneratorOptions generator;
  std::vector<std::pair<FaultKind, std::string>> faults;  ///< as the fault flags spell them, e.g. {Kill, "3@4.5"}
};

/// What one scene showed.
struct SceneOutcome {
  CampaignScene scene;
  std::string error;                    ///< non-empty: the scene could not be made or run (then nothing below)
  int agents = 0;                       ///< admitted
  long steps = 0;
  double time = 0.0;                    ///< [s]
  long agent_overlap_pair_steps = 0;
  long obstacle_overlap_agent_steps = 0;
  double min_separation = 0.0;          ///< [m]
  int survivors = 0;                    ///< admitted, and neither killed nor gone
  int survivors_arrived = 0;
  int survivors_blocked = 0;            ///< deadlocked because no way exists: a frozen body covers the goal
  int survivors_unfinished = 0;         ///< neither arrived nor deadlocked when the run ended
  int deadlock_verdicts = 0;            ///< survivors called deadlocked, for any reason
  int false_deadlock_verdicts = 0;      ///< of those, freed when the scene runs on with a tenfold window
  double longest_stall_s = 0.0;         ///< the longest time an agent went without progress before it arrived
  std::vector<std::string> verdicts;    ///< "id: reason" for each deadlock verdict
  double seconds = 0.0;                 ///< wall time of the scene, reruns included (set by the caller)
};

/// The scene with this index in the campaign of `seed`: the kind uniform over generatorKinds(); N log-uniform from
/// 4 to `max_agents` (4 to 8 for the kinds with a harmonic field, which solve a map per agent); radius 0.3 to
/// 1 m; delta 0.5 to 1.5 m; dt log-uniform from 0.01 to 0.25 s; kills of 0 to 3 agents and, in 3 scenes of 10, a
/// freeze, at times in the first 30 s. The motion model is drawn uniformly from `models` (of motionModels()), with
/// random limits for a robot (docs/guarantees.md); with the single integrator alone nothing more is drawn, so the
/// other draws of a scene do not depend on the models asked for. Then the body shape is drawn from `shapes` (of bodyShapes()), with an
/// aspect of 0.3 to 0.9; a unicycle's stays a disc, and with the disc alone nothing more is drawn. The same seed,
/// index, models and shapes give the same scene.
CampaignScene drawScene(unsigned seed, int index, int max_agents,
                        const std::vector<std::string>& models = {"single_integrator"},
                        const std::vector<std::string>& shapes = {"disc"});

/// Makes the scene and runs it; for every deadlock verdict, runs it on again with the window ten times as long.
SceneOutcome runScene(const CampaignScene& scene);

}  // namespace swirl
