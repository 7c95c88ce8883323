// Reading JSON files people edit: one clear line on a syntax error (file, line, column), helpers
// that reject unknown keys so a typo is never silently ignored.
#pragma once

#include <nlohmann/json.hpp>

#include <initializer_list>
#include <string>

namespace gt {

// Throws InputError(path, "line L column C", parser message) or (path, "", "cannot open").
nlohmann::json read_json_file(const std::string& path);
// Throws InputError(file, pointer/key, "unknown key 'k' (expected one of: ...)").
void reject_unknown_keys(const nlohmann::json& obj, std::initializer_list<const char*> allowed, const std::string& file,
                         const std::string& pointer);
std::string json_type_name(const nlohmann::json& v);

}  // namespace gt
