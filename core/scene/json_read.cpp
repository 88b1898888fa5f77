#include "core/scene/json_read.h"

#include <algorithm>
#include <cerrno>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace lcnp::jsonread {

using nlohmann::json;

static void lineColumn(const std::string& text, size_t byte, size_t& line, size_t& col) {
  byte = std::min(byte, text.size());
  line = 1;
  size_t lastNl = std::string::npos;
  for (size_t i = 0; i < byte; ++i)
    if (text[i] == '\n') {
      ++line;
      lastNl = i;
    }
  col = lastNl == std::string::npos ? byte + 1 : byte - lastNl;
}

// nlohmann's messages start with "[json.exception.x.y] "; keep the readable tail.
static std::string tail(const char* what) {
  std::string s = what;
  if (!s.empty() && s[0] == '[') {
    auto p = s.find("] ");
    if (p != std::string::npos) s = s.substr(p + 2);
  }
  return s;
}

std::string printable(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  auto hex = [&](unsigned char c) {
    static const char* d = "0123456789abcdef";
    out += "\\x";
    out += d[c >> 4];
    out += d[c & 15];
  };
  for (size_t i = 0; i < s.size();) {
    const unsigned char c = s[i];
    if (c < 0x20 || c == 0x7f) {
      hex(c);
      ++i;
      continue;
    }
    if (c < 0x80) {
      out += char(c);
      ++i;
      continue;
    }
    // A well-formed UTF-8 sequence (no overlong forms, no surrogates) is kept whole.
    size_t n = c >= 0xc2 && c <= 0xdf ? 2 : c >= 0xe0 && c <= 0xef ? 3 : c >= 0xf0 && c <= 0xf4 ? 4 : 0;
    bool ok = n > 0 && i + n <= s.size();
    for (size_t k = 1; ok && k < n; ++k) ok = (static_cast<unsigned char>(s[i + k]) & 0xc0) == 0x80;
    if (ok && n == 3) {
      const unsigned char c1 = s[i + 1];
      ok = !(c == 0xe0 && c1 < 0xa0) && !(c == 0xed && c1 >= 0xa0);
    }
    if (ok && n == 4) {
      const unsigned char c1 = s[i + 1];
      ok = !(c == 0xf0 && c1 < 0x90) && !(c == 0xf4 && c1 >= 0x90);
    }
    if (!ok) {
      hex(c);
      ++i;
      continue;
    }
    out.append(s, i, n);
    i += n;
  }
  return out;
}

std::string dumpSafe(const json& j, int indent) { return j.dump(indent, ' ', false, json::error_handler_t::replace); }

namespace {

// Thrown from the parser callback when the nesting gets too deep (caught in parseText).
struct TooDeep {
  std::string path;
};

// Follows the parser's position as a JSON pointer, for the too-deep message. The parser calls back
// once per event with the depth of the container it is in; nothing here recurses.
class DepthGuard {
 public:
  bool operator()(int depth, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        if (depth >= kMaxJsonDepth) throw TooDeep{path()};
        frames_.push_back({event == json::parse_event_t::array_start, 0, {}});
        break;
      case json::parse_event_t::key:
        if (!frames_.empty()) frames_.back().key = parsed.is_string() ? parsed.get<std::string>() : "";
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        if (!frames_.empty()) frames_.pop_back();
        next();
        break;
      case json::parse_event_t::value:
        next();
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool array;
    size_t index;
    std::string key;
  };
  void next() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
  }
  std::string path() const {
    std::string p;
    for (const Frame& f : frames_) p = f.array ? child(p, f.index) : child(p, f.key);
    return p;
  }
  std::vector<Frame> frames_;
};

} // namespace

json parseText(const std::string& text, const std::string& file, size_t max_bytes) {
  if (text.size() > max_bytes)
    throw InputError(file, "", "the JSON text is " + std::to_string(text.size()) + " bytes, more than the " +
                                   std::to_string(max_bytes) + " bytes read at most");
  try {
    return json::parse(text, DepthGuard{});
  } catch (const TooDeep& e) {
    throw InputError(file, printable(e.path),
                     "the JSON nests deeper than " + std::to_string(kMaxJsonDepth) + " levels of arrays and objects");
  } catch (const json::parse_error& e) {
    std::string reason = printable(tail(e.what()));
    // "parse error at line L, column C: ..." already carries the position; otherwise add it.
    if (reason.find("line ") == std::string::npos) {
      size_t line, col;
      lineColumn(text, e.byte > 0 ? e.byte - 1 : 0, line, col);
      reason = "at line " + std::to_string(line) + ", column " + std::to_string(col) + ": " + reason;
    }
    throw InputError(file, "", "malformed JSON: " + reason);
  } catch (const json::out_of_range& e) {
    // Number overflow ("number overflow parsing '1e999'"): find the token to give its position.
    std::string reason = tail(e.what());
    auto q1 = reason.find('\''), q2 = reason.rfind('\'');
    if (q1 != std::string::npos && q2 > q1) {
      std::string token = reason.substr(q1 + 1, q2 - q1 - 1);
      size_t at = text.find(token);
      if (at != std::string::npos) {
        size_t line, col;
        lineColumn(text, at, line, col);
        reason = "at line " + std::to_string(line) + ", column " + std::to_string(col) + ": " + reason +
                 " (not a finite number)";
      }
    }
    throw InputError(file, "", "malformed JSON: " + printable(reason));
  } catch (const json::exception& e) {
    throw InputError(file, "", "malformed JSON: " + printable(tail(e.what())));
  }
}

std::string readBounded(const std::string& path, size_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", std::string("cannot open file: ") + std::strerror(errno));
  std::string text;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, size_t(in.gcount()));
    if (text.size() > max_bytes)
      throw InputError(path, "", "the file is larger than " + std::to_string(max_bytes) + " bytes (the most read)");
  }
  return text;
}

json parseFile(const std::string& path, size_t max_bytes) { return parseText(readBounded(path, max_bytes), path, max_bytes); }

std::string child(const std::string& path, const std::string& key) {
  std::string k;
  for (char c : key) {
    if (c == '~') k += "~0";
    else if (c == '/') k += "~1";
    else k += c;
  }
  return path + "/" + k;
}
std::string child(const std::string& path, size_t index) { return path + "/" + std::to_string(index); }

std::string describe(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return "null";
    case json::value_t::boolean: return j.get<bool>() ? "true" : "false";
    case json::value_t::string: {
      std::string s = j.get<std::string>();
      if (s.size() > 40) s = s.substr(0, 37) + "...";
      return "a string (\"" + s + "\")";
    }
    case json::value_t::array: return "an array";
    case json::value_t::object: return "an object";
    default: return "a number (" + j.dump() + ")";
  }
}

void Reader::fail(const std::string& path, const std::string& reason) const { throw InputError(file, path, reason); }

void Reader::object(const json& j, const std::string& path, std::initializer_list<const char*> allowed,
                    bool strict) const {
  if (!j.is_object()) fail(path, "expected an object, got " + describe(j));
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool known = std::any_of(allowed.begin(), allowed.end(), [&](const char* a) { return it.key() == a; });
    if (known) continue;
    std::string list;
    for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
    std::string reason = "unknown key \"" + it.key() + "\" (allowed here: " + list + ")";
    if (strict) fail(child(path, it.key()), reason);
    if (warnings) warnings->push_back(formatInputError(file, child(path, it.key()), reason + "; ignored"));
  }
}

const json& Reader::require(const json& j, const std::string& path, const char* key) const {
  auto it = j.find(key);
  if (it == j.end()) fail(path, std::string("missing required key \"") + key + "\"");
  return *it;
}

const json* Reader::optional(const json& j, const char* key) const {
  auto it = j.find(key);
  return it == j.end() ? nullptr : &*it;
}

double Reader::number(const json& j, const std::string& path) const {
  if (!j.is_number()) fail(path, "expected a number, got " + describe(j));
  double v = j.get<double>();
  if (!std::isfinite(v)) fail(path, "the number is not finite");
  if (std::abs(v) > kMaxMagnitude) {
    std::ostringstream s;
    s << "the number " << v << " is out of range (magnitude above " << kMaxMagnitude << ")";
    fail(path, s.str());
  }
  return v;
}

double Reader::positive(const json& j, const std::string& path) const {
  double v = number(j, path);
  if (!(v > 0)) fail(path, "must be positive, got " + j.dump());
  return v;
}

double Reader::nonNegative(const json& j, const std::string& path) const {
  double v = number(j, path);
  if (v < 0) fail(path, "must not be negative, got " + j.dump());
  return v;
}

int Reader::positiveInt(const json& j, const std::string& path, int max) const {
  double v = number(j, path);
  if (v != std::floor(v)) fail(path, "expected a whole number, got " + j.dump());
  if (v <= 0) fail(path, "must be positive, got " + j.dump());
  if (v > max) fail(path, "too large (at most " + std::to_string(max) + "), got " + j.dump());
  return int(v);
}

std::string Reader::string(const json& j, const std::string& path) const {
  if (!j.is_string()) fail(path, "expected a string, got " + describe(j));
  return j.get<std::string>();
}

std::string Reader::id(const json& j, const std::string& path) const {
  std::string s = string(j, path);
  if (s.empty()) fail(path, "an id must not be empty");
  if (s.size() > 200) fail(path, "an id must be at most 200 characters long");
  for (char c : s)
    if ((unsigned char)c < 0x20 || c == 0x7f) fail(path, "an id must not hold control characters");
  return s;
}

Vec2 Reader::point(const json& j, const std::string& path) const {
  if (!j.is_array() || j.size() != 2)
    fail(path, "expected a point [x, y], got " + (j.is_array() ? "an array of " + std::to_string(j.size()) + " values" : describe(j)));
  return {number(j[0], child(path, size_t(0))), number(j[1], child(path, size_t(1)))};
}

const json& Reader::array(const json& j, const std::string& path) const {
  if (!j.is_array()) fail(path, "expected an array, got " + describe(j));
  return j;
}

} // namespace lcnp::jsonread
