// Loading folders of trials with a report of every candidate file (used, companion, rejected).
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "data/trial_io.hpp"

namespace gaitcast {

namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool is_trial_extension(const std::string& lower_name) {
  return ends_with(lower_name, ".csv") || ends_with(lower_name, ".mot") || ends_with(lower_name, ".sto");
}

// A companion's trial: "<stem>.csv/.mot/.sto" beside it, any case of the extension.
bool has_trial_beside(const std::string& stem, const std::set<std::string>& lower_names) {
  const std::string s = lower(stem);
  return lower_names.count(s + ".csv") || lower_names.count(s + ".mot") || lower_names.count(s + ".sto");
}

}  // namespace

std::size_t DatasetReport::used() const {
  return static_cast<std::size_t>(std::count_if(entries.begin(), entries.end(), [](const Entry& e) { return e.used; }));
}

std::size_t DatasetReport::rejected() const {
  return static_cast<std::size_t>(
      std::count_if(entries.begin(), entries.end(), [](const Entry& e) { return !e.used && !e.companion; }));
}

std::size_t DatasetReport::companions() const {
  return static_cast<std::size_t>(
      std::count_if(entries.begin(), entries.end(), [](const Entry& e) { return e.companion; }));
}

std::string DatasetReport::summary() const {
  std::set<std::string> subjects;
  for (const auto& e : entries) {
    if (e.used) subjects.insert(subject_id_from_path(e.path));
  }
  std::ostringstream out;
  out << "used " << used() << " trials of " << subjects.size() << " subjects, rejected " << rejected() << ", "
      << companions() << " companion files (events/truth)";
  if (rejected() > 0) out << ":";
  for (const auto& e : entries) {
    if (!e.used && !e.companion) out << "\n  rejected " << e.path << ": " << e.reason;
  }
  return out.str();
}

std::vector<std::string> Dataset::subjects() const {
  std::set<std::string> ids;
  for (const auto& t : trials) ids.insert(t.subject_id);
  return {ids.begin(), ids.end()};
}

Dataset load_dataset(const std::vector<std::string>& dirs, const TrialReadOptions& options) {
  if (dirs.empty()) throw std::runtime_error("load_dataset: no data folder given");
  // Check every folder before loading anything, so a typo fails fast.
  std::set<fs::path> seen;
  for (const auto& d : dirs) {
    std::error_code ec;
    if (!fs::is_directory(d, ec)) throw std::runtime_error("load_dataset: data folder not found: " + d);
    const fs::path canonical = fs::weakly_canonical(d, ec);
    if (!seen.insert(ec ? fs::path(d) : canonical).second) {
      throw std::runtime_error("load_dataset: data folder given twice (its trials would count double): " + d);
    }
  }

  Dataset ds;
  std::vector<std::string> candidates;
  for (const auto& d : dirs) {
    std::vector<fs::path> files;
    std::set<std::string> lower_names;
    for (const auto& entry : fs::directory_iterator(d)) {
      std::error_code ec;
      if (!entry.is_regular_file(ec)) continue;
      files.push_back(entry.path());
      lower_names.insert(lower(entry.path().filename().string()));
    }
    for (const auto& p : files) {
      const std::string name = lower(p.filename().string());
      if (!is_trial_extension(name)) continue;
      DatasetReport::Entry e;
      e.path = p.string();
      const bool events = ends_with(name, "_events.csv");
      const bool truth = ends_with(name, "_truth.csv");
      if (events || truth) {
        const std::string file = p.filename().string();
        const std::string stem = file.substr(0, file.size() - (events ? 11 : 10));  // strip "_events.csv"/"_truth.csv"
        if (has_trial_beside(stem, lower_names)) {
          e.companion = true;
          e.reason = events ? "companion file (events of " + stem + ")" : "companion file (ground truth of " + stem + ")";
        } else {
          e.reason = std::string("orphan ") + (events ? "events" : "truth") + " file: no trial " + stem +
                     ".csv/.mot/.sto beside it";
        }
        ds.report.entries.push_back(e);
        continue;
      }
      candidates.push_back(e.path);
    }
  }
  std::sort(candidates.begin(), candidates.end());
  for (const auto& path : candidates) {
    DatasetReport::Entry e;
    e.path = path;
    try {
      ds.trials.push_back(read_trial(path, options));
      e.used = true;
    } catch (const std::runtime_error& err) {  // TrialFormatError, filesystem errors
      e.reason = err.what();
    }
    ds.report.entries.push_back(std::move(e));
  }
  std::sort(ds.report.entries.begin(), ds.report.entries.end(),
            [](const DatasetReport::Entry& a, const DatasetReport::Entry& b) { return a.path < b.path; });
  std::sort(ds.trials.begin(), ds.trials.end(), [](const Trial& a, const Trial& b) {
    return std::tie(a.subject_id, a.trial_name, a.path) < std::tie(b.subject_id, b.trial_name, b.path);
  });
  if (ds.trials.empty()) {
    throw std::runtime_error("load_dataset: no usable trial found (" + ds.report.summary() + ")");
  }
  return ds;
}

}  // namespace gaitcast
