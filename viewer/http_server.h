// The viewer's HTTP and WebSocket server (Boost.Beast) on the process's one
// event loop: every request goes to the socket-free ViewerApp; /ws upgrades
// to a WebSocket that gets every pushed frame and hands the page's messages
// to the app. Nothing here waits on a page: a page that reads slower than
// the frames come gets only the newest (at most kMaxQueuedFrames wait), a
// closed one is dropped, an idle HTTP connection is closed after
// kIdleTimeout, and a request larger than kMaxRequestBytes is refused.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <utility>  // Boost 1.74's Asio uses std::exchange without including <utility>

#include <boost/asio.hpp>

#include "common/view/viewer_app.h"

namespace drhc::viewer {

inline constexpr std::size_t kMaxQueuedFrames = 2;
inline constexpr std::size_t kMaxRequestBytes = 16 * 1024;
inline constexpr auto kIdleTimeout = std::chrono::seconds(30);

class WsSession;

class HttpServer {
 public:
  // Listens on at (port 0: any free one); throws naming the address if it
  // cannot bind.
  HttpServer(boost::asio::io_context& io, const boost::asio::ip::tcp::endpoint& at,
             view::ViewerApp* app);
  ~HttpServer();
  // text to every open page (a slow page's oldest waiting frame is dropped).
  void Broadcast(const std::string& text);
  boost::asio::ip::tcp::endpoint local_endpoint() const { return acceptor_.local_endpoint(); }
  std::size_t pages() const { return pages_.size(); }
  std::uint64_t frames_dropped() const { return frames_dropped_; }

  // For the sessions.
  view::ViewerApp& app() { return *app_; }
  int Join(const std::shared_ptr<WsSession>& s);
  void Leave(const std::shared_ptr<WsSession>& s, int id);
  void CountDropped() { ++frames_dropped_; }

 private:
  void Accept();

  boost::asio::ip::tcp::acceptor acceptor_;
  view::ViewerApp* app_;
  std::set<std::shared_ptr<WsSession>> pages_;
  int next_page_ = 1;
  std::uint64_t frames_dropped_ = 0;
};

}  // namespace drhc::viewer
