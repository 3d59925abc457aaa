// Parsing a TOML document (a scenario, a sweep file) with the error every
// program reports the same way: "<source>:<line>:<column>: <description>".
// `Error` is the caller's exception type (constructible from std::string),
// as for TomlSection (toml_section.hpp). Setup path only (allocates, reads
// files, throws); not cycle-safe.
#pragma once

#include <fstream>
#include <sstream>
#include <string>

#include <toml++/toml.h>

namespace hil::config {

/// Parses `text`; `source` names it in messages (a path, "<string>").
/// Throws Error("<source>:<line>:<column>: <what is wrong>") on a syntax error.
template <class Error>
toml::table parse_toml(const std::string& text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream o;
    o << source << ":" << e.source().begin.line << ":" << e.source().begin.column << ": " << e.description();
    throw Error(o.str());
  }
}

/// Reads the file at `path` and parses it (parse_toml, source = `path`).
/// Throws Error("cannot read the configuration file <path>") if it cannot be
/// opened, and as parse_toml on a syntax error.
template <class Error>
toml::table load_toml(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw Error("cannot read the configuration file " + path);
  std::stringstream text;
  text << f.rdbuf();
  return parse_toml<Error>(text.str(), path);
}

}  // namespace hil::config
