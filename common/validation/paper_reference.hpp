#pragma once
/// @file paper_reference.hpp
/// @brief The paper's own numbers (Tanghe et al., §V–VI), transcribed for side-by-side tables.

#include "validation/metrics.hpp"

namespace gaitcast::validation::paper {

struct Cell {
  double mean_pct, std_pct;
};
/// Table III, [joint][signal][horizon A/B/C]: mean (std) of predicted - measured in % of the
/// signal's range in the trial.
using Table3 = Cell[kJointsPerLeg][kSignals][kHorizons];

/// "Without exoskeleton": 28 subjects, treadmill 2–5 km/h, 28-fold LOSO.
inline constexpr Table3 kTable3NoExo{
    {
     {{-0.1, 4.9}, {-0.5, 9.1}, {-0.0, 7.4}},  // hip q
     {{-0.3, 7.0}, {0.3, 8.0}, {0.3, 9.0}},  // hip qdot
     {{-0.2, 9.8}, {-0.1, 10.9}, {-0.4, 12.1}},  // hip qddot
     {{0.2, 12.1}, {-0.0, 12.7}, {-0.3, 13.7}},  // hip jerk
    },
    {
     {{0.3, 4.4}, {-0.1, 8.7}, {-0.1, 8.8}},  // knee q
     {{0.4, 4.5}, {-0.1, 6.7}, {-0.1, 8.5}},  // knee qdot
     {{0.0, 6.3}, {0.4, 8.7}, {0.7, 10.5}},  // knee qddot
     {{-0.3, 8.4}, {-0.0, 9.7}, {0.2, 11.2}},  // knee jerk
    },
    {
     {{0.4, 8.8}, {0.1, 15.1}, {-0.2, 9.4}},  // ankle q
     {{0.4, 7.8}, {0.1, 9.3}, {0.1, 10.7}},  // ankle qdot
     {{-0.1, 8.8}, {0.0, 10.7}, {0.2, 12.5}},  // ankle qddot
     {{-0.3, 9.7}, {-0.0, 11.6}, {0.2, 13.3}},  // ankle jerk
    },
};

/// "With exoskeleton": 5 subjects, 2 km/h, model trained on all of dataset 1.
inline constexpr Table3 kTable3Exo{
    {
     {{-0.2, 9.2}, {-0.6, 14.7}, {-0.6, 10.6}},  // hip q
     {{-0.3, 12.2}, {0.1, 13.6}, {-0.3, 14.3}},  // hip qdot
     {{0.1, 14.9}, {-0.1, 15.6}, {-0.3, 16.9}},  // hip qddot
     {{0.1, 15.1}, {0.2, 15.2}, {-0.2, 15.9}},  // hip jerk
    },
    {
     {{0.2, 7.2}, {0.0, 13.1}, {0.6, 12.0}},  // knee q
     {{0.4, 8.0}, {-0.4, 10.5}, {-0.7, 11.8}},  // knee qdot
     {{-0.0, 10.8}, {0.4, 13.7}, {0.4, 14.8}},  // knee qddot
     {{-0.3, 12.6}, {-0.1, 14.0}, {0.3, 14.4}},  // knee jerk
    },
    {
     {{1.6, 19.2}, {1.0, 28.5}, {-0.4, 14.5}},  // ankle q
     {{0.6, 13.3}, {0.0, 14.0}, {0.2, 14.9}},  // ankle qdot
     {{-0.4, 13.2}, {-0.0, 14.2}, {0.7, 15.7}},  // ankle qddot
     {{-0.0, 13.1}, {-0.0, 13.6}, {0.1, 14.5}},  // ankle jerk
    },
};

/// Fig. 6 / §VI text (the box values themselves are only drawn, not printed):
/// without exoskeleton |median| < 9 ms for every event; with exoskeleton median IC 15 ms,
/// TO 33 ms, HO "on average only 19 ms" with 56 of 689 HO predictions beyond 1 s (eq. 36).
inline constexpr double kFig6NoExoMaxAbsMedianMs = 9.0;
inline constexpr double kFig6ExoMedianIcMs = 15.0;
inline constexpr double kFig6ExoMedianToMs = 33.0;
inline constexpr double kFig6ExoHoMs = 19.0;
inline constexpr int kFig6ExoHoOutliers = 56;
inline constexpr int kFig6ExoHoCount = 689;
/// Fig. 7 / abstract: without exoskeleton the spread falls by 5–30 % with the latent
/// variables (ratios 0.70–0.95); with exoskeleton trajectories up to 20 % lower (jerk not
/// improved), FF IQR -30 %, other events' IQR +30 to +50 %.
inline constexpr double kFig7NoExoRatioLo = 0.70, kFig7NoExoRatioHi = 0.95;
/// §VI: estimation + prediction took 6 ms per instant on average (i7-4800MQ, 2.7 GHz).
inline constexpr double kStepTimeMeanMs = 6.0;

}  // namespace gaitcast::validation::paper
