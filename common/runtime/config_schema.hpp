#pragma once
/// @file config_schema.hpp
/// @brief Service settings: every key bound to a field of a plain struct, with unit, range,
/// default and help; loaded from a JSON file plus command-line overrides.
///
/// Keys are dotted ("dds.domain_id"); a JSON file may write them flat or nested
/// ({"dds": {"domain_id": 3}}). Unknown keys, wrong types and out-of-range values are refused
/// with a ConfigError naming the key, the value, the allowed range and where it came from: a
/// device that moves a person's legs must not run on a setting it silently ignored.
/// The defaults shown by help_text() are the fields' values when the key was added.

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace gaitcast::runtime {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What a string value may be.
struct StringRule {
  std::size_t max_length = 4096;
  bool allow_empty = true;
  /// Non-empty: the value must be one of these.
  std::vector<std::string> choices;
  /// Only [A-Za-z0-9_.-] (ids embedded in filters, topic names and keys).
  bool id_chars = false;
};

class ConfigSchema {
 public:
  ConfigSchema();
  ~ConfigSchema();
  ConfigSchema(const ConfigSchema&) = delete;
  ConfigSchema& operator=(const ConfigSchema&) = delete;

  void add_int(const std::string& key, int* field, int lo, int hi, const std::string& unit,
               const std::string& help);
  void add_uint64(const std::string& key, std::uint64_t* field, const std::string& help);
  /// Finite doubles in [lo, hi].
  void add_double(const std::string& key, double* field, double lo, double hi,
                  const std::string& unit, const std::string& help);
  void add_bool(const std::string& key, bool* field, const std::string& help);
  void add_string(const std::string& key, std::string* field, const StringRule& rule,
                  const std::string& help);
  /// A JSON array of strings (or, on the command line, one comma-separated string).
  void add_string_list(const std::string& key, std::vector<std::string>* field,
                       std::size_t max_items, const StringRule& item_rule,
                       const std::string& help);

  /// A JSON object (nested or dotted keys). `origin` names the source in error messages.
  void apply_json(const nlohmann::json& object, const std::string& origin);
  /// Reads and applies a JSON file; throws ConfigError when unreadable or malformed.
  void apply_file(const std::string& path);
  /// The same for the contents of a config file already read (e.g. by
  /// runtime::read_trusted_file, which checks the file it opened); `path` names it in errors.
  void apply_file_text(const std::string& text, const std::string& path);
  /// "key=value" from the command line: the value is parsed as JSON when it is valid JSON
  /// (numbers, true/false, arrays, quoted strings) and taken as a plain string otherwise.
  void apply_override(const std::string& assignment, const std::string& origin = "--set");
  /// Same, with key and value apart (command-line shortcuts such as --model).
  void apply_value(const std::string& key, const std::string& value, const std::string& origin);

  bool has_key(const std::string& key) const;
  /// One line per key: key, type, unit, range, default, help.
  std::string help_text() const;
  /// The effective settings as a flat JSON object (for the start-up log, --print-config).
  std::string effective_json() const;

 private:
  struct Entry;
  Entry& find(const std::string& key, const std::string& origin);
  void add(std::unique_ptr<Entry> entry);
  void flatten(const nlohmann::json& object, const std::string& prefix, const std::string& origin);
  std::vector<std::unique_ptr<Entry>> entries_;
};

}  // namespace gaitcast::runtime
