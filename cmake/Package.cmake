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
