# The installed CMake package: find_package(maxinfo [VERSION] COMPONENTS core gp bandits tabular
# deep) gives imported targets maxinfo::core, maxinfo::gp, ... carrying their dependencies.
set(MAXINFO_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/maxinfo)
set(MAXINFO_COMPONENTS core gp bandits tabular)
if(MAXINFO_WITH_DEEP)
  list(APPEND MAXINFO_COMPONENTS deep)
endif()
foreach(c ${MAXINFO_COMPONENTS})
  install(EXPORT maxinfo-${c}-targets NAMESPACE maxinfo:: DESTINATION ${MAXINFO_CMAKE_DIR}
          COMPONENT ${c})
endforeach()
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/maxinfoConfig.cmake.in
  ${PROJECT_BINARY_DIR}/maxinfoConfig.cmake INSTALL_DESTINATION ${MAXINFO_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/maxinfoConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/maxinfoConfig.cmake ${PROJECT_BINARY_DIR}/maxinfoConfigVersion.cmake
        DESTINATION ${MAXINFO_CMAKE_DIR} COMPONENT core)

# `cpack -G DEB` in a build folder: one maxinfo_VERSION_ARCH.deb of everything `cmake --install`
# puts in place (libraries, headers, the CMake package, the CLI, assets, the Python module),
# installed under /usr. Its runtime libraries come from dpkg-shlibdeps; the -dev packages are what
# find_package(maxinfo) needs to build against it, and gnuplot draws the CLI's plots.
# scripts/package.sh builds it and checks it; a Release build without debug information keeps it
# small (the nodeep preset's: docs/library.md).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME maxinfo)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION} (MaxInfoRL): C++ library and CLI")
set(CPACK_PACKAGE_CONTACT "maxinfo developers <maxinfo@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(MAXINFO_DEB_DEPENDS
    "libeigen3-dev (>= 3.4), libnlopt-cxx-dev, libyaml-cpp-dev, nlohmann-json3-dev, gnuplot-nox")
if(MAXINFO_WITH_DEEP)
  string(APPEND MAXINFO_DEB_DEPENDS ", libmujoco-dev, libtorch-dev")
endif()
set(CPACK_DEBIAN_PACKAGE_DEPENDS "${MAXINFO_DEB_DEPENDS}")
include(CPack)
