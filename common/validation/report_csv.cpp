// CSV files for the figure script (services/cli/plot_validation.py) and for anyone who wants
// the raw numbers. NaN is written as an empty cell.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "validation/peers/peer_report.hpp"
#include "validation/report.hpp"

namespace gaitcast::validation {

namespace {

class Csv {
 public:
  Csv(const std::string& dir, const std::string& name, const std::string& header) : path_(dir + "/" + name), f_(path_) {
    if (!f_) throw std::runtime_error("cannot write " + path_);
    f_ << header << '\n';
  }
  ~Csv() { f_.flush(); }
  Csv& num(double x) {
    sep();
    if (std::isfinite(x)) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.6g", x);
      f_ << buf;
    }
    return *this;
  }
  Csv& integer(long long x) {
    sep();
    f_ << x;
    return *this;
  }
  Csv& str(const std::string& s) {
    sep();
    f_ << s;
    return *this;
  }
  void end() {
    f_ << '\n';
    first_ = true;
    if (!f_) throw std::runtime_error("write failed: " + path_);
  }

 private:
  void sep() {
    if (!first_) f_ << ',';
    first_ = false;
  }
  std::string path_;
  std::ofstream f_;
  bool first_ = true;
};

const char* model_name(int m) { return m == 0 ? "latent" : "baseline"; }

void write_trajectory(const ValidationResult& res, const std::string& dir) {
  Csv c(dir, "trajectory.csv", "model,block,joint,signal,horizon,mean_pct,std_pct,n");
  for (int m = 0; m < 2; ++m) {
    const ModelRun& run = m == 0 ? res.latent : res.baseline;
    for (int b = 0; b < 2; ++b) {
      const MetricBlock& blk = b == 0 ? run.main : run.warmup;
      for (Joint jt : kAllJoints)
        for (Signal s : kAllSignals)
          for (int h = 0; h < kHorizons; ++h) {
            const Moments& mo = blk.trajectory.at(jt, s, h);
            c.str(model_name(m)).str(b == 0 ? "main" : "warmup").str(to_string(jt)).str(to_string(s));
            c.str(horizon_key(h)).num(mo.mean()).num(mo.std()).integer(mo.n()).end();
          }
    }
  }
}

void write_events(const ValidationResult& res, const std::string& dir) {
  Csv c(dir, "event_errors.csv", "model,block,rule,trial,subject,leg,event,t_event_s,t_query_s,predicted_s,error_ms,std_ms");
  Csv s(dir, "event_summary.csv", "model,block,rule,event,n,median_ms,q25_ms,q75_ms,p05_ms,p95_ms,iqr_ms,outliers_over_1s");
  for (int m = 0; m < 2; ++m) {
    const ModelRun& run = m == 0 ? res.latent : res.baseline;
    for (int b = 0; b < 2; ++b) {
      const MetricBlock& blk = b == 0 ? run.main : run.warmup;
      for (int r = 0; r < kRules; ++r) {
        for (const EventError& e : blk.events[static_cast<std::size_t>(r)]) {
          const TrialInfo& t = res.trials[static_cast<std::size_t>(e.trial)];
          c.str(model_name(m)).str(b == 0 ? "main" : "warmup").str(rule_key(r)).str(t.name).str(t.subject);
          c.str(e.leg == Leg::Left ? "L" : "R").str(to_string(e.event)).num(e.t_event_s).num(e.t_query_s);
          c.num(e.predicted_s).num(e.error_ms()).num(e.std_s * 1000.0).end();
        }
        for (GaitEvent ev : kAllEvents) {
          const EventSummary es = summarize_event_errors(blk.event_errors_ms(r, ev));
          if (es.n == 0) continue;
          s.str(model_name(m)).str(b == 0 ? "main" : "warmup").str(rule_key(r)).str(to_string(ev)).integer(es.n);
          s.num(es.median_ms).num(es.q25_ms).num(es.q75_ms).num(es.p05_ms).num(es.p95_ms).num(es.iqr_ms());
          s.integer(es.outliers_over_1s).end();
        }
      }
    }
  }
}

void write_ratios(const ValidationResult& res, const std::string& dir) {
  Csv c(dir, "ratios.csv", "kind,name,latent,baseline,ratio");
  for (Joint jt : kAllJoints)
    for (Signal s : kAllSignals)
      for (int h = 0; h < kHorizons; ++h) {
        const double a = res.latent.main.trajectory.at(jt, s, h).std();
        const double b = res.baseline.main.trajectory.at(jt, s, h).std();
        c.str("trajectory_std").str(std::string(to_string(jt)) + "/" + to_string(s) + "/" + horizon_key(h));
        c.num(a).num(b).num(a / b).end();
      }
  const int rule = static_cast<int>(res.config.run.predictor.rule);
  for (GaitEvent ev : kAllEvents) {
    const EventSummary a = summarize_event_errors(res.latent.main.event_errors_ms(rule, ev));
    const EventSummary b = summarize_event_errors(res.baseline.main.event_errors_ms(rule, ev));
    if (a.n == 0 || b.n == 0) continue;
    c.str("event_iqr").str(to_string(ev)).num(a.iqr_ms()).num(b.iqr_ms()).num(a.iqr_ms() / b.iqr_ms()).end();
  }
}

void write_instants(const ValidationResult& res, const std::string& dir) {
  Csv c(dir, "instants.csv",
        "trial,t_s,mode,warmup,v,s_l,s_r,true_phase_l,true_phase_r,"
        "knee_l_meas_now,ttic_l_nextcycle,ttic_l_grace,ttic_l_std,ttic_l_true,ttic_r_nextcycle,ttic_r_grace,ttic_r_std,ttic_r_true,"
        "knee_l_target_0.1,knee_l_pred_0.1,knee_l_std_0.1,knee_l_meas_0.1,"
        "knee_l_target_0.5,knee_l_pred_0.5,knee_l_std_0.5,knee_l_meas_0.5,"
        "knee_l_target_1.0,knee_l_pred_1.0,knee_l_std_1.0,knee_l_meas_1.0");
  for (const InstantRecord& r : res.instants) {
    c.str(res.trials[static_cast<std::size_t>(r.trial)].name).num(r.t_s).str(to_string(r.mode)).integer(r.warmup);
    c.num(r.v).num(r.s_l).num(r.s_r).num(r.true_phase[0]).num(r.true_phase[1]).num(r.knee_meas_now);
    for (int l = 0; l < kLegs; ++l) c.num(r.ttic_pred[0][l]).num(r.ttic_pred[1][l]).num(r.ttic_std[l]).num(r.ttic_true[l]);
    for (int h = 0; h < kHorizons; ++h) c.num(r.knee_target[h]).num(r.knee_pred[h]).num(r.knee_std[h]).num(r.knee_meas[h]);
    c.end();
  }
}

void write_snapshots_and_trials(const ValidationResult& res, const std::string& dir) {
  {
    Csv c(dir, "fig4_snapshots.csv", "trial,t_pred_s,t_target_s,predicted,std,measured");
    for (const SnapshotPoint& p : res.snapshots) {
      c.str(res.trials[static_cast<std::size_t>(p.trial)].name).num(p.t_pred_s).num(p.t_target_s);
      c.num(p.predicted).num(p.std).num(p.measured).end();
    }
  }
  Csv c(dir, "trials.csv", "trial,subject,fold,duration_s,rate_hz,strides,warmup_end_s,input_delay_s,figure,failure");
  for (std::size_t i = 0; i < res.trials.size(); ++i) {
    const TrialInfo& t = res.trials[i];
    c.str(t.name).str(t.subject).integer(t.fold).num(t.duration_s).num(t.rate_hz).integer(t.strides);
    c.num(t.warmup_end_s).num(t.input_delay_s).integer(static_cast<int>(i) == res.figure_trial);
    std::string f = t.failure;
    for (char& ch : f)
      if (ch == ',' || ch == '\n') ch = ';';
    c.str(f).end();
  }
}

}  // namespace

void write_csvs(const ValidationResult& res, const std::string& dir) {
  write_trajectory(res, dir);
  write_events(res, dir);
  write_ratios(res, dir);
  write_instants(res, dir);
  write_snapshots_and_trials(res, dir);
  write_peers_csv(res, dir);
}

}  // namespace gaitcast::validation
