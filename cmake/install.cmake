# `cmake --install`: the binary, every module's static library and headers (sketchnav_add_module),
# and a CMake package: find_package(sketchnav) gives the targets sketchnav::<module>.
include(CMakePackageConfigHelpers)
set(SKETCHNAV_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/sketchnav)
install(TARGETS sketchnav_dxflib EXPORT sketchnavTargets)
install(EXPORT sketchnavTargets NAMESPACE sketchnav:: DESTINATION ${SKETCHNAV_CMAKE_DIR})
configure_package_config_file(cmake/sketchnavConfig.cmake.in
  ${PROJECT_BINARY_DIR}/sketchnavConfig.cmake INSTALL_DESTINATION ${SKETCHNAV_CMAKE_DIR})
# 0.x: a new minor version may change the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/sketchnavConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/sketchnavConfig.cmake
              ${PROJECT_BINARY_DIR}/sketchnavConfigVersion.cmake
        DESTINATION ${SKETCHNAV_CMAKE_DIR})
