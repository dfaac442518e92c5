#pragma once
/// @file dashboard_page.hpp
/// @brief The dashboard's single HTML page (panels drawn with Chart.js from /events).

namespace gaitcast::dashboard {

/// The page served at "/": loads /chart.js, then follows /events (server-sent events).
extern const char* const kDashboardPage;

}  // namespace gaitcast::dashboard
