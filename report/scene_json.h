// Scenes as JSON for scripts: `scenes --json`, `check --json`, and
// `scene show NAME` (a built-in scene's file, as a template to start from).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "src/scene/scene.h"

namespace shadediff::report {

// [{"name", "description", "path"}] of every built-in scene, by name.
nlohmann::ordered_json builtinScenesJson();

// What `scenes` prints: a line per built-in scene, its name and its
// description broken at spaces to fit `columns` (under the description's
// first line).
std::string builtinScenesText(std::size_t columns);

// What `check` prints, as one object (schema "shadediff-check/1"): the scene,
// its image, camera, render settings, lights, materials, objects with their
// triangle and vertex counts, bounds, fingerprint and loader warnings.
nlohmann::ordered_json checkJson(const Scene& scene);

// What `check` prints: the same, as lines of text.
std::string checkText(const Scene& scene);

// The text of the built-in scene NAME (with or without ".json"). Throws
// Error(BadInput) "scene show: no built-in scene \"NAME\" (shadediff scenes
// lists them)".
std::string builtinSceneText(const std::string& name);

}  // namespace shadediff::report
