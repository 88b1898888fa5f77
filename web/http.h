#pragma once
// The server's view of one HTTP exchange as plain data, so the routing (Api) is testable and fuzzable
// without sockets; web/server.cpp fills a Request from civetweb and writes the Response back.
#include <map>
#include <string>

namespace lcnp::web {

struct Request {
  std::string method;         // "GET", "POST", ...
  std::string path;           // URL-decoded, without the query string
  std::string query;          // raw query string (no '?')
  std::string authorization;  // the Authorization header, "" when absent
  std::string body;
  bool body_too_large = false;  // the body exceeded the limit and was not read
};

struct Response {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::map<std::string, std::string> headers;  // extra headers (Allow, Cache-Control)
};

/// The value of `name` in a query string (URL-decoded), or "" when absent; `found` tells which.
std::string queryParam(const std::string& query, const std::string& name, bool* found = nullptr);
/// %xx and '+' decoding (bad escapes are kept literally).
std::string urlDecode(const std::string& s, bool plus_is_space);

} // namespace lcnp::web
