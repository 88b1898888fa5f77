#pragma once
// Parameter profiles (issue #15): named sets of parameter values, declared once beside the parameter
// list (params.cpp), so the CLI (--profile), the studio and the browser offer the same choices and
// every result can say under which protocol it was measured.
//
//   default     today's behaviour: the module defaults, our improvements over the thesis included
//   thesis      the thesis's own protocol (§3.2, §4.2.2–4.2.7), every open choice stated in its help
//   calibrated  default, with the simulator fitted to the real pushes (replay-push --calibrate)
#include "core/scene/scene.h"
#include "core/session/params.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace lcnp {

struct Profile {
  std::string name;
  std::string help;     // what it is for, and why each value where the source leaves it open
  nlohmann::json values = nlohmann::json::object();  // {param: value} on top of the defaults
  /// Whether the profile's error models win over a scene's own (the thesis's protocol fixes them).
  bool overrides_scene_errors = false;
};

inline const char* const kDefaultProfile = "default";

/// Every profile, "default" first.
const std::vector<Profile>& profiles();
/// nullptr when unknown.
const Profile* findProfile(const std::string& name);
/// The known names, comma separated (for error messages).
std::string profileNames();
/// [{name, help, values}, …] (the `params` command's "profiles").
nlohmann::json profilesJson();

/// The parameters a profile starts from: the defaults, the scene's own settings (when given), then
/// the profile's values. Throws InputError listing the known profiles when the name is unknown.
Params profileParams(const std::string& name, const Scene* scene = nullptr);
/// The parameters of `p` that differ from what `profile` sets on `scene` ({name: value}, maybe empty).
nlohmann::json changesFromProfile(const Params& p, const std::string& profile, const Scene* scene = nullptr);
/// The entries of `now` that differ from `base` (both {name: value}).
nlohmann::json paramChanges(const nlohmann::json& now, const nlohmann::json& base);
/// {"profile": name, "changes": {…}} — what every run log, answer and report names.
nlohmann::json profileStamp(const Params& p, const std::string& profile, const Scene* scene = nullptr);

} // namespace lcnp
