// Reading the JSON files compare writes (table.json, scenes.json), through
// nlohmann's JSON library (Debian's nlohmann-json3-dev, header-only).  The
// writers format their numbers themselves (table.cpp, scenes_json.cpp): the
// files keep fixed decimals a reader can diff.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace pc {

using Json = nlohmann::json;

// The file's JSON value; throws std::runtime_error naming the file and the
// byte where it stops being JSON.
Json parse_json(const std::string &path);

// o[k] when it is a number, else `dflt` (null, absent, another type).
double json_double(const Json &o, const char *k, double dflt);

// o[k] when it is a string, else "".
std::string json_text(const Json &o, const char *k);

} // namespace pc
