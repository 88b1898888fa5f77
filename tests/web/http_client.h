#pragma once
// A small blocking HTTP/1.1 client over POSIX sockets for the API tests: keep-alive, Content-Length
// bodies, a receive timeout so no test can hang.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cstring>
#include <map>
#include <string>

namespace webtest {

struct HttpResult {
  int status = 0;  // 0 = no answer (connection failed or closed)
  std::map<std::string, std::string> headers;  // lower-case names
  std::string body;
};

class HttpClient {
 public:
  explicit HttpClient(int port) : port_(port) {}
  ~HttpClient() { close(); }
  HttpClient(const HttpClient&) = delete;
  HttpClient& operator=(const HttpClient&) = delete;

  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    buf_.clear();
  }

  HttpResult request(const std::string& method, const std::string& target, const std::string& body = "",
                     const std::map<std::string, std::string>& headers = {}) {
    for (int attempt = 0; attempt < 2; ++attempt) {  // a kept-alive socket may have been closed: retry once
      if (fd_ < 0 && !connect()) return {};
      // Defaults a caller may override or drop (an empty value drops it): the Host, a JSON content
      // type on a body, and the headers set with setHeader (the token).
      std::map<std::string, std::string> all = defaults_;
      all["Host"] = "127.0.0.1:" + std::to_string(port_);  // as a browser sends it
      if (!body.empty()) all["Content-Type"] = "application/json";
      for (const auto& [k, v] : headers) all[k] = v;
      std::string req = method + " " + target + " HTTP/1.1\r\n";
      for (const auto& [k, v] : all)
        if (!v.empty()) req += k + ": " + v + "\r\n";
      if (!body.empty() || method == "POST" || method == "PUT") req += "Content-Length: " + std::to_string(body.size()) + "\r\n";
      req += "\r\n" + body;
      if (!sendAll(req)) {
        close();
        continue;
      }
      HttpResult r = readResponse();
      if (r.status == 0) {
        close();
        continue;
      }
      auto c = r.headers.find("connection");
      if (c != r.headers.end() && c->second == "close") close();
      return r;
    }
    return {};
  }

  /// A header sent with every request from now on (e.g. "Authorization", "Bearer T"); "" removes it.
  void setHeader(const std::string& name, const std::string& value) {
    if (value.empty()) defaults_.erase(name);
    else defaults_[name] = value;
  }

  /// Sends raw bytes (a hand-made request) on a fresh connection and reads one response.
  HttpResult raw(const std::string& bytes) {
    close();
    if (!connect()) return {};
    sendAll(bytes);
    HttpResult r = readResponse();
    close();
    return r;
  }

 private:
  bool connect() {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    if (fd_ < 0) return false;
    timeval tv{5, 0};
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    setsockopt(fd_, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
    int one = 1;
    setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(uint16_t(port_));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      close();
      return false;
    }
    return true;
  }

  bool sendAll(const std::string& s) {
    size_t off = 0;
    while (off < s.size()) {
      ssize_t n = ::send(fd_, s.data() + off, s.size() - off, MSG_NOSIGNAL);
      if (n <= 0) return false;
      off += size_t(n);
    }
    return true;
  }

  bool fill() {
    char tmp[65536];
    ssize_t n = ::recv(fd_, tmp, sizeof tmp, 0);
    if (n <= 0) return false;
    buf_.append(tmp, size_t(n));
    return true;
  }

  HttpResult readResponse() {
    HttpResult r;
    size_t end;
    while ((end = buf_.find("\r\n\r\n")) == std::string::npos)
      if (!fill()) return {};
    const std::string head = buf_.substr(0, end);
    buf_.erase(0, end + 4);
    size_t line_end = head.find("\r\n");
    const std::string status_line = head.substr(0, line_end);
    if (status_line.size() < 12) return {};
    r.status = std::atoi(status_line.c_str() + 9);
    size_t pos = line_end == std::string::npos ? head.size() : line_end + 2;
    while (pos < head.size()) {
      size_t e = head.find("\r\n", pos);
      if (e == std::string::npos) e = head.size();
      const std::string line = head.substr(pos, e - pos);
      const size_t colon = line.find(':');
      if (colon != std::string::npos) {
        std::string k = line.substr(0, colon), v = line.substr(colon + 1);
        for (char& ch : k) ch = char(std::tolower(static_cast<unsigned char>(ch)));
        while (!v.empty() && v.front() == ' ') v.erase(0, 1);
        r.headers[k] = v;
      }
      pos = e + 2;
    }
    size_t len = 0;
    if (auto it = r.headers.find("content-length"); it != r.headers.end()) len = std::stoul(it->second);
    while (buf_.size() < len)
      if (!fill()) return {};
    r.body = buf_.substr(0, len);
    buf_.erase(0, len);
    return r;
  }

  int port_;
  std::map<std::string, std::string> defaults_;
  int fd_ = -1;
  std::string buf_;
};

} // namespace webtest
