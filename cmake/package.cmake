# `cpack -G DEB` (in the build folder): gaitcast_<version>_<arch>.deb (the runtime component:
# services, CLI, example controllers, libgaitcast_client, the Python module, profiles, example
# configurations, systemd units) and gaitcast-dev_<version>_<arch>.deb (headers, the CMake
# package, the core's static libraries, example sources). Installed under /usr; the shared-library
# dependencies come from dpkg-shlibdeps, so every one is a Debian package.
# cpack packages what is built (build first: cmake --build build): without this, its
# preinstall step would build every target, tests and benchmarks included (17 min here).
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
set(CPACK_PACKAGE_NAME gaitcast)
set(CPACK_PACKAGE_VENDOR gaitcast)
set(CPACK_PACKAGE_CONTACT "gaitcast maintainers <gaitcast@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Gait trajectory and event prediction for exoskeletons: Fast DDS services and client library")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
# The units' ExecStart is rewritten with CMAKE_INSTALL_PREFIX at install time
# (cmake/install.cmake): staging through DESTDIR keeps it /usr, not CPack's temporary folder.
set(CPACK_SET_DESTDIR ON)
set(CPACK_INSTALL_PREFIX /usr)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime dev)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME gaitcast)
set(CPACK_DEBIAN_DEV_PACKAGE_NAME gaitcast-dev)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SECTION science)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)
# fastdds: the units' ExecStartPre `fastdds shm clean`; python3: the ctypes module;
# libjs-chart.js: the file gaitcast-dashboard serves to its page; adduser: postinst's gaitcast
# user where systemd-sysusers is absent (a chroot or container without systemd).
set(CPACK_DEBIAN_RUNTIME_PACKAGE_DEPENDS "fastdds-tools, python3, libjs-chart.js, adduser")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_RECOMMENDS "systemd")
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS
    "gaitcast (= ${PROJECT_VERSION}), libeigen3-dev, libnlopt-cxx-dev, nlohmann-json3-dev")
# conffiles: /etc/gaitcast's defaults (cmake/install.cmake), kept when changed, asked on upgrade.
set(CPACK_DEBIAN_RUNTIME_PACKAGE_CONTROL_EXTRA
    ${PROJECT_SOURCE_DIR}/deploy/debian/postinst ${PROJECT_SOURCE_DIR}/deploy/debian/prerm
    ${PROJECT_SOURCE_DIR}/deploy/debian/postrm ${PROJECT_SOURCE_DIR}/deploy/debian/conffiles)
include(CPack)
