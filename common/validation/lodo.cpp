#include "validation/lodo.hpp"

#include <chrono>
#include <set>
#include <stdexcept>

namespace gaitcast::validation {

std::vector<LodoFold> run_lodo(const std::vector<NamedDataset>& sets, const ValidationConfig& cfg) {
  if (sets.size() < 2)
    throw std::invalid_argument("leave-one-data-set-out needs at least 2 data folders, got " + std::to_string(sets.size()));
  std::set<std::string> names;
  for (const NamedDataset& s : sets)
    if (!names.insert(s.name).second) throw std::invalid_argument("leave-one-data-set-out: data set '" + s.name + "' given twice");
  std::vector<LodoFold> folds;
  for (std::size_t k = 0; k < sets.size(); ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    LodoFold fold;
    fold.held_out = sets[k].name;
    Dataset train;
    for (std::size_t i = 0; i < sets.size(); ++i) {
      if (i == k) continue;
      fold.trained_on.push_back(sets[i].name);
      train.trials.insert(train.trials.end(), sets[i].data.trials.begin(), sets[i].data.trials.end());
      train.report.entries.insert(train.report.entries.end(), sets[i].data.report.entries.begin(),
                                  sets[i].data.report.entries.end());
    }
    if (cfg.progress) cfg.progress("data set " + std::to_string(k + 1) + "/" + std::to_string(sets.size()) + ": held out " + fold.held_out);
    auto model = std::make_shared<const GaitModel>(calibrated(train_model(train, cfg.training), train, cfg));
    ValidationConfig fold_cfg = cfg;  // the peers are fitted on the same training sets (G21-G22)
    if (fold_cfg.peers.enabled) fold_cfg.peers.fixed_model_training = std::make_shared<const Dataset>(train);
    fold.result = run_fixed_model(sets[k].data, model, fold_cfg);
    fold.result.protocol = Protocol::Lodo;
    fold.result.model_path = "trained on the other data sets";
    Fold info;
    info.held_out = fold.held_out;
    for (std::size_t i = 0; i < sets[k].data.trials.size(); ++i) info.test.push_back(i);
    for (const auto& file : model->provenance().files) info.training_files.push_back(file.path);
    info.calibration = model->calibration();
    fold.result.folds.push_back(std::move(info));
    fold.result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    folds.push_back(std::move(fold));
  }
  return folds;
}

}  // namespace gaitcast::validation
