#pragma once
// Typed reads from a JSON document that fail with InputError(file, JSON pointer, reason).
// Shared by the scene loader and the shape library; not a public API of the scene module.
#include "core/geom/vec2.h"
#include "core/util/error.h"

#include <nlohmann/json.hpp>

#include <initializer_list>
#include <string>
#include <vector>

namespace lcnp::jsonread {

/// Coordinates larger than this (metres) are taken for a corrupt number, not a real table.
constexpr double kMaxMagnitude = 1e6;

/// Parses text, turning nlohmann's errors into InputError with line and column.
nlohmann::json parseText(const std::string& text, const std::string& file);

struct Reader {
  std::string file;
  std::vector<std::string>* warnings = nullptr;  // unknown nested keys go here when set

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
