// After warm-up, a condensed estimator step plus a prediction allocates nothing in the
// project's own code (issue: speed). malloc is interposed; each allocation is attributed by
// its caller's shared object, so NLopt's own per-call allocations are measured and reported.
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <memory>

#include "estimation/estimator.hpp"
#include "estimation/predictor.hpp"
#include "model_fixture.hpp"
#include "model_walk.hpp"

extern "C" void* __libc_malloc(size_t);
extern "C" void* __libc_calloc(size_t, size_t);
extern "C" void* __libc_realloc(void*, size_t);
extern "C" void* __libc_memalign(size_t, size_t);

namespace {
bool g_counting = false;
thread_local bool g_inside = false;
long g_self = 0, g_nlopt = 0, g_other = 0;
void* g_last_self_caller = nullptr;

void record(void* caller) {
  if (!g_counting || g_inside) return;
  g_inside = true;
  Dl_info info{};
  if (dladdr(caller, &info) && info.dli_fname) {
    if (std::strstr(info.dli_fname, "nlopt")) {
      ++g_nlopt;
    } else if (std::strstr(info.dli_fname, "libstdc++") || std::strstr(info.dli_fname, "libc.so") ||
               std::strstr(info.dli_fname, "libm.so")) {
      ++g_other;  // operator new & co: called from somewhere in our code or inline nlopt.hpp
    } else {
      ++g_self;
      g_last_self_caller = caller;
    }
  } else {
    ++g_self;
  }
  g_inside = false;
}
}  // namespace

extern "C" void* malloc(size_t n) {
  record(__builtin_return_address(0));
  return __libc_malloc(n);
}
extern "C" void* calloc(size_t a, size_t b) {
  record(__builtin_return_address(0));
  return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, size_t n) {
  record(__builtin_return_address(0));
  return __libc_realloc(p, n);
}
extern "C" int posix_memalign(void** p, size_t align, size_t n) {
  record(__builtin_return_address(0));
  *p = __libc_memalign(align, n);
  return *p ? 0 : 12;
}

namespace gaitcast {
namespace {

TEST(NoAllocation, CondensedStepAndPredictionAfterWarmUp) {
  auto model = std::make_shared<GaitModel>(testing::make_random_model(10, 8, 3));
  const Eigen::VectorXd xs = Eigen::VectorXd::LinSpaced(10, -1.0, 1.0);
  const auto w = testing::make_model_walk(*model, xs, 6.0, 100.0, [](double) { return 0.9; }, 0.3, 0.5, 0.05);
  EstimatorConfig cfg;  // Table II: m = 10 (model), N = 10
  GaitEstimator est(model, cfg);
  Predictor pred(*model);
  HorizonPrediction hp;
  EventPrediction ep;
  const Vector6 angle = Vector6::Zero();
  const std::size_t warm = 200;
  for (std::size_t i = 0; i < warm; ++i) est.step(w.samples[i]);
  ASSERT_TRUE(est.estimate().locked());

  g_self = g_nlopt = g_other = 0;
  g_counting = true;
  std::size_t steps = 0;
  for (std::size_t i = warm; i < w.samples.size(); ++i, ++steps) {
    est.step(w.samples[i]);
    pred.predict(est.estimate(), angle, 0.5, hp);
    pred.predict_events(est.estimate(), ep);
  }
  g_counting = false;
  ASSERT_TRUE(est.estimate().locked());
  Dl_info info{};
  const bool named = g_last_self_caller && dladdr(g_last_self_caller, &info) && info.dli_sname;
  EXPECT_EQ(g_self, 0) << "allocations from the project's own code, last from "
                       << (named ? info.dli_sname : "?") << " at " << g_last_self_caller;
  EXPECT_EQ(g_other, 0) << "operator new / libc allocations on the step path";
  const double nlopt_per_step = static_cast<double>(g_nlopt) / static_cast<double>(steps);
  std::printf("NLopt's own allocations: %ld over %zu steps (%.2f per step)\n", g_nlopt, steps, nlopt_per_step);
  RecordProperty("nlopt_allocations_per_step", std::to_string(nlopt_per_step));
}

}  // namespace
}  // namespace gaitcast
