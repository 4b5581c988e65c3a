#pragma once
// TOML helpers shared by the manifest readers: a file parsed with errors that name it, and a
// scalar written back as the literal a `--set key=value` override takes.
#include <toml++/toml.h>

#include <string>

namespace vibrochute {

// Throws SceneError(path, "", reason) when the file is missing or malformed.
toml::table parse_toml_file(const std::string& path);

// A number, string or boolean as a TOML literal that parses back to the same value; throws
// SceneError(file, key, ...) for anything else.
std::string toml_literal(const toml::node& n, const std::string& file, const std::string& key);

}  // namespace vibrochute
