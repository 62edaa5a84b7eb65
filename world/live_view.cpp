#include "live_view.hpp"

#include "live_page.hpp"  // kLivePage, generated from live.html

#include <httplib.h>

#include <mutex>
#include <stdexcept>
#include <thread>

namespace swirl {

struct LiveView::Impl {
  httplib::Server server;
  std::thread thread;
  std::mutex mutex;
  std::string scene;
  std::string state = "{}";
};

LiveView::LiveView(const std::string& bind, int port, std::string scene_json) : impl_(std::make_unique<Impl>()) {
  impl_->scene = std::move(scene_json);
  Impl* impl = impl_.get();
  auto no_cache = [](httplib::Response& res) { res.set_header("Cache-Control", "no-store"); };
  impl->server.Get("/", [no_cache](const httplib::Request&, httplib::Response& res) {
    no_cache(res);
    res.set_content(kLivePage, "text/html; charset=utf-8");
  });
  impl->server.Get("/favicon.ico", [](const httplib::Request&, httplib::Response& res) { res.status = 204; });
  impl->server.Get("/scene", [impl, no_cache](const httplib::Request&, httplib::Response& res) {
    no_cache(res);
    res.set_content(impl->scene, "application/json");
  });
  impl->server.Get("/state", [impl, no_cache](const httplib::Request&, httplib::Response& res) {
    std::string body;
    {
      std::lock_guard<std::mutex> lock(impl->mutex);
      body = impl->state;
    }
    no_cache(res);
    res.set_content(body, "application/json");
  });
  if (!impl->server.bind_to_port(bind.c_str(), port))
    throw std::runtime_error("--http: cannot listen on " + bind + ":" + std::to_string(port) + " (in use?)");
  impl->thread = std::thread([impl] { impl->server.listen_after_bind(); });
}

LiveView::~LiveView() {
  impl_->server.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

void LiveView::publish(std::string state_json) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->state = std::move(state_json);
}

}  // namespace swirl
