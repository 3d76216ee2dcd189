// SPDX-License-Identifier: MIT
// A case file read, validated against its schema and converted to SI: the resolved case.
// Values are addressed by their full key path ("materials.PA6.density", "interactions[1].restitution").
#pragma once

#include <map>
#include <string>
#include <vector>

#include "granutherm/common/error.hpp"
#include "granutherm/config/schema.hpp"

namespace gt::config {

/// Where a value came from: file and 1-based line/column, or a --set override.
struct Origin {
  std::string file;
  int line = 0;
  int column = 0;
};

struct Entry {
  Kind kind = Kind::kString;
  double si = 0.0;                     ///< quantities, numbers, integers, booleans (0/1)
  std::vector<double> si_list;         ///< number and quantity lists
  std::vector<std::string> text_list;  ///< string lists
  std::string text;                    ///< the user's text (or the default's)
  Origin origin;
  bool defaulted = false;
};

/// One `--set key.path=value` override, applied before validation with the same checks.
struct Override {
  std::string path;
  std::string value;
};

class ResolvedCase {
 public:
  bool has(const std::string& path) const { return entries_.count(path) != 0; }
  const Entry& entry(const std::string& path) const;

  double si(const std::string& path) const;  ///< quantity/number/integer value in SI
  long long integer(const std::string& path) const;
  bool boolean(const std::string& path) const;
  const std::string& text(const std::string& path) const;  ///< strings and choices
  const std::vector<double>& list(const std::string& path) const;
  const std::vector<std::string>& words(const std::string& path) const;

  /// Names of a map's entries in file order ("materials" -> {"PA6", "steel"}).
  std::vector<std::string> names(const std::string& map_path) const;
  /// Number of items of a list ("interactions" -> 2).
  size_t size(const std::string& list_path) const;
  bool has_section(const std::string& path) const { return sections_.count(path) != 0; }

  /// Every default applied, as "path = text".
  const std::vector<std::string>& defaults_applied() const { return defaults_; }
  /// The resolved case as YAML (user text, overrides applied, defaults filled in).
  const std::string& yaml() const { return yaml_; }
  /// Every resolved key (defaults included) by path.
  const std::map<std::string, Entry>& entries() const { return entries_; }
  const std::string& file() const { return file_; }

  /// Raise a ConfigError located at `path` (its value's origin, or the nearest section's).
  [[noreturn]] void fail(const std::string& path, const std::string& allowed) const;

 private:
  friend class CaseReader;
  std::map<std::string, Entry> entries_;
  std::map<std::string, Origin> sections_;                 // section/map/list paths -> origin
  std::map<std::string, std::vector<std::string>> names_;  // map path -> entry names in order
  std::map<std::string, size_t> sizes_;                    // list path -> item count
  std::vector<std::string> defaults_;
  std::string yaml_;
  std::string file_;
};

/// Read and validate `path` against `schema`. Throws gt::ConfigError for every kind of bad input:
/// missing file, YAML syntax, unknown key, missing key, missing or wrong unit, out-of-range value,
/// failed cross-check.
ResolvedCase load_case(const std::string& path, const Schema& schema,
                       const std::vector<Override>& overrides = {});

/// Same, from text (tests); `name` stands for the file name in messages.
ResolvedCase load_case_text(const std::string& text, const std::string& name, const Schema& schema,
                            const std::vector<Override>& overrides = {});

/// The top-level keys of a YAML file in file order; empty when it cannot be read, parsed or is not a
/// mapping (load_case then says why). For telling a case from a plan or a measured file.
std::vector<std::string> top_level_keys(const std::string& path);

/// Parse "key.path=value" (the --set syntax); throws ConfigError on a malformed override.
Override parse_override(const std::string& arg);

}  // namespace gt::config
