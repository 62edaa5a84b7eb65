#pragma once
// The live view: while a run goes on, a page on http://127.0.0.1:PORT/ shows the agents moving
// (docs/recording.md). The world hands it JSON snapshots; an HTTP server thread serves the page, /scene and
// /state. Nothing here touches the world model.

#include <memory>
#include <string>

namespace swirl {

class LiveView {
 public:
  /// Starts serving on `bind`:`port`; throws std::runtime_error naming the address if it cannot listen.
  LiveView(const std::string& bind, int port, std::string scene_json);
  ~LiveView();
  LiveView(const LiveView&) = delete;
  LiveView& operator=(const LiveView&) = delete;

  /// Replaces the state that GET /state returns.
  void publish(std::string state_json);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swirl
