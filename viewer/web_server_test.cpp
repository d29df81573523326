#include "viewer/web_server.hpp"

#include <civetweb.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

namespace mbot::viewer {
namespace {

TEST(Token, IsFoundAmongTheQueryParameters) {
  EXPECT_TRUE(token_matches(nullptr, ""));
  EXPECT_TRUE(token_matches("token=abc", "abc"));
  EXPECT_TRUE(token_matches("x=1&token=abc&y=2", "abc"));
  EXPECT_FALSE(token_matches(nullptr, "abc"));
  EXPECT_FALSE(token_matches("token=abcd", "abc"));
  EXPECT_FALSE(token_matches("xtoken=abc", "abc"));
  EXPECT_FALSE(token_matches("token=ab", "abc"));
}

std::string page_dir() {
  const auto d = std::filesystem::temp_directory_path() / "mbot_viewer_test_page";
  std::filesystem::create_directories(d);
  std::ofstream(d / "index.html") << "<html>viewer</html>";
  return d.string();
}

int http_status(int port, const std::string& path) {
  char err[256] = {0};
  mg_connection* c = mg_download("127.0.0.1", port, 0, err, sizeof err,
                                 "GET %s HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n", path.c_str());
  if (c == nullptr) return -1;
  const int status = mg_get_response_info(c)->status_code;
  mg_close_connection(c);
  return status;
}

template <class F>
bool eventually(F f) {
  for (int i = 0; i < 200; ++i) {
    if (f()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

struct Received {
  std::mutex m;
  std::vector<std::string> texts;
};
int on_client_data(mg_connection*, int flags, char* data, size_t len, void* user) {
  auto* r = static_cast<Received*>(user);
  if ((flags & 0xf) == MG_WEBSOCKET_OPCODE_TEXT) {
    std::lock_guard lock(r->m);
    r->texts.emplace_back(data, len);
  }
  return 1;
}

TEST(WebServer, ServesFilesAndRefusesWithoutTheToken) {
  ServerOptions o;
  o.port = 0, o.root = page_dir(), o.token = "s3cret";
  WebServer s(o);
  ASSERT_GT(s.port(), 0);
  EXPECT_EQ(http_status(s.port(), "/index.html?token=s3cret"), 200);
  EXPECT_EQ(http_status(s.port(), "/index.html"), 403);
  EXPECT_EQ(http_status(s.port(), "/index.html?token=wrong"), 403);
  char err[256] = {0};
  Received r;
  EXPECT_EQ(mg_connect_websocket_client("127.0.0.1", s.port(), 0, err, sizeof err, "/ws", nullptr,
                                        on_client_data, nullptr, &r),
            nullptr);  // the WebSocket too
  EXPECT_EQ(s.clients(), 0);
}

TEST(WebServer, CarriesMessagesBothWaysAndReplacesUnsentKeyedOnes) {
  ServerOptions o;
  o.port = 0, o.root = page_dir();
  WebServer s(o);
  ServerOptions same = o;
  same.port = s.port();
  EXPECT_THROW(WebServer{same}, std::runtime_error);  // the port is taken
  same.root = "/nonexistent";
  EXPECT_THROW(WebServer{same}, std::runtime_error);
  char err[256] = {0};
  Received r;
  mg_connection* c = mg_connect_websocket_client("127.0.0.1", s.port(), 0, err, sizeof err, "/ws",
                                                 nullptr, on_client_data, nullptr, &r);
  ASSERT_NE(c, nullptr) << err;
  std::vector<ServerEvent> events;
  ASSERT_TRUE(eventually([&] {
    for (auto& e : s.poll()) events.push_back(e);
    return !events.empty();
  }));
  ASSERT_EQ(events[0].kind, ServerEvent::Kind::kOpen);
  const int id = events[0].client;
  s.send(id, "first");
  s.send(-1, "second");
  for (int i = 0; i < 100; ++i) s.publish("pose", "pose " + std::to_string(i));
  ASSERT_TRUE(eventually([&] {
    std::lock_guard lock(r.m);
    return !r.texts.empty() && r.texts.back() == "pose 99";
  }));
  {
    std::lock_guard lock(r.m);
    ASSERT_GE(r.texts.size(), 3u);
    EXPECT_EQ(r.texts[0], "first");
    EXPECT_EQ(r.texts[1], "second");
    EXPECT_LT(r.texts.size(), 102u);  // keyed messages were replaced, not all queued
  }
  const std::string hi = R"({"op":"goal"})";
  mg_websocket_client_write(c, MG_WEBSOCKET_OPCODE_TEXT, hi.data(), hi.size());
  events.clear();
  ASSERT_TRUE(eventually([&] {
    for (auto& e : s.poll()) events.push_back(e);
    return !events.empty();
  }));
  EXPECT_EQ(events[0].kind, ServerEvent::Kind::kMessage);
  EXPECT_EQ(events[0].text, hi);
  mg_close_connection(c);
  EXPECT_TRUE(eventually([&] { return s.clients() == 0; }));
  EXPECT_GT(s.bytes_sent(), 0);
}

}  // namespace
}  // namespace mbot::viewer
