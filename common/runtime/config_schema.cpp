#include "runtime/config_schema.hpp"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>

namespace gaitcast::runtime {

using nlohmann::json;

struct ConfigSchema::Entry {
  std::string key, type, unit, range, help, default_text;
  /// Applies a JSON value; returns an error text ("" = ok) without the key/origin prefix.
  std::function<std::string(const json&)> set;
  std::function<json()> get;
};

namespace {

std::string show(const json& value) {
  // Values echoed in error messages may hold invalid UTF-8 (a command-line override); dump()
  // would throw on it, so bytes that are not UTF-8 are replaced instead.
  std::string text = value.dump(-1, ' ', false, json::error_handler_t::replace);
  if (text.size() > 80) text = text.substr(0, 77) + "...";
  return text;
}

bool is_id_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '.' || c == '-';
}

std::string check_string(const std::string& s, const StringRule& rule) {
  if (s.empty() && !rule.allow_empty) return "must not be empty";
  if (s.size() > rule.max_length) {
    return "is " + std::to_string(s.size()) + " characters long (at most " +
           std::to_string(rule.max_length) + " allowed)";
  }
  if (rule.id_chars) {
    for (char c : s) {
      if (!is_id_char(c)) return "may only contain A-Z a-z 0-9 _ . -";
    }
  }
  if (!rule.choices.empty()) {
    for (const auto& c : rule.choices) {
      if (s == c) return "";
    }
    std::string allowed;
    for (const auto& c : rule.choices) allowed += (allowed.empty() ? "" : ", ") + c;
    return "is not one of: " + allowed;
  }
  return "";
}

std::string string_range(const StringRule& rule) {
  if (!rule.choices.empty()) {
    std::string allowed;
    for (const auto& c : rule.choices) allowed += (allowed.empty() ? "" : "|") + c;
    return allowed;
  }
  std::string r = rule.allow_empty ? "0.." : "1..";
  r += std::to_string(rule.max_length) + " chars";
  if (rule.id_chars) r += " [A-Za-z0-9_.-]";
  return r;
}

std::string format_double(double v) {
  std::ostringstream o;
  o << std::setprecision(10) << v;
  return o.str();
}

}  // namespace

ConfigSchema::ConfigSchema() = default;
ConfigSchema::~ConfigSchema() = default;

void ConfigSchema::add(std::unique_ptr<Entry> entry) {
  if (has_key(entry->key)) throw std::logic_error("config key added twice: " + entry->key);
  entry->default_text = entry->get().dump();
  entries_.push_back(std::move(entry));
}

void ConfigSchema::add_int(const std::string& key, int* field, int lo, int hi,
                           const std::string& unit, const std::string& help) {
  auto e = std::make_unique<Entry>();
  e->key = key;
  e->type = "int";
  e->unit = unit;
  e->range = std::to_string(lo) + ".." + std::to_string(hi);
  e->help = help;
  e->set = [field, lo, hi](const json& v) -> std::string {
    if (!v.is_number_integer()) return "must be an integer";
    const auto x = v.get<long long>();
    if (x < lo || x > hi) return "is out of range (allowed " + std::to_string(lo) + ".." + std::to_string(hi) + ")";
    *field = static_cast<int>(x);
    return "";
  };
  e->get = [field] { return json(*field); };
  add(std::move(e));
}

void ConfigSchema::add_uint64(const std::string& key, std::uint64_t* field, const std::string& help) {
  auto e = std::make_unique<Entry>();
  e->key = key;
  e->type = "uint64";
  e->range = "0..2^64-1";
  e->help = help;
  e->set = [field](const json& v) -> std::string {
    if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<long long>() >= 0)) {
      return "must be a non-negative integer";
    }
    *field = v.get<std::uint64_t>();
    return "";
  };
  e->get = [field] { return json(*field); };
  add(std::move(e));
}

void ConfigSchema::add_double(const std::string& key, double* field, double lo, double hi,
                              const std::string& unit, const std::string& help) {
  auto e = std::make_unique<Entry>();
  e->key = key;
  e->type = "number";
  e->unit = unit;
  e->range = "[" + format_double(lo) + ", " + format_double(hi) + "]";
  e->help = help;
  const std::string range = e->range;
  e->set = [field, lo, hi, range](const json& v) -> std::string {
    if (!v.is_number()) return "must be a number";
    const double x = v.get<double>();
    if (!std::isfinite(x) || x < lo || x > hi) return "is out of range (allowed " + range + ")";
    *field = x;
    return "";
  };
  e->get = [field] { return json(*field); };
  add(std::move(e));
}

void ConfigSchema::add_bool(const std::string& key, bool* field, const std::string& help) {
  auto e = std::make_unique<Entry>();
  e->key = key;
  e->type = "bool";
  e->range = "true|false";
  e->help = help;
  e->set = [field](const json& v) -> std::string {
    if (!v.is_boolean()) return "must be true or false";
    *field = v.get<bool>();
    return "";
  };
  e->get = [field] { return json(*field); };
  add(std::move(e));
}

void ConfigSchema::add_string(const std::string& key, std::string* field, const StringRule& rule,
                              const std::string& help) {
  auto e = std::make_unique<Entry>();
  e->key = key;
  e->type = "string";
  e->range = string_range(rule);
  e->help = help;
  e->set = [field, rule](const json& v) -> std::string {
    if (!v.is_string()) return "must be a string";
    const std::string s = v.get<std::string>();
    std::string err = check_string(s, rule);
    if (err.empty()) *field = s;
    return err;
  };
  e->get = [field] { return json(*field); };
  add(std::move(e));
}

void ConfigSchema::add_string_list(const std::string& key, std::vector<std::string>* field,
                                   std::size_t max_items, const StringRule& item_rule,
                                   const std::string& help) {
  auto e = std::make_unique<Entry>();
  e->key = key;
  e->type = "list of strings";
  e->range = "0.." + std::to_string(max_items) + " items of " + string_range(item_rule);
  e->help = help;
  e->set = [field, max_items, item_rule](const json& v) -> std::string {
    std::vector<std::string> items;
    if (v.is_string()) {  // command line: "a,b,c"
      std::stringstream ss(v.get<std::string>());
      std::string item;
      while (std::getline(ss, item, ',')) items.push_back(item);
    } else if (v.is_array()) {
      for (const auto& x : v) {
        if (!x.is_string()) return "must be a list of strings";
        items.push_back(x.get<std::string>());
      }
    } else {
      return "must be a list of strings";
    }
    if (items.size() > max_items) return "has " + std::to_string(items.size()) + " items (at most " + std::to_string(max_items) + ")";
    for (const auto& item : items) {
      std::string err = check_string(item, item_rule);
      if (!err.empty()) return "item '" + item + "' " + err;
    }
    *field = std::move(items);
    return "";
  };
  e->get = [field] { return json(*field); };
  add(std::move(e));
}

bool ConfigSchema::has_key(const std::string& key) const {
  for (const auto& e : entries_) {
    if (e->key == key) return true;
  }
  return false;
}

ConfigSchema::Entry& ConfigSchema::find(const std::string& key, const std::string& origin) {
  for (auto& e : entries_) {
    if (e->key == key) return *e;
  }
  throw ConfigError("unknown config key '" + key + "' (" + origin + "); --help lists every key");
}

void ConfigSchema::flatten(const json& object, const std::string& prefix, const std::string& origin) {
  for (auto it = object.begin(); it != object.end(); ++it) {
    const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_object()) {
      flatten(*it, key, origin);
      continue;
    }
    Entry& e = find(key, origin);
    const std::string err = e.set(*it);
    if (!err.empty()) {
      throw ConfigError("config key '" + key + "' = " + show(*it) + " " + err + " (" + origin + ")");
    }
  }
}

void ConfigSchema::apply_json(const json& object, const std::string& origin) {
  if (!object.is_object()) throw ConfigError(origin + ": the configuration must be a JSON object");
  flatten(object, "", origin);
}

void ConfigSchema::apply_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError("cannot read config file '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  apply_file_text(text.str(), path);
}

void ConfigSchema::apply_file_text(const std::string& text, const std::string& path) {
  json object;
  try {
    object = json::parse(text, nullptr, true, /*ignore_comments=*/true);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for numbers like 1e999
    throw ConfigError("config file '" + path + "' is not valid JSON: " + e.what());
  }
  apply_json(object, "file " + path);
}

void ConfigSchema::apply_value(const std::string& key, const std::string& value,
                               const std::string& origin) {
  Entry& e = find(key, origin);
  json parsed;
  // Strings need no quotes on the command line; anything that parses as JSON is taken as such,
  // except for string keys, where "123" stays the string "123".
  bool as_json = e.type != "string";
  if (as_json) {
    parsed = json::parse(value, nullptr, /*allow_exceptions=*/false);
    if (parsed.is_discarded()) parsed = json(value);
  } else {
    parsed = json(value);
  }
  const std::string err = e.set(parsed);
  if (!err.empty()) {
    throw ConfigError("config key '" + key + "' = " + show(parsed) + " " + err + " (" + origin + ")");
  }
}

void ConfigSchema::apply_override(const std::string& assignment, const std::string& origin) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError(origin + " '" + assignment + "' must be KEY=VALUE");
  }
  apply_value(assignment.substr(0, eq), assignment.substr(eq + 1), origin + " " + assignment);
}

std::string ConfigSchema::help_text() const {
  std::ostringstream o;
  o << "Configuration keys (JSON file via --config, override with --set KEY=VALUE):\n";
  for (const auto& e : entries_) {
    o << "  " << e->key << " (" << e->type;
    if (!e->unit.empty()) o << ", " << e->unit;
    o << "; " << e->range << "; default " << e->default_text << ")\n      " << e->help << "\n";
  }
  return o.str();
}

std::string ConfigSchema::effective_json() const {
  json out = json::object();
  for (const auto& e : entries_) out[e->key] = e->get();
  return out.dump(-1, ' ', false, json::error_handler_t::replace);
}

}  // namespace gaitcast::runtime
