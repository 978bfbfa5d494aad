# pegnav_add_plugin(SOURCES ... [DEPS ...] [TEST_ONLY | BACKEND] [NO_INSTALL] [OUTPUT_DIR dir]
#                   [MANIFEST file])
# Builds the plugin described by ./manifest.yaml (name, kind, version, summary) as
# pegnav_<name>.so. The registration file writes PEGNAV_PLUGIN(Type); name, version and kind
# come from the manifest, and the kind is checked against the concept the type models.
# BACKEND: the heavy half of a plugin whose registered .so loads it on first use
# (plugin/backend.hpp); it goes to lib/pegnav/backends, which the registry never scans.
# TEST_ONLY: built into lib/pegnav/test_plugins, which nothing scans by default; never installed.
# NO_INSTALL: built with the others but not installed (the test suite's well-behaved plugins).
#
# This file is installed with the package: after find_package(pegnav) the same function builds
# a plugin outside this repository, into <build>/lib/pegnav/plugins (install:
# <prefix>/lib/pegnav/plugins), against the imported pegnav::plugin (the ABI headers). It uses
# no path of pegnav's source or build tree: PEGNAV_PLUGIN_DIR is set only inside pegnav's own build.
function(pegnav_add_plugin)
  cmake_parse_arguments(P "TEST_ONLY;BACKEND;NO_INSTALL" "OUTPUT_DIR;MANIFEST" "SOURCES;DEPS"
                        ${ARGN})
  set(manifest ${CMAKE_CURRENT_SOURCE_DIR}/manifest.yaml)
  if(P_MANIFEST)
    get_filename_component(manifest ${P_MANIFEST} ABSOLUTE BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
  endif()
  if(NOT EXISTS ${manifest})
    message(FATAL_ERROR "${CMAKE_CURRENT_SOURCE_DIR}: plugin folder without manifest.yaml")
  endif()
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${manifest})
  file(STRINGS ${manifest} lines)
  foreach(key name kind version)
    set(m_${key} "")
    foreach(line IN LISTS lines)
      if(line MATCHES "^${key}:[ \t]*\"?([^\"#]*[^\"# \t])\"?")
        set(m_${key} "${CMAKE_MATCH_1}")
      endif()
    endforeach()
    if(m_${key} STREQUAL "")
      message(FATAL_ERROR "${manifest}: missing '${key}:'")
    endif()
  endforeach()
  if(NOT m_kind MATCHES "^(map_source|graph_extractor|frontier_policy|global_planner|motion_controller)$")
    message(FATAL_ERROR "${manifest}: kind '${m_kind}' is not one of map_source, graph_extractor, frontier_policy, global_planner, motion_controller")
  endif()
  set(t pegnav_plugin_${m_name})
  if(P_BACKEND)
    set(t pegnav_backend_${m_name})
  endif()
  add_library(${t} MODULE ${P_SOURCES})
  target_link_libraries(${t} PRIVATE pegnav::plugin ${P_DEPS})
  target_compile_definitions(${t} PRIVATE
    PEGNAV_PLUGIN_NAME="${m_name}" PEGNAV_PLUGIN_VERSION="${m_version}"
    PEGNAV_PLUGIN_KIND=${m_kind})

  # Inside pegnav's build the folders come from cmake/pegnav.cmake; outside it, from this build.
  set(plugin_dir ${PEGNAV_PLUGIN_DIR})
  if(NOT plugin_dir)
    set(plugin_dir ${CMAKE_BINARY_DIR}/lib/pegnav/plugins)
  endif()
  set(install_dir "")
  if(P_OUTPUT_DIR)
    set(dir ${P_OUTPUT_DIR})
  elseif(P_BACKEND)
    get_filename_component(dir ${plugin_dir}/../backends ABSOLUTE)
    set(install_dir lib/pegnav/backends)
  elseif(P_TEST_ONLY)
    set(dir ${PEGNAV_TEST_PLUGIN_DIR})
    if(NOT dir)
      set(dir ${CMAKE_BINARY_DIR}/lib/pegnav/test_plugins)
    endif()
  else()
    set(dir ${plugin_dir})
    set(install_dir lib/pegnav/plugins)
  endif()
  if(NOT P_TEST_ONLY AND NOT P_OUTPUT_DIR)
    # Hosts built here (the CLI, the tests) depend on every plugin (see CMakeLists.txt).
    set_property(GLOBAL APPEND PROPERTY PEGNAV_PLUGINS ${t})
  endif()
  if(install_dir AND NOT P_NO_INSTALL)
    install(TARGETS ${t} LIBRARY DESTINATION ${install_dir})
  endif()
  # lib/pegnav/<folder>/ -> lib/: the pegnav libraries of the same prefix (when the host has
  # not loaded them already, as it has when it dlopens the plugin).
  set_target_properties(${t} PROPERTIES
    PREFIX "pegnav_" OUTPUT_NAME ${m_name}
    LIBRARY_OUTPUT_DIRECTORY ${dir}
    INSTALL_RPATH "$ORIGIN/../.."
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_link_options(${t} PRIVATE -Wl,--no-undefined)
  if(COMMAND pegnav_warnings)
    pegnav_warnings(${t})
  endif()
  set(PEGNAV_LAST_PLUGIN ${t} PARENT_SCOPE)
endfunction()
