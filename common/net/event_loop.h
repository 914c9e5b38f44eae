// The event loop of a process: Boost.Asio's io_context, stopped by SIGINT or
// SIGTERM, by Stop(), or after a duration; periodic tasks on steady timers.
#pragma once

#include <chrono>
#include <csignal>
#include <functional>
#include <list>
#include <memory>
#include <utility>  // Boost 1.74's Asio uses std::exchange without including <utility>

#include <boost/asio.hpp>

namespace drhc::net {

class EventLoop {
 public:
  EventLoop() : signals_(io_, SIGINT, SIGTERM), stop_(io_) {
    signals_.async_wait([this](const boost::system::error_code&, int) { Stop(); });
  }
  boost::asio::io_context& io() { return io_; }

  // Calls fn now and then every period until the loop stops.
  void Every(std::chrono::microseconds period, std::function<void()> fn) {
    timers_.emplace_back(io_);
    Tick(&timers_.back(), period, std::move(fn));
  }
  // fn once, delay from now.
  void After(std::chrono::microseconds delay, std::function<void()> fn) {
    auto t = std::make_shared<boost::asio::steady_timer>(io_);
    t->expires_after(delay);
    t->async_wait([t, fn = std::move(fn)](const boost::system::error_code& ec) {
      if (!ec) fn();
    });
  }
  // Runs until a signal, Stop(), or duration_s seconds (≤ 0: no limit).
  void Run(double duration_s = 0.0) {
    if (duration_s > 0.0) {
      stop_.expires_after(std::chrono::microseconds(static_cast<std::int64_t>(duration_s * 1e6)));
      stop_.async_wait([this](const boost::system::error_code& ec) {
        if (!ec) Stop();
      });
    }
    io_.run();
  }
  void Stop() { io_.stop(); }

 private:
  void Tick(boost::asio::steady_timer* t, std::chrono::microseconds period,
            std::function<void()> fn) {
    fn();
    t->expires_after(period);
    t->async_wait([this, t, period, fn = std::move(fn)](const boost::system::error_code& ec) {
      if (!ec) Tick(t, period, fn);
    });
  }

  boost::asio::io_context io_;
  boost::asio::signal_set signals_;
  boost::asio::steady_timer stop_;
  std::list<boost::asio::steady_timer> timers_;
};

}  // namespace drhc::net
