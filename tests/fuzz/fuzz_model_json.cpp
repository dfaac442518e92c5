// libFuzzer target: the model-file loader (model_from_json). Every input must give either a
// ModelFormatError or a model that (1) serializes back to a file that loads to the same text,
// and (2) an estimator and a predictor accept, the way a service uses a loaded model, with a
// finite initial estimate. Corpus: corpus/model_json (models written by model_to_json).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "fuzz_support.hpp"
#include "estimation/estimator.hpp"
#include "model/model_io.hpp"
#include "estimation/predictor.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gaitcast;
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::shared_ptr<const GaitModel> model;
  try {
    model = std::make_shared<const GaitModel>(model_from_json(text, "fuzz.json"));
  } catch (const ModelFormatError& e) {
    GAITCAST_FUZZ_CHECK(std::string(e.what()).rfind("fuzz.json: ", 0) == 0, "error does not name the file");
    fuzz::note(e.what());
    return 0;
  }
  fuzz::note("model: m = " + std::to_string(model->modes()) + ", K = " + std::to_string(model->harmonics()));
  // What a loaded model writes must load again, to the same file.
  const std::string once = model_to_json(*model);
  std::string twice;
  try {
    twice = model_to_json(model_from_json(once, "round-trip"));
  } catch (const ModelFormatError& e) {
    gaitcast::fuzz::fail(__FILE__, __LINE__, std::string("a loaded model does not load after saving: ") + e.what());
  }
  GAITCAST_FUZZ_CHECK(once == twice, "save/load/save changes the file");

  // A model the loader accepts must be usable: the services build these two from it.
  try {
    const GaitEstimator estimator(model, EstimatorConfig{});
    const Predictor predictor(*model);
    GAITCAST_FUZZ_CHECK(estimator.estimate().x.allFinite(), "initial estimate not finite");
    GAITCAST_FUZZ_CHECK(estimator.estimate().P.allFinite(), "initial covariance not finite");
  } catch (const std::invalid_argument& e) {
    gaitcast::fuzz::fail(__FILE__, __LINE__, std::string("loaded model refused by the estimator: ") + e.what());
  }
  return 0;
}
