// The HTTP face of the service (over web/http.hpp): a JSON API over the orchestrator's store and
// pages for a person, bound to 127.0.0.1 by default. Reading is open; every request that writes
// needs the bearer token created at first start in STATE/api-token (mode 0600). Request bodies
// and sweeps are size-limited; bad requests get a 4xx whose message names the field, and a
// refused request changes nothing stored. The routes are listed in docs/openapi.json, which the
// server also serves at /api/v1/openapi.json.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "http.hpp"

namespace settler::web {

struct WebOptions {
  std::filesystem::path state;
  std::string host = "127.0.0.1";
  int port = 8080;  // 0: any free port (see WebServer::port)
  std::size_t max_body_bytes = 1 << 20;
  std::size_t max_sweep_jobs = 10000;
  HttpLimits limits;  // connections, streams, timeouts (max_body_bytes above wins)
  // The daemon's own report for GET /api/v1/health: {"storage_problem", "since", "claiming"}.
  std::function<nlohmann::json()> daemon_health;
};

// The token in STATE/api-token, created (random, mode 0600) if missing.
std::string ensure_token(const std::filesystem::path& state);

class WebServer {
 public:
  explicit WebServer(WebOptions o);
  ~WebServer();

  // Binds and serves in a background thread; throws std::runtime_error naming host:port if it
  // cannot bind.
  void start();
  void stop();
  int port() const { return port_; }
  const std::string& token() const { return token_; }

 private:
  void routes();
  WebOptions o_;
  std::string token_;
  int port_ = 0;
  std::unique_ptr<HttpServer> http_;
};

}  // namespace settler::web
