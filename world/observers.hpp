#pragma once
// What observers see of a world run: the ROS 2 mirror (/swirl/poses, /swirl/markers, docs/ros2.md), the live view
// (docs/recording.md) and the console (events as they happen, a progress line on a terminal). None of them
// changes the run.

#include "live_view.hpp"
#include "steady_clock.hpp"
#include "wire/adapter.hpp"
#include "wire/node.hpp"
#include "world_node.hpp"

#include "swirl/scenario.hpp"
#include "swirl/world_model.hpp"

#include <deque>
#include <memory>
#include <utility>
#include <vector>

namespace swirl {

class Observers {
 public:
  /// Makes the mirror's writers (--ros2) and starts the live view (--http) as `options` ask.
  Observers(const WorldOptions& options, const Scenario& scenario, const WorldModel& model, wire::Node& node);

  /// After a step is chosen: the bodies with the control applied to each, at the mirror's and the view's rates.
  void onStep(const std::vector<Command>& commands) { show(commands, false); }
  /// At the end of the run: the last state, whatever the rates.
  void onEnd(const std::vector<Command>& commands) { show(commands, true); }
  /// New events: into the live view's log, and on the console (all but joins and arrivals).
  void onEvents(const std::vector<Event>& events);
  /// On a terminal, one progress line kept up to date; nothing otherwise (a launcher's log, a pipe).
  void progress();
  /// Ends the progress line, if one was shown.
  void endProgress();

 private:
  void show(const std::vector<Command>& commands, bool last);
  std::vector<wire::MirroredBody> presentBodies(const std::vector<Command>& commands) const;
  void mirror(const std::vector<wire::MirroredBody>& bodies);
  void live(const std::vector<wire::MirroredBody>& bodies, bool last);
  std::string sceneJson() const;

  const WorldOptions& options_;
  const Scenario& scenario_;
  const WorldModel& model_;
  wire::dds::TypeSupport poses_type_, markers_type_;
  wire::dds::DataWriter* poses_writer_ = nullptr;  ///< null unless --ros2
  wire::dds::DataWriter* markers_writer_ = nullptr;
  Clock::time_point next_mirror_ = Clock::now();
  std::unique_ptr<LiveView> live_;  ///< null unless --http
  std::deque<std::pair<long, Event>> live_events_;
  long live_seq_ = 0;
  Clock::time_point next_live_ = Clock::now();
  Clock::time_point next_progress_ = Clock::now();
  const bool on_terminal_;
  bool progress_shown_ = false;
};

}  // namespace swirl
