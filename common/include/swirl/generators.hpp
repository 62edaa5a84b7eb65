#pragma once
// Scenario generators: seeded, reproducible scenes written as scenario YAML (docs/scenarios.md). Each places its
// discs on lattices spaced wider than two expanded radii, so starts are free and target zones disjoint (eq. 3), and
// sizes its passages for condition 3 of eq. 23 unless told otherwise.

#include <stdexcept>
#include <string>
#include <vector>

namespace swirl {

struct GeneratorOptions {
  std::string kind = "circle";  ///< one of generatorKinds()
  int agents = 8;               ///< how many discs
  unsigned seed = 1;            ///< the same seed gives the same scene
  double radius = 0.5;          ///< rho_i [m]
  double delta = 0.8;           ///< interaction shell width, also the sensing range [m]
  int cells = 4;                ///< maze: cells per side; rooms: rooms per side
  double passage_scale = 1.2;   ///< corridor, doors and maze cells: width / (2 (rho'_1 + rho'_2)); < 1 breaks eq. 23
  double dt = 0.0;              ///< > 0: run.dt [s]; 0: the scene's own (0.01 s, finer for lanes)
  std::string name;             ///< scenario name; default "<kind>-<agents>-seed<seed>"
  /// Every agent's motion model (docs/scenarios.md, `dynamics`): single_integrator, unicycle (each facing its
  /// goal at the start) or double_integrator, with these limits; 0 for `none`.
  std::string model = "single_integrator";
  double max_acceleration = 0.0;          ///< [m/s^2]
  double max_turn_rate = 0.0;             ///< unicycle [rad/s]
  double max_angular_acceleration = 0.0;  ///< unicycle [rad/s^2]
  bool reverse = false;                   ///< unicycle
  /// Every agent's body (docs/scenarios.md, `shape`): disc, capsule or box, its bounding radius `radius` and its
  /// width over its length `aspect`, in (0, 1); each lies along its way to the goal (or its flow). Not on a unicycle.
  std::string shape = "disc";
  double aspect = 0.5;
};

/// disc, capsule, box.
const std::vector<std::string>& bodyShapes();

/// single_integrator, unicycle, double_integrator.
const std::vector<std::string>& motionModels();

/// Bad generator options: what() names the option and the value.
class GeneratorError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// circle, swaps, crossing, corridor, lanes, maze, rooms.
const std::vector<std::string>& generatorKinds();

/// What each kind makes, one line each, for --help.
std::string generatorHelp();

/// The scene as scenario YAML text. Throws GeneratorError.
std::string generateScenario(const GeneratorOptions& options);

}  // namespace swirl
