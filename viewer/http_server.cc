#include "viewer/http_server.h"

#include <deque>
#include <iostream>

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

namespace drhc::viewer {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = boost::asio::ip::tcp;

// One page's WebSocket: reads its messages, writes frames one at a time.
class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(tcp::socket socket, HttpServer* server) : ws_(std::move(socket)), server_(server) {}

  void Start(http::request<http::string_body> req) {
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.read_message_max(kMaxRequestBytes);
    ws_.async_accept(req, [self = shared_from_this()](beast::error_code ec) {
      if (ec) return;
      self->id_ = self->server_->Join(self);
      self->Read();
    });
  }

  void Send(std::shared_ptr<const std::string> text) {
    if (!open_) return;
    if (queue_.size() >= kMaxQueuedFrames) {
      // The page is behind: drop the oldest frame still waiting (not the one
      // being written).
      queue_.erase(queue_.begin() + (writing_ ? 1 : 0));
      server_->CountDropped();
    }
    queue_.push_back(std::move(text));
    if (!writing_) Write();
  }

  void Close() {
    open_ = false;
    beast::error_code ec;
    beast::get_lowest_layer(ws_).socket().close(ec);
  }

 private:
  void Read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return self->Gone();
      const std::string text = beast::buffers_to_string(self->buffer_.data());
      self->buffer_.consume(self->buffer_.size());
      if (const auto err = self->server_->app().OnClientMessage(self->id_, text)) {
        nlohmann::json e = {{"error", *err}};
        self->Send(std::make_shared<const std::string>(e.dump()));
      }
      self->Read();
    });
  }

  void Write() {
    writing_ = true;
    ws_.text(true);
    ws_.async_write(boost::asio::buffer(*queue_.front()),
                    [self = shared_from_this()](beast::error_code ec, std::size_t) {
                      self->writing_ = false;
                      if (ec) return self->Gone();
                      self->queue_.pop_front();
                      if (!self->queue_.empty()) self->Write();
                    });
  }

  void Gone() {
    if (!open_ && id_ == 0) return;
    open_ = false;
    queue_.clear();
    if (id_ != 0) server_->Leave(shared_from_this(), id_);
    id_ = 0;
  }

  websocket::stream<beast::tcp_stream> ws_;
  HttpServer* server_;
  beast::flat_buffer buffer_;
  std::deque<std::shared_ptr<const std::string>> queue_;
  bool writing_ = false, open_ = true;
  int id_ = 0;
};

namespace {

// One HTTP connection: requests in turn (keep-alive) until it closes, idles
// out, or upgrades to a WebSocket.
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket socket, HttpServer* server) : stream_(std::move(socket)), server_(server) {}

  void Read() {
    parser_.emplace();
    parser_->body_limit(kMaxRequestBytes);
    parser_->header_limit(kMaxRequestBytes);
    stream_.expires_after(kIdleTimeout);
    http::async_read(stream_, buffer_, *parser_,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) {
                       self->OnRead(ec);
                     });
  }

 private:
  void OnRead(beast::error_code ec) {
    if (ec == http::error::end_of_stream) return Shutdown();
    if (ec) {
      // A request too large or malformed gets its answer, then the door.
      if (ec.category() == http::make_error_code(http::error::bad_target).category()) {
        return Answer(400, "text/plain", "bad request: " + ec.message() + "\n", false);
      }
      return;  // timed out or reset: nothing to answer
    }
    http::request<http::string_body> req = parser_->release();
    if (websocket::is_upgrade(req)) {
      if (req.target() != "/ws") return Answer(404, "text/plain", "WebSocket only on /ws\n", false);
      stream_.expires_never();
      std::make_shared<WsSession>(stream_.release_socket(), server_)->Start(std::move(req));
      return;
    }
    const view::HttpReply r = server_->app().Handle(std::string_view(req.method_string().data(), req.method_string().size()),
                                                    std::string_view(req.target().data(), req.target().size()));
    Answer(r.status, r.content_type, req.method() == http::verb::head ? "" : r.body, req.keep_alive());
  }

  void Answer(int status, const std::string& type, std::string body, bool keep_alive) {
    auto res = std::make_shared<http::response<http::string_body>>(static_cast<http::status>(status), 11);
    res->set(http::field::server, "drhc-viewer");
    res->set(http::field::content_type, type);
    res->set(http::field::cache_control, "no-store");
    res->keep_alive(keep_alive);
    res->body() = std::move(body);
    res->prepare_payload();
    http::async_write(stream_, *res, [self = shared_from_this(), res, keep_alive](beast::error_code ec, std::size_t) {
      if (ec) return;
      if (keep_alive) return self->Read();
      self->Shutdown();
    });
  }

  void Shutdown() {
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
  }

  beast::tcp_stream stream_;
  HttpServer* server_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
};

}  // namespace

HttpServer::HttpServer(boost::asio::io_context& io, const tcp::endpoint& at, view::ViewerApp* app)
    : acceptor_(io), app_(app) {
  beast::error_code ec;
  acceptor_.open(at.protocol(), ec);
  if (!ec) acceptor_.set_option(boost::asio::socket_base::reuse_address(true), ec);
  if (!ec) acceptor_.bind(at, ec);
  if (!ec) acceptor_.listen(boost::asio::socket_base::max_listen_connections, ec);
  if (ec) {
    throw std::runtime_error("cannot listen on " + at.address().to_string() + ":" +
                             std::to_string(at.port()) + ": " + ec.message());
  }
  Accept();
}

HttpServer::~HttpServer() {
  for (const auto& p : pages_) p->Close();
}

void HttpServer::Accept() {
  acceptor_.async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (ec == boost::asio::error::operation_aborted) return;
    if (!ec) std::make_shared<HttpSession>(std::move(socket), this)->Read();
    Accept();
  });
}

int HttpServer::Join(const std::shared_ptr<WsSession>& s) {
  pages_.insert(s);
  const int id = next_page_++;
  app_->OnClientOpen(id);
  return id;
}

void HttpServer::Leave(const std::shared_ptr<WsSession>& s, int id) {
  pages_.erase(s);
  app_->OnClientClose(id);
}

void HttpServer::Broadcast(const std::string& text) {
  if (pages_.empty()) return;
  const auto shared = std::make_shared<const std::string>(text);
  for (const auto& p : std::set<std::shared_ptr<WsSession>>(pages_)) p->Send(shared);
}

}  // namespace drhc::viewer
