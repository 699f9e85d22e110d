#include "cpwalk/serve/server.hpp"

#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "cpwalk/serve/messages.hpp"

namespace cpwalk::serve {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
namespace fs = std::filesystem;
using tcp = net::ip::tcp;
using Clock = std::chrono::steady_clock;

namespace {

// Frames beyond this are a protocol violation that closes the connection; between
// kMaxMessageBytes and this, a message is answered with an error.
constexpr std::size_t kMaxFrameBytes = 64 * 1024;
constexpr std::size_t kMaxQueued = 64;  // messages queued for one client, at most

bool safe_segment_chars(std::string_view path) {
  for (char c : path) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '/' || c == '.' || c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

bool has_dot_segment(std::string_view path) {
  std::size_t i = 0;
  while (i <= path.size()) {
    const std::size_t j = std::min(path.find('/', i), path.size());
    const std::string_view seg = path.substr(i, j - i);
    if (!seg.empty() && seg.front() == '.') return true;  // "..", ".", hidden files
    i = j + 1;
  }
  return false;
}

std::string mime_type(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".csv") return "text/csv; charset=utf-8";
  if (ext == ".png") return "image/png";
  if (ext == ".svg") return "image/svg+xml";
  return "application/octet-stream";
}

}  // namespace

std::string resolve_static_path(const std::string& root, std::string_view target) {
  std::string_view path = target.substr(0, target.find('?'));
  if (path.empty() || path.front() != '/' || path.size() > 512) return "";
  if (!safe_segment_chars(path) || has_dot_segment(path)) return "";
  std::error_code ec;
  const fs::path base = fs::canonical(root, ec);
  if (ec) return "";
  std::string rel(path.substr(1));
  if (rel.empty() || rel.back() == '/') rel += "index.html";
  const fs::path file = fs::canonical(base / rel, ec);
  if (ec || !fs::is_regular_file(file, ec)) return "";
  const std::string b = base.string() + "/", f = file.string();
  if (f.compare(0, b.size(), b) != 0) return "";  // a link that leads out of the root
  return f;
}

struct WsSession;

// Everything the network thread owns: sessions, the command driver, the stream timer.
struct Hub {
  ServerOptions opt;
  SimLoop* loop = nullptr;
  std::map<int, std::weak_ptr<WsSession>> sessions;
  int next_id = 1, driver = -1;
  Clock::time_point driver_last{};
  LiveFrame frame;
  LoopStatus status;
  long version = -1;

  void handle(int id, const std::string& text, WsSession& s);
  void command(int id, const ParsedMessage& p, WsSession& s);
  void leave(int id);
  void broadcast(const std::shared_ptr<const std::string>& msg, bool droppable);
  std::string hello(int id) const;
  void update_clients() {
    if (loop) loop->set_clients(static_cast<int>(sessions.size()), driver);
  }
};

struct WsSession : std::enable_shared_from_this<WsSession> {
  websocket::stream<beast::tcp_stream> ws;
  Hub& hub;
  int id = 0;
  beast::flat_buffer buffer;
  std::deque<std::shared_ptr<const std::string>> queue;
  bool open = false, last_droppable = false;

  WsSession(tcp::socket&& socket, Hub& h) : ws(std::move(socket)), hub(h) {}

  void start(http::request<http::string_body> req) {
    ws.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws.read_message_max(kMaxFrameBytes);
    ws.async_accept(req, [self = shared_from_this()](beast::error_code ec) {
      if (ec) return;
      self->open = true;
      self->id = self->hub.next_id++;
      self->hub.sessions[self->id] = self;
      self->hub.update_clients();
      self->send(std::make_shared<const std::string>(self->hub.hello(self->id)), false);
      self->read();
    });
  }
  void read() {
    ws.async_read(buffer, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return self->close();
      const std::string text = beast::buffers_to_string(self->buffer.data());
      self->buffer.consume(self->buffer.size());
      if (!self->ws.got_text())
        self->send(std::make_shared<const std::string>(error_json("expected a text message")),
                   false);
      else
        self->hub.handle(self->id, text, *self);
      self->read();
    });
  }
  // A state message waiting behind the one being written is replaced by a newer one: a slow
  // client gets the latest state, never a backlog of old ones.
  void send(std::shared_ptr<const std::string> msg, bool droppable) {
    if (!open) return;
    if (droppable && queue.size() >= 2 && last_droppable) {
      queue.back() = std::move(msg);
      return;
    }
    if (queue.size() >= kMaxQueued) return;  // a client that reads nothing: drop
    queue.push_back(std::move(msg));
    last_droppable = droppable;
    if (queue.size() == 1) write();
  }
  void write() {
    ws.text(true);
    ws.async_write(net::buffer(*queue.front()),
                   [self = shared_from_this()](beast::error_code ec, std::size_t) {
                     if (ec) return self->close();
                     self->queue.pop_front();
                     if (!self->queue.empty()) self->write();
                   });
  }
  void close() {
    if (!open) return;
    open = false;
    hub.leave(id);
  }
};

std::string Hub::hello(int id) const {
  Scene empty;
  empty.sim = "replay";
  return hello_json(loop ? loop->scene() : empty, opt.limits, id, loop ? "live" : "replay");
}

void Hub::handle(int id, const std::string& text, WsSession& s) {
  const ParsedMessage p = parse_client_message(text, opt.limits);
  auto reply = [&](const std::string& m) { s.send(std::make_shared<const std::string>(m), false); };
  if (!p.ok) return reply(error_json(p.error));
  if (!loop) return reply(error_json("replay: there is no simulation to command", p.message.seq));
  if (p.message.type == MessageType::kCommand) return command(id, p, s);
  if (!loop->submit(p.message)) reply(error_json("busy: too many messages queued", p.message.seq));
}

// Multi-client policy (docs/serve.md): one driver at a time. The client whose command was
// applied last holds the commands until it has sent none for driver_hold_s or disconnects.
void Hub::command(int id, const ParsedMessage& p, WsSession& s) {
  const auto now = Clock::now();
  const auto hold = std::chrono::duration<double>(opt.driver_hold_s);
  if (driver != -1 && driver != id && now - driver_last < hold) {
    s.send(std::make_shared<const std::string>(
               error_json("client " + std::to_string(driver) +
                              " is driving; commands are taken from another "
                              "client after " +
                              std::to_string(opt.driver_hold_s) + " s without any",
                          p.message.seq)),
           false);
    return;
  }
  if (!loop->submit(p.message)) return;
  driver = id;
  driver_last = now;
  update_clients();
}

void Hub::leave(int id) {
  sessions.erase(id);
  if (id == driver && loop) {  // the driver left: the robot stops
    ClientMessage stop;
    stop.type = MessageType::kCommand;
    loop->submit(stop);
    driver = -1;
  }
  update_clients();
}

void Hub::broadcast(const std::shared_ptr<const std::string>& msg, bool droppable) {
  for (auto& [id, w] : sessions)
    if (auto s = w.lock()) s->send(msg, droppable);
}

namespace {

http::response<http::string_body> text_response(http::status st, std::string body,
                                                const std::string& type, unsigned version) {
  http::response<http::string_body> res{st, version};
  res.set(http::field::content_type, type);
  res.set(http::field::cache_control, "no-store");
  res.set("X-Content-Type-Options", "nosniff");
  res.body() = std::move(body);
  res.prepare_payload();
  return res;
}

bool read_file(const std::string& path, std::string& out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  std::ostringstream ss;
  ss << f.rdbuf();
  out = ss.str();
  return true;
}

}  // namespace

struct HttpSession : std::enable_shared_from_this<HttpSession> {
  beast::tcp_stream stream;
  Hub& hub;
  beast::flat_buffer buffer;
  std::optional<http::request_parser<http::string_body>> parser;
  std::shared_ptr<http::response<http::string_body>> res;

  HttpSession(tcp::socket&& s, Hub& h) : stream(std::move(s)), hub(h) {}

  void read() {
    parser.emplace();
    parser->header_limit(8 * 1024);
    parser->body_limit(8 * 1024);
    stream.expires_after(std::chrono::seconds(30));
    http::async_read(stream, buffer, *parser,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) {
                       if (ec) return;
                       self->on_request(self->parser->release());
                     });
  }

  void on_request(http::request<http::string_body> req) {
    if (websocket::is_upgrade(req)) {
      if (req.target() != "/ws" || static_cast<int>(hub.sessions.size()) >= hub.opt.max_clients)
        return reply(text_response(http::status::service_unavailable, "no websocket here\n",
                                   "text/plain", req.version()));
      beast::get_lowest_layer(stream).expires_never();
      std::make_shared<WsSession>(stream.release_socket(), hub)->start(std::move(req));
      return;
    }
    if (req.method() != http::verb::get && req.method() != http::verb::head)
      return reply(text_response(http::status::method_not_allowed, "GET only\n", "text/plain",
                                 req.version()));
    reply(route(std::string(req.target()), req.version()), req.keep_alive());
  }

  http::response<http::string_body> route(const std::string& target, unsigned version) {
    if (target == "/api/state" || target.rfind("/api/state?", 0) == 0) {
      if (!hub.loop)
        return text_response(http::status::not_found, "replay: no state\n", "text/plain", version);
      LiveFrame f;
      LoopStatus s;
      long v;
      hub.loop->snapshot(f, s, v);
      return text_response(http::status::ok, state_json(f, s), "application/json", version);
    }
    std::string file;
    if (target.rfind("/three/", 0) == 0)
      file = resolve_static_path(hub.opt.three_root, target.substr(6));
    else if (target.rfind("/run/", 0) == 0 && !hub.opt.replay_dir.empty())
      file = resolve_static_path(hub.opt.replay_dir, target.substr(4));
    else
      file = resolve_static_path(hub.opt.web_root, target);
    std::string body;
    if (file.empty() || !read_file(file, body))
      return text_response(http::status::not_found, "not found\n", "text/plain", version);
    return text_response(http::status::ok, std::move(body), mime_type(file), version);
  }

  void reply(http::response<http::string_body> r, bool keep_alive = false) {
    r.keep_alive(keep_alive);
    res = std::make_shared<http::response<http::string_body>>(std::move(r));
    http::async_write(stream, *res, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec || !self->res->keep_alive()) {
        beast::error_code ignored;
        self->stream.socket().shutdown(tcp::socket::shutdown_send, ignored);
        return;
      }
      self->read();
    });
  }
};

struct Server::Impl {
  net::io_context io{1};
  tcp::acceptor acceptor{io};
  net::steady_timer timer{io};
  net::signal_set signals{io, SIGINT, SIGTERM};
  Hub hub;

  Impl(const ServerOptions& o, SimLoop* loop) {
    hub.opt = o;
    hub.loop = loop;
    beast::error_code ec;
    const auto address = net::ip::make_address(o.host, ec);
    if (ec) throw std::runtime_error("--host " + o.host + ": not an IP address");
    const tcp::endpoint ep(address, static_cast<unsigned short>(o.port));
    acceptor.open(ep.protocol(), ec);
    if (!ec) acceptor.set_option(net::socket_base::reuse_address(true), ec);
    if (!ec) acceptor.bind(ep, ec);
    if (!ec) acceptor.listen(net::socket_base::max_listen_connections, ec);
    if (ec)
      throw std::runtime_error("cannot listen on " + o.host + ":" + std::to_string(o.port) + ": " +
                               ec.message());
  }

  void accept() {
    acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
      if (ec) return;
      std::make_shared<HttpSession>(std::move(socket), hub)->read();
      accept();
    });
  }

  // The stream: every 1/stream_hz s the latest state (serialized once) to every client, and the
  // loop's events.
  void tick() {
    const auto period = std::chrono::duration<double>(1.0 / hub.opt.stream_hz);
    timer.expires_after(std::chrono::duration_cast<Clock::duration>(period));
    timer.async_wait([this](beast::error_code ec) {
      if (ec) return;
      if (hub.loop && !hub.sessions.empty()) {
        hub.loop->snapshot(hub.frame, hub.status, hub.version);
        hub.broadcast(std::make_shared<const std::string>(state_json(hub.frame, hub.status)), true);
        for (std::string& e : hub.loop->take_events())
          hub.broadcast(std::make_shared<const std::string>(std::move(e)), false);
      }
      tick();
    });
  }
};

Server::Server(const ServerOptions& options, SimLoop* loop)
    : impl_(std::make_unique<Impl>(options, loop)) {}

Server::~Server() = default;

int Server::port() const { return impl_->acceptor.local_endpoint().port(); }

void Server::run() {
  impl_->signals.async_wait([this](beast::error_code, int) { impl_->io.stop(); });
  impl_->accept();
  impl_->tick();
  impl_->io.run();
}

void Server::stop() {
  net::post(impl_->io, [this] { impl_->io.stop(); });
}

}  // namespace cpwalk::serve
