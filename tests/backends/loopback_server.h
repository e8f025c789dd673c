#pragma once
// An httplib::Server on 127.0.0.1 in a thread for the protocol tests: any port (or a given one,
// to restart a "dead" server where the client expects it), every request recorded, stopped in
// the destructor. Nothing but loopback.
#include <httplib.h>

#include <chrono>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace a3syn::test {

struct RecordedRequest {
  std::string method;
  std::string path;  //!< without the query
  std::string body;
  httplib::Headers headers;
  httplib::Params params;
  httplib::MultipartFormDataMap files;
};

class LoopbackServer {
 public:
  httplib::Server server;

  //! Handlers that record their request before answering; register, then start().
  void get(const std::string& pattern, httplib::Server::Handler handler) {
    server.Get(pattern, wrap(std::move(handler)));
  }
  void post(const std::string& pattern, httplib::Server::Handler handler) {
    server.Post(pattern, wrap(std::move(handler)));
  }

  void start(int port = 0) {
    // A handler that throws is a broken fake: answer 599 with the reason, so the test shows it.
    server.set_exception_handler(
        [](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
          res.status = 599;
          try {
            std::rethrow_exception(ep);
          } catch (const std::exception& e) {
            res.set_content(std::string("fake server threw: ") + e.what(), "text/plain");
          }
        });
    port_ = port == 0 ? server.bind_to_any_port("127.0.0.1") : port;
    if (port != 0 && !server.bind_to_port("127.0.0.1", port))
      throw std::runtime_error("cannot bind 127.0.0.1:" + std::to_string(port));
    if (port_ <= 0) throw std::runtime_error("cannot bind 127.0.0.1");
    thread_ = std::thread([this] { server.listen_after_bind(); });
    for (int i = 0; i < 500 && !server.is_running(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  void stop() {
    if (thread_.joinable()) {
      server.stop();
      thread_.join();
    }
  }
  ~LoopbackServer() { stop(); }

  int port() const { return port_; }
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_); }
  std::vector<RecordedRequest> requests() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return requests_;
  }
  //! Recorded requests to `path` (exact) or, with prefix, starting with it.
  std::vector<RecordedRequest> requests_to(const std::string& path, bool prefix = false) const {
    std::vector<RecordedRequest> out;
    for (const RecordedRequest& r : requests())
      if (prefix ? r.path.rfind(path, 0) == 0 : r.path == path) out.push_back(r);
    return out;
  }

 private:
  httplib::Server::Handler wrap(httplib::Server::Handler handler) {
    return [this, handler](const httplib::Request& req, httplib::Response& res) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        requests_.push_back({req.method, req.path, req.body, req.headers, req.params, req.files});
      }
      handler(req, res);
    };
  }

  int port_ = 0;
  std::thread thread_;
  mutable std::mutex mutex_;
  std::vector<RecordedRequest> requests_;
};

//! A port with nothing listening: bound by a server that is then stopped.
inline int closed_port() {
  LoopbackServer s;
  s.start();
  s.stop();
  return s.port();
}

}  // namespace a3syn::test
