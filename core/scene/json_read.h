#pragma once
// Typed reads from a JSON document that fail with InputError(file, JSON pointer, reason), and
// parseText / parseFile: the one way every reader of outside JSON (files, request bodies, rig lines,
// flags) parses it, with a depth and a size cap.
#include "core/geom/vec2.h"
#include "core/util/error.h"

#include <nlohmann/json.hpp>

#include <initializer_list>
#include <string>
#include <vector>

namespace lcnp::jsonread {

/// Coordinates larger than this (metres) are taken for a corrupt number, not a real table.
constexpr double kMaxMagnitude = 1e6;

/// Deepest nesting of arrays and objects a document may have. The deepest real asset nests 6 levels;
/// deeper documents are refused while parsing (nlohmann's parser is iterative, but copying, comparing
/// and dumping a document recurse once per level: 300 levels overflowed a web worker's stack).
constexpr int kMaxJsonDepth = 64;
/// Largest JSON text read (bytes). The largest real file (a recorded push) is 150 KB.
constexpr size_t kMaxJsonBytes = size_t(16) << 20;

/// Parses text, turning nlohmann's errors into InputError with line and column (deeper nesting than
/// kMaxJsonDepth: the JSON path where it happens; a text above max_bytes: refused before parsing).
/// Never throws anything but InputError; messages are valid UTF-8 (bad bytes shown as \xNN).
nlohmann::json parseText(const std::string& text, const std::string& file, size_t max_bytes = kMaxJsonBytes);
/// Reads at most max_bytes of a file (a longer one, or /dev/zero, is refused without reading it all)
/// and parses it with parseText.
nlohmann::json parseFile(const std::string& path, size_t max_bytes = kMaxJsonBytes);
/// Reads a text file of at most max_bytes; throws InputError(path, "", reason) otherwise.
std::string readBounded(const std::string& path, size_t max_bytes = kMaxJsonBytes);

/// `s` with invalid UTF-8 and control characters shown as \xNN (for messages that end up in JSON).
std::string printable(const std::string& s);
/// j.dump() that cannot throw on strings holding invalid UTF-8 (they get U+FFFD).
std::string dumpSafe(const nlohmann::json& j, int indent = -1);

/// Most polygon vertices one document (a scene) may hold, all polygons together.
constexpr size_t kMaxDocumentVertices = 200000;

struct Reader {
  std::string file;
  std::vector<std::string>* warnings = nullptr;  // unknown nested keys go here when set
  mutable size_t vertices = 0;                   // polygon vertices read so far (kMaxDocumentVertices)

  [[noreturn]] void fail(const std::string& path, const std::string& reason) const;

  /// `j` must be an object; keys not in `allowed` are an error when `strict`, else a warning.
  void object(const nlohmann::json& j, const std::string& path, std::initializer_list<const char*> allowed,
              bool strict) const;
  const nlohmann::json& require(const nlohmann::json& j, const std::string& path, const char* key) const;
  const nlohmann::json* optional(const nlohmann::json& j, const char* key) const;

  double number(const nlohmann::json& j, const std::string& path) const;
  double positive(const nlohmann::json& j, const std::string& path) const;
  double nonNegative(const nlohmann::json& j, const std::string& path) const;
  int positiveInt(const nlohmann::json& j, const std::string& path, int max) const;
  std::string string(const nlohmann::json& j, const std::string& path) const;
  /// A non-empty id without control characters (ids are names, not file names).
  std::string id(const nlohmann::json& j, const std::string& path) const;
  Vec2 point(const nlohmann::json& j, const std::string& path) const;
  const nlohmann::json& array(const nlohmann::json& j, const std::string& path) const;
};

/// "/a/b" + key with JSON-pointer escaping.
std::string child(const std::string& path, const std::string& key);
std::string child(const std::string& path, size_t index);
/// A short description of a JSON value for messages: `a string ("abc")`, `an array`, ...
std::string describe(const nlohmann::json& j);

} // namespace lcnp::jsonread
