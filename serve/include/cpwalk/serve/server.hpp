#pragma once
/// @file
/// @brief The network side of `cpwalk serve` and `cpwalk view` (docs/serve.md): one thread runs
/// an HTTP server for the page (files under the web root and three.js, nothing outside them) and
/// a WebSocket at /ws for the state stream and the clients' messages (Boost.Beast).

#include <memory>
#include <string>

#include "cpwalk/serve/protocol.hpp"
#include "cpwalk/serve/sim_loop.hpp"

namespace cpwalk::serve {

/// @brief Where to listen, what to serve, the limits of the messages.
struct ServerOptions {
  std::string host = "127.0.0.1";  ///< address to bind (loopback unless told otherwise)
  int port = 8080;                 ///< TCP port (0: any free port, see Server::port())
  std::string web_root;            ///< the page: serve/web/
  std::string three_root = "/usr/share/javascript/three";  ///< Debian's libjs-three, as /three/
  std::string replay_dir;   ///< `cpwalk view`: the run directory, served as /run/ (no simulation)
  ProtocolLimits limits;    ///< message bounds and the controller's velocity limits
  double stream_hz = 50.0;  ///< state messages per second to each client
  double driver_hold_s = 1.0;  ///< s: another client may take the commands after this silence
  int max_clients = 16;        ///< connections beyond are refused
};

/// @brief The HTTP + WebSocket server (see the file comment).
class Server {
 public:
  /// @brief Binds (throws std::runtime_error naming the address on failure). `loop` is the
  /// simulation (started by the caller), nullptr for a replay.
  Server(const ServerOptions& options, SimLoop* loop);
  ~Server();
  /// @brief The port bound.
  int port() const;
  /// @brief Serves until stop() or SIGINT/SIGTERM.
  void run();
  /// @brief Stops run() (any thread).
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// @brief The file under `root` that the URL path `target` names, or "" when it names none or
/// one outside `root` ("..", an encoded or odd character, a symbolic link that leads out).
/// `target` "/" gives root/index.html. Pure; unit-tested.
std::string resolve_static_path(const std::string& root, std::string_view target);

}  // namespace cpwalk::serve
