# gaitcast-dashboard: the live view in the browser (issue 14 item 3). HTTP from Debian's
# cpp-httplib (libcpp-httplib-dev), charts from Debian's libjs-chart.js (served from its file).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB IMPORTED_TARGET cpp-httplib)
if(NOT CPP_HTTPLIB_FOUND)
  message(WARNING "cpp-httplib not found (apt install libcpp-httplib-dev, deploy/install-deps): no gaitcast-dashboard")
  return()
endif()
add_library(gaitcast_dashboard STATIC dashboard_config.cpp dashboard_store.cpp dashboard_page.cpp dashboard_app.cpp)
target_include_directories(gaitcast_dashboard PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(gaitcast_dashboard PUBLIC gaitcast_svc PkgConfig::CPP_HTTPLIB)
add_executable(gaitcast-dashboard main.cpp)
target_link_libraries(gaitcast-dashboard PRIVATE gaitcast_dashboard)
