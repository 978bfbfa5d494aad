# The installed package: pegnavConfig.cmake with the exported targets (pegnav::<module>, added by
# pegnav_export), its version file, pegnav_add_plugin for out-of-tree plugins, and pegnav.pc.
# Included last, once every library has joined the export set. Nothing here names a path of the
# source or build tree: the package is relocatable (PACKAGE_PREFIX_DIR, pcfiledir, $ORIGIN).
include(CMakePackageConfigHelpers)

set(_pegnav_cmake_dir ${PEGNAV_INSTALL_LIBDIR}/cmake/pegnav)
install(EXPORT pegnavTargets NAMESPACE pegnav:: DESTINATION ${_pegnav_cmake_dir})
configure_package_config_file(cmake/pegnavConfig.cmake.in
  ${PROJECT_BINARY_DIR}/package/pegnavConfig.cmake INSTALL_DESTINATION ${_pegnav_cmake_dir})
# The SONAME carries the major version only, so any 1.x.y satisfies a request for 1.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/package/pegnavConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/package/pegnavConfig.cmake
              ${PROJECT_BINARY_DIR}/package/pegnavConfigVersion.cmake
              cmake/pegnav_plugin.cmake
        DESTINATION ${_pegnav_cmake_dir})

# pkg-config: every exported library, dependents first.
get_property(_pegnav_libs GLOBAL PROPERTY PEGNAV_EXPORTED_LIBRARIES)
list(REVERSE _pegnav_libs)
set(PEGNAV_PC_LIBS "")
foreach(_l IN LISTS _pegnav_libs)
  string(APPEND PEGNAV_PC_LIBS " -l${_l}")
endforeach()
configure_file(cmake/pegnav.pc.in ${PROJECT_BINARY_DIR}/package/pegnav.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/package/pegnav.pc DESTINATION ${PEGNAV_INSTALL_LIBDIR}/pkgconfig)
