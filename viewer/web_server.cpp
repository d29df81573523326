#include "viewer/web_server.hpp"

#include <civetweb.h>

#include <condition_variable>
#include <cstring>
#include <deque>
#include <filesystem>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace mbot::viewer {

bool token_matches(const char* query_string, const std::string& token) {
  if (token.empty()) return true;
  if (query_string == nullptr) return false;
  const std::string q(query_string), want = "token=" + token;
  size_t at = 0;
  while (at <= q.size()) {
    const size_t end = std::min(q.find('&', at), q.size());
    if (q.compare(at, end - at, want) == 0) return true;
    at = end + 1;
  }
  return false;
}

namespace {
struct Msg {
  std::string data;
  bool binary = false;
  bool close = false;  ///< "close this connection" (it fell too far behind)
  std::string kind;    ///< for bytes_by_kind
};
struct Client {
  int id = 0;
  bool foxglove = false;
  mg_connection* conn = nullptr;
  std::mutex write_mutex;  ///< held while writing; the close handler takes it before the conn goes
  bool closed = false;
  std::deque<Msg> ordered;
  std::map<std::string, Msg> keyed;
  size_t queued_bytes = 0;
};
const char* kFoxgloveProtocols[] = {"foxglove.websocket.v1"};
mg_websocket_subprotocols foxglove_protocols{1, kFoxgloveProtocols};
}  // namespace

struct WebServer::Impl {
  ServerOptions o;
  mg_context* ctx = nullptr;
  mutable std::mutex m;
  std::condition_variable wake;
  std::map<int, std::shared_ptr<Client>> clients;
  std::vector<ServerEvent> events;
  int next_id = 1;
  bool stopping = false;
  int64_t dropped = 0, sent_bytes = 0;
  std::map<std::string, int64_t> by_kind;
  std::thread sender;

  void enqueue(Client& c, Msg m) {
    c.queued_bytes += m.data.size();
    c.ordered.push_back(std::move(m));
    if (c.queued_bytes > o.max_queued_bytes && !c.closed) {
      c.ordered.clear(), c.keyed.clear(), c.queued_bytes = 0;
      ++dropped;
      // closing from here would deadlock on the writer; the sender closes it
      c.ordered.push_back({{}, false, true, "close"});
    }
  }
  void keyed(Client& c, const std::string& key, Msg m) {
    auto& slot = c.keyed[key];
    c.queued_bytes += m.data.size();
    c.queued_bytes -= std::min(c.queued_bytes, slot.data.size());
    slot = std::move(m);
  }

  /// One message to write for some client, or false when there is nothing.
  bool take(std::shared_ptr<Client>& who, Msg& msg) {
    for (auto& [id, c] : clients) {
      if (!c->ordered.empty()) {
        msg = std::move(c->ordered.front());
        c->ordered.pop_front();
        who = c;
        return true;
      }
      if (!c->keyed.empty()) {
        msg = std::move(c->keyed.begin()->second);
        c->keyed.erase(c->keyed.begin());
        who = c;
        return true;
      }
    }
    return false;
  }

  void send_loop() {
    std::unique_lock lock(m);
    while (!stopping) {
      std::shared_ptr<Client> who;
      Msg msg;
      if (!take(who, msg)) {
        wake.wait(lock);
        continue;
      }
      who->queued_bytes -= std::min(who->queued_bytes, msg.data.size());
      lock.unlock();
      {
        std::lock_guard w(who->write_mutex);
        const int op = msg.close    ? MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE
                       : msg.binary ? MG_WEBSOCKET_OPCODE_BINARY
                                    : MG_WEBSOCKET_OPCODE_TEXT;
        if (!who->closed) mg_websocket_write(who->conn, op, msg.data.data(), msg.data.size());
      }
      lock.lock();
      sent_bytes += static_cast<int64_t>(msg.data.size());
      by_kind[msg.kind] += static_cast<int64_t>(msg.data.size());
    }
  }

  static Impl* of(const mg_connection* conn) {
    return static_cast<Impl*>(mg_get_user_data(mg_get_context(conn)));
  }
  static int on_request(mg_connection* conn) {
    Impl* self = of(conn);
    if (token_matches(mg_get_request_info(conn)->query_string, self->o.token)) return 0;
    mg_send_http_error(conn, 403, "%s", "this viewer needs ?token=TOKEN (printed when it started)");
    return 1;
  }
  static int on_log(const mg_connection*, const char*) { return 1; }  // quiet: errors are thrown
  static int on_connect(const mg_connection* conn, void* foxglove) {
    Impl* self = of(conn);
    if (!token_matches(mg_get_request_info(conn)->query_string, self->o.token)) return 1;
    auto c = std::make_shared<Client>();
    c->foxglove = foxglove != nullptr;
    std::lock_guard lock(self->m);
    c->id = self->next_id++;
    mg_set_user_connection_data(conn, new std::shared_ptr<Client>(c));
    return 0;
  }
  static std::shared_ptr<Client> client_of(const mg_connection* conn) {
    auto* p = static_cast<std::shared_ptr<Client>*>(mg_get_user_connection_data(conn));
    return p ? *p : nullptr;
  }
  static void on_ready(mg_connection* conn, void*) {
    Impl* self = of(conn);
    auto c = client_of(conn);
    if (!c) return;
    std::lock_guard lock(self->m);
    c->conn = conn;
    self->clients[c->id] = c;
    self->events.push_back({ServerEvent::Kind::kOpen, c->id, {}, c->foxglove});
  }
  static int on_data(mg_connection* conn, int flags, char* data, size_t len, void*) {
    Impl* self = of(conn);
    auto c = client_of(conn);
    const int opcode = flags & 0xf;
    if (!c || opcode == MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE) return 0;
    if (opcode != MG_WEBSOCKET_OPCODE_TEXT) return 1;  // pings are answered by civetweb
    std::lock_guard lock(self->m);
    self->events.push_back(
        {ServerEvent::Kind::kMessage, c->id, std::string(data, len), c->foxglove});
    return 1;
  }
  static void on_close(const mg_connection* conn, void*) {
    Impl* self = of(conn);
    auto* p = static_cast<std::shared_ptr<Client>*>(mg_get_user_connection_data(conn));
    if (p == nullptr) return;
    auto c = *p;
    delete p;
    mg_set_user_connection_data(conn, nullptr);
    {
      std::lock_guard w(c->write_mutex);
      c->closed = true;
    }
    std::lock_guard lock(self->m);
    if (self->clients.erase(c->id) > 0)
      self->events.push_back({ServerEvent::Kind::kClose, c->id, {}, c->foxglove});
  }
};

WebServer::WebServer(const ServerOptions& o) : impl_(std::make_unique<Impl>()) {
  impl_->o = o;
  if (!std::filesystem::is_directory(o.root))
    throw std::runtime_error("viewer: the page's directory " + o.root + " does not exist");
  static const bool init = (mg_init_library(0), true);
  (void)init;
  if ((mg_check_feature(MG_FEATURES_WEBSOCKET) & MG_FEATURES_WEBSOCKET) == 0)
    throw std::runtime_error("viewer: this civetweb has no WebSocket support");
  const std::string ports = o.bind + ":" + std::to_string(o.port);
  const char* options[] = {"document_root",
                           o.root.c_str(),
                           "listening_ports",
                           ports.c_str(),
                           "num_threads",
                           "8",
                           "enable_directory_listing",
                           "no",
                           "enable_keep_alive",
                           "yes",
                           nullptr};
  mg_callbacks cb{};
  cb.begin_request = &Impl::on_request;
  cb.log_message = &Impl::on_log;
  impl_->ctx = mg_start(&cb, impl_.get(), options);
  if (impl_->ctx == nullptr)
    throw std::runtime_error("viewer: cannot listen on " + ports + " (in use, or a bad address)");
  mg_set_websocket_handler(impl_->ctx, "/ws", &Impl::on_connect, &Impl::on_ready, &Impl::on_data,
                           &Impl::on_close, nullptr);
  static int foxglove_tag = 1;
  mg_set_websocket_handler_with_subprotocols(impl_->ctx, "/foxglove", &foxglove_protocols,
                                             &Impl::on_connect, &Impl::on_ready, &Impl::on_data,
                                             &Impl::on_close, &foxglove_tag);
  impl_->sender = std::thread([this] { impl_->send_loop(); });
}

WebServer::~WebServer() {
  {
    std::lock_guard lock(impl_->m);
    impl_->stopping = true;
  }
  impl_->wake.notify_all();
  impl_->sender.join();
  mg_stop(impl_->ctx);
}

int WebServer::port() const {
  mg_server_port ports[4];
  const int n = mg_get_server_ports(impl_->ctx, 4, ports);
  return n > 0 ? ports[0].port : impl_->o.port;
}

std::vector<ServerEvent> WebServer::poll() {
  std::lock_guard lock(impl_->m);
  std::vector<ServerEvent> out;
  out.swap(impl_->events);
  return out;
}

void WebServer::send(int client, std::string text, const std::string& kind) {
  {
    std::lock_guard lock(impl_->m);
    if (client >= 0) {
      auto it = impl_->clients.find(client);
      if (it != impl_->clients.end())
        impl_->enqueue(*it->second, {std::move(text), false, false, kind});
    } else {
      for (auto& [id, c] : impl_->clients)
        if (!c->foxglove) impl_->enqueue(*c, {text, false, false, kind});
    }
  }
  impl_->wake.notify_all();
}

void WebServer::send_foxglove(std::string text) {
  {
    std::lock_guard lock(impl_->m);
    for (auto& [id, c] : impl_->clients)
      if (c->foxglove) impl_->enqueue(*c, {text, false, false, "foxglove"});
  }
  impl_->wake.notify_all();
}

void WebServer::publish(const std::string& key, std::string text) {
  {
    std::lock_guard lock(impl_->m);
    for (auto& [id, c] : impl_->clients)
      if (!c->foxglove) impl_->keyed(*c, key, {text, false, false, key.substr(0, key.find(':'))});
  }
  impl_->wake.notify_all();
}

void WebServer::publish_binary(int client, const std::string& key, std::string bytes) {
  {
    std::lock_guard lock(impl_->m);
    auto it = impl_->clients.find(client);
    if (it != impl_->clients.end())
      impl_->keyed(*it->second, key, {std::move(bytes), true, false, "foxglove"});
  }
  impl_->wake.notify_all();
}

int WebServer::clients() const {
  std::lock_guard lock(impl_->m);
  return static_cast<int>(impl_->clients.size());
}
int64_t WebServer::dropped_clients() const {
  std::lock_guard lock(impl_->m);
  return impl_->dropped;
}
std::map<std::string, int64_t> WebServer::bytes_by_kind() const {
  std::lock_guard lock(impl_->m);
  return impl_->by_kind;
}
int64_t WebServer::bytes_sent() const {
  std::lock_guard lock(impl_->m);
  return impl_->sent_bytes;
}

}  // namespace mbot::viewer
