#include "model/model_io.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>

namespace gaitcast {
namespace {
using nlohmann::json;

/// Reads one field with its JSON path for error messages.
class Reader {
 public:
  Reader(const std::string& source) : source_(source) {}

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw ModelFormatError(source_ + ": " + path + ": " + what);
  }
  const json& at(const json& obj, const std::string& path, const char* key) const {
    if (!obj.is_object()) fail(path, "expected an object");
    auto it = obj.find(key);
    if (it == obj.end()) fail(path + "/" + key, "missing");
    return *it;
  }
  double number(const json& obj, const std::string& path, const char* key) const {
    const json& v = at(obj, path, key);
    if (!v.is_number()) fail(path + "/" + key, "expected a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(path + "/" + key, "not finite");
    return d;
  }
  int integer(const json& obj, const std::string& path, const char* key, int lo, int hi) const {
    const json& v = at(obj, path, key);
    if (!v.is_number_integer()) fail(path + "/" + key, "expected an integer");
    if (v.is_number_unsigned() && v.get<unsigned long long>() > static_cast<unsigned long long>(hi)) {
      fail(path + "/" + key, "out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]: " + v.dump());
    }
    const auto i = v.get<long long>();
    if (i < lo || i > hi) {
      fail(path + "/" + key, "out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]: " + std::to_string(i));
    }
    return static_cast<int>(i);
  }
  Eigen::VectorXd vector(const json& obj, const std::string& path, const char* key, Eigen::Index size) const {
    const json& v = at(obj, path, key);
    const std::string p = path + "/" + key;
    if (!v.is_array()) fail(p, "expected an array");
    if (static_cast<Eigen::Index>(v.size()) != size) {
      fail(p, "expected " + std::to_string(size) + " entries, got " + std::to_string(v.size()));
    }
    Eigen::VectorXd out(size);
    for (Eigen::Index i = 0; i < size; ++i) {
      const json& e = v[static_cast<std::size_t>(i)];
      if (!e.is_number()) fail(p + "/" + std::to_string(i), "expected a number");
      out(i) = e.get<double>();
      if (!std::isfinite(out(i))) fail(p + "/" + std::to_string(i), "not finite");
    }
    return out;
  }

 private:
  std::string source_;
};

json vec(const Eigen::VectorXd& v) { return json(std::vector<double>(v.data(), v.data() + v.size())); }

json fourier_json(const Eigen::VectorXd& coeffs, int K) {
  return json{{"cos", vec(coeffs.head(K))}, {"sin", vec(coeffs.tail(K))}};
}

const char* kEventKeys[kModelEvents] = {"FF", "HO", "TO"};
}  // namespace

std::string model_to_json(const GaitModel& model) {
  const auto& h = model.hyperparameters();
  const int m = h.modes, K = h.harmonics;
  json j;
  j["format"] = kModelFormatTag;
  j["schema_version"] = kModelSchemaVersion;
  j["units"] = {{"time", "s"},
                {"angle", "rad"},
                {"joint_series", "normalized velocity T*qdot (rad per stride), eq. (1)"},
                {"event_timing", "fraction of the stride after IC, eq. (35)"}};
  j["hyperparameters"] = {{"points", h.points},
                          {"modes", m},
                          {"harmonics", K},
                          {"event_weights", {{"FF", h.event_weight[0]}, {"HO", h.event_weight[1]}, {"TO", h.event_weight[2]}}}};
  j["sigma2"] = model.sigma2();
  const Eigen::MatrixXd& C = model.joint_coefficients();
  for (Joint jt : kAllJoints) {
    const int base = static_cast<int>(jt) * (m + 1);
    json modes = json::array();
    for (int i = 0; i < m; ++i) modes.push_back(fourier_json(C.col(base + i), K));
    j["joints"][to_string(jt)] = {{"mean", fourier_json(C.col(base + m), K)}, {"modes", modes}};
  }
  for (int e = 0; e < kModelEvents; ++e) {
    j["events"][kEventKeys[e]] = {{"available", model.event_available()[static_cast<std::size_t>(e)]},
                                  {"mean", model.event_mean()(e)},
                                  {"modes", m > 0 ? vec(model.event_modes().row(e).transpose()) : json::array()}};
  }
  const auto& st = model.stats();
  j["training"] = {{"stride_time_s", {{"min", st.stride_time_min_s}, {"max", st.stride_time_max_s}, {"mean", st.stride_time_mean_s}}},
                   {"phase_offset", {{"min", st.phase_offset_min}, {"max", st.phase_offset_max}, {"mean", st.phase_offset_mean}}},
                   {"latent_min", vec(st.latent_min)},
                   {"latent_max", vec(st.latent_max)},
                   {"explained_variance", vec(st.explained_variance)},
                   {"fourier_fit_rel_rms", st.fourier_fit_rel_rms},
                   {"total_variance", st.total_variance}};
  const auto& pv = model.provenance();
  json files = json::array();
  for (const auto& f : pv.files) files.push_back({{"path", f.path}, {"sha256", f.sha256}, {"strides", f.strides}});
  j["provenance"] = {{"files", files},
                     {"subjects", pv.subjects},
                     {"strides_used", pv.strides_used},
                     {"strides_missing", {{"FF", pv.strides_missing_ff}, {"HO", pv.strides_missing_ho}, {"TO", pv.strides_missing_to}}},
                     {"strides_rejected", pv.strides_rejected},
                     {"files_rejected", pv.files_rejected},
                     {"solver", pv.solver},
                     {"created_utc", pv.created_utc},
                     {"tool_version", pv.tool_version},
                     {"filter", {{"cutoff_hz", pv.filter_cutoff_hz}, {"order", pv.filter_order}}}};
  if (pv.adapted_from) {
    // Optional (schema 1 readers ignore it): `gaitcast adapt`'s record of the generic model.
    const ModelAdaptation& a = *pv.adapted_from;
    j["provenance"]["adapted_from"] = {{"model", a.base_model},
                                       {"sha256", a.base_model_sha256},
                                       {"prior_strides", a.prior_strides},
                                       {"strides", a.strides},
                                       {"recenter_latent", a.recenter_latent},
                                       {"base_sigma2", a.base_sigma2},
                                       {"base_subjects", a.base_subjects},
                                       {"base_strides_used", a.base_strides_used},
                                       {"created_utc", a.created_utc}};
  }
  const auto& cal = model.calibration();
  if (cal.calibrated()) {
    json ev = json::object();
    for (GaitEvent e : kAllEvents) ev[to_string(e)] = cal.event[static_cast<std::size_t>(e)];
    j["calibration"] = {{"angle_std_scale", cal.angle}, {"velocity_std_scale", cal.velocity}, {"event_std_scale", ev},
                        {"folds", cal.folds}, {"target", cal.target}, {"samples", cal.samples},
                        {"event_folds", cal.event_folds}, {"event_sensor", cal.event_sensor}};
  }
  const SubjectTiming& timing = model.subject_timing();
  if (timing.known()) {  // G42
    json legs = json::object();
    for (Leg leg : {Leg::Left, Leg::Right}) {
      json off = json::object(), n = json::object();
      for (GaitEvent e : kAllEvents) {
        off[to_string(e)] = timing.offset[static_cast<std::size_t>(leg)][static_cast<std::size_t>(e)];
        n[to_string(e)] = timing.events[static_cast<std::size_t>(leg)][static_cast<std::size_t>(e)];
      }
      legs[leg == Leg::Left ? "L" : "R"] = {{"offset_cycles", off}, {"events", n}};
    }
    j["subject_timing"] = legs;
  }
  return j.dump(1);
}

GaitModel model_from_json(const std::string& text, const std::string& source) {
  const Reader r(source);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for 1e999
    throw ModelFormatError(source + ": not valid JSON (truncated or edited?): " + e.what());
  }
  if (!j.is_object()) r.fail("", "top level must be an object");
  const json& fmt = r.at(j, "", "format");
  if (!fmt.is_string() || fmt.get<std::string>() != kModelFormatTag) {
    r.fail("/format", std::string("expected \"") + kModelFormatTag + "\"");
  }
  const int version = r.integer(j, "", "schema_version", 0, 1 << 20);
  if (version != kModelSchemaVersion) {
    r.fail("/schema_version", "unsupported version " + std::to_string(version) + " (this build reads " +
                                  std::to_string(kModelSchemaVersion) + ")");
  }
  ModelHyperparameters h;
  const json& hj = r.at(j, "", "hyperparameters");
  h.points = r.integer(hj, "/hyperparameters", "points", 4, 10000);
  h.modes = r.integer(hj, "/hyperparameters", "modes", 0, 64);
  h.harmonics = r.integer(hj, "/hyperparameters", "harmonics", 1, kMaxHarmonics);
  const json& wj = r.at(hj, "/hyperparameters", "event_weights");
  for (int e = 0; e < kModelEvents; ++e) {
    h.event_weight[static_cast<std::size_t>(e)] = r.number(wj, "/hyperparameters/event_weights", kEventKeys[e]);
    if (!(h.event_weight[static_cast<std::size_t>(e)] > 0)) r.fail("/hyperparameters/event_weights", "weights must be > 0");
  }
  const int m = h.modes, K = h.harmonics;
  const double sigma2 = r.number(j, "", "sigma2");
  if (!(sigma2 > 0)) r.fail("/sigma2", "must be > 0");

  Eigen::MatrixXd C(2 * K, kJointsPerLeg * (m + 1));
  const json& joints = r.at(j, "", "joints");
  for (Joint jt : kAllJoints) {
    const std::string p = std::string("/joints/") + to_string(jt);
    const json& jj = r.at(joints, "/joints", to_string(jt));
    const int base = static_cast<int>(jt) * (m + 1);
    const json& mean = r.at(jj, p, "mean");
    C.col(base + m) << r.vector(mean, p + "/mean", "cos", K), r.vector(mean, p + "/mean", "sin", K);
    const json& modes = r.at(jj, p, "modes");
    if (!modes.is_array() || static_cast<int>(modes.size()) != m) {
      r.fail(p + "/modes", "expected an array of " + std::to_string(m) + " modes");
    }
    for (int i = 0; i < m; ++i) {
      const std::string pi = p + "/modes/" + std::to_string(i);
      C.col(base + i) << r.vector(modes[static_cast<std::size_t>(i)], pi, "cos", K),
          r.vector(modes[static_cast<std::size_t>(i)], pi, "sin", K);
    }
  }
  Eigen::MatrixXd EH(kModelEvents, m);
  Eigen::Vector3d Eb;
  std::array<bool, kModelEvents> avail{};
  const json& events = r.at(j, "", "events");
  for (int e = 0; e < kModelEvents; ++e) {
    const std::string p = std::string("/events/") + kEventKeys[e];
    const json& ej = r.at(events, "/events", kEventKeys[e]);
    const json& a = r.at(ej, p, "available");
    if (!a.is_boolean()) r.fail(p + "/available", "expected true/false");
    avail[static_cast<std::size_t>(e)] = a.get<bool>();
    Eb(e) = r.number(ej, p, "mean");
    const Eigen::VectorXd event_modes = r.vector(ej, p, "modes", m);
    // Not for m = 0: Eigen forms the row of a 3 x 0 matrix by offsetting its null data pointer
    // (undefined behaviour, found by fuzzing: tests/fuzz/regressions/model_json).
    if (m > 0) EH.row(e) = event_modes.transpose();
  }
  ModelTrainingStats st;
  const json& tj = r.at(j, "", "training");
  const json& stj = r.at(tj, "/training", "stride_time_s");
  st.stride_time_min_s = r.number(stj, "/training/stride_time_s", "min");
  st.stride_time_max_s = r.number(stj, "/training/stride_time_s", "max");
  st.stride_time_mean_s = r.number(stj, "/training/stride_time_s", "mean");
  if (!(st.stride_time_min_s > 0 && st.stride_time_min_s <= st.stride_time_mean_s &&
        st.stride_time_mean_s <= st.stride_time_max_s)) {
    r.fail("/training/stride_time_s", "need 0 < min <= mean <= max");
  }
  const json& po = r.at(tj, "/training", "phase_offset");
  st.phase_offset_min = r.number(po, "/training/phase_offset", "min");
  st.phase_offset_max = r.number(po, "/training/phase_offset", "max");
  st.phase_offset_mean = r.number(po, "/training/phase_offset", "mean");
  st.latent_min = r.vector(tj, "/training", "latent_min", m);
  st.latent_max = r.vector(tj, "/training", "latent_max", m);
  st.explained_variance = r.vector(tj, "/training", "explained_variance", m);
  st.fourier_fit_rel_rms = r.number(tj, "/training", "fourier_fit_rel_rms");
  st.total_variance = r.number(tj, "/training", "total_variance");

  ModelProvenance pv;
  const json& pj = r.at(j, "", "provenance");
  // Counts through a range check: nlohmann's get<int>() converts 1e300 or 3.5 with a plain
  // cast (undefined behaviour for 1e300, found by fuzzing: tests/fuzz/regressions/model_json).
  const auto count = [&r](const json& v, const std::string& path) {
    if (!v.is_number_integer()) r.fail(path, "expected an integer");
    const auto i = v.get<long long>();
    if (v.is_number_unsigned() ? v.get<unsigned long long>() > static_cast<unsigned long long>(INT_MAX)
                               : (i < INT_MIN || i > INT_MAX)) {
      r.fail(path, "out of the range of int");
    }
    return static_cast<int>(i);
  };
  const auto count_map = [&](const json& v, const std::string& path) {
    if (!v.is_object()) r.fail(path, "expected an object");
    std::map<std::string, int> out;
    for (auto it = v.begin(); it != v.end(); ++it) out[it.key()] = count(*it, path + "/" + it.key());
    return out;
  };
  try {
    const json& files = pj.at("files");
    if (!files.is_array()) r.fail("/provenance/files", "expected an array");
    for (std::size_t i = 0; i < files.size(); ++i) {
      const json& f = files[i];
      pv.files.push_back({f.at("path").get<std::string>(), f.at("sha256").get<std::string>(),
                          count(f.at("strides"), "/provenance/files/" + std::to_string(i) + "/strides")});
    }
    pv.subjects = count(pj.at("subjects"), "/provenance/subjects");
    pv.strides_used = count(pj.at("strides_used"), "/provenance/strides_used");
    pv.strides_missing_ff = count(pj.at("strides_missing").at("FF"), "/provenance/strides_missing/FF");
    pv.strides_missing_ho = count(pj.at("strides_missing").at("HO"), "/provenance/strides_missing/HO");
    pv.strides_missing_to = count(pj.at("strides_missing").at("TO"), "/provenance/strides_missing/TO");
    pv.strides_rejected = count_map(pj.at("strides_rejected"), "/provenance/strides_rejected");
    pv.files_rejected = count_map(pj.at("files_rejected"), "/provenance/files_rejected");
    pv.solver = pj.at("solver").get<std::string>();
    pv.created_utc = pj.at("created_utc").get<std::string>();
    pv.tool_version = pj.at("tool_version").get<std::string>();
    pv.filter_cutoff_hz = pj.at("filter").at("cutoff_hz").get<double>();
    pv.filter_order = count(pj.at("filter").at("order"), "/provenance/filter/order");
    if (pj.contains("adapted_from")) {
      const json& aj = pj.at("adapted_from");
      ModelAdaptation a;
      a.base_model = aj.at("model").get<std::string>();
      a.base_model_sha256 = aj.at("sha256").get<std::string>();
      a.prior_strides = r.number(aj, "/provenance/adapted_from", "prior_strides");
      a.strides = count(aj.at("strides"), "/provenance/adapted_from/strides");
      a.recenter_latent = aj.at("recenter_latent").get<bool>();
      a.base_sigma2 = r.number(aj, "/provenance/adapted_from", "base_sigma2");
      a.base_subjects = count(aj.at("base_subjects"), "/provenance/adapted_from/base_subjects");
      a.base_strides_used = count(aj.at("base_strides_used"), "/provenance/adapted_from/base_strides_used");
      a.created_utc = aj.at("created_utc").get<std::string>();
      pv.adapted_from = a;
    }
  } catch (const json::exception& e) {
    r.fail("/provenance", std::string("malformed: ") + e.what());
  }
  UncertaintyCalibration cal;  // optional: models from before G10 are uncalibrated
  if (j.contains("calibration")) {
    const json& cj = j["calibration"];
    if (!cj.is_object()) r.fail("/calibration", "expected an object");
    cal.angle = r.number(cj, "/calibration", "angle_std_scale");
    cal.velocity = r.number(cj, "/calibration", "velocity_std_scale");
    const json& ej = r.at(cj, "/calibration", "event_std_scale");
    for (GaitEvent e : kAllEvents) cal.event[static_cast<std::size_t>(e)] = r.number(ej, "/calibration/event_std_scale", to_string(e));
    cal.folds = count(r.at(cj, "/calibration", "folds"), "/calibration/folds");
    cal.target = r.number(cj, "/calibration", "target");
    cal.samples = count(r.at(cj, "/calibration", "samples"), "/calibration/samples");
    // Optional (files from before G14): how the factors were learned, shown by model-info.
    for (auto [key, field] : {std::pair{"event_folds", &cal.event_folds}, std::pair{"event_sensor", &cal.event_sensor}}) {
      if (!cj.contains(key)) continue;
      if (!cj[key].is_string()) r.fail(std::string("/calibration/") + key, "expected a string");
      *field = cj[key].get<std::string>();
      const bool printable = std::all_of(field->begin(), field->end(), [](char c) { return c >= 0x20 && c < 0x7f; });
      if (field->size() > 200 || !printable) r.fail(std::string("/calibration/") + key, "expected printable text of at most 200 characters");
    }
  }
  SubjectTiming timing;  // optional (G42): a personal model's event timing
  if (j.contains("subject_timing")) {
    const json& tj = j["subject_timing"];
    if (!tj.is_object()) r.fail("/subject_timing", "expected an object");
    for (Leg leg : {Leg::Left, Leg::Right}) {
      const std::string at = std::string("/subject_timing/") + (leg == Leg::Left ? "L" : "R");
      const json& lj = r.at(tj, "/subject_timing", leg == Leg::Left ? "L" : "R");
      const json& oj = r.at(lj, at, "offset_cycles");
      const json& nj = r.at(lj, at, "events");
      for (GaitEvent e : kAllEvents) {
        timing.offset[static_cast<std::size_t>(leg)][static_cast<std::size_t>(e)] = r.number(oj, at + "/offset_cycles", to_string(e));
        const std::int64_t n = count(r.at(nj, at + "/events", to_string(e)), at + "/events/" + to_string(e));
        if (n > 1000000) r.fail(at + "/events/" + to_string(e), "expected at most 1e6");
        timing.events[static_cast<std::size_t>(leg)][static_cast<std::size_t>(e)] = static_cast<int>(n);
      }
    }
  }
  try {
    const GaitModel model(h, C, EH, Eb, avail, sigma2, st, pv);
    const GaitModel calibrated = cal.calibrated() ? model.with_calibration(cal) : model;
    return timing.known() ? calibrated.with_subject_timing(timing) : calibrated;
  } catch (const std::invalid_argument& e) {
    throw ModelFormatError(source + ": " + e.what());
  }
}

void save_model(const GaitModel& model, const std::string& path) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot open for writing");
    out << model_to_json(model) << "\n";
    out.flush();
    if (!out) throw std::runtime_error(path + ": write failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot rename temporary file into place");
  }
}

GaitModel load_model(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelFormatError(path + ": cannot open model file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return model_from_json(ss.str(), path);
}

}  // namespace gaitcast
