# Helpers shared by every module, plugin, test and benchmark.

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
# Plugins live relative to the executables: <prefix>/bin/pegnav finds <prefix>/lib/pegnav/plugins.
set(PEGNAV_PLUGIN_DIR ${PROJECT_BINARY_DIR}/lib/pegnav/plugins)
set(PEGNAV_TEST_PLUGIN_DIR ${PROJECT_BINARY_DIR}/lib/pegnav/test_plugins)

function(pegnav_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wnon-virtual-dtor)
  if(PEGNAV_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# pegnav_add_module(<name> [SOURCES ...] [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Creates pegnav_<name> (alias pegnav::<name>) with include/ as its public header surface.
function(pegnav_add_module name)
  cmake_parse_arguments(M "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(t pegnav_${name})
  if(M_SOURCES)
    add_library(${t} STATIC ${M_SOURCES})
    target_include_directories(${t} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(${t} PUBLIC ${M_PUBLIC_DEPS} PRIVATE ${M_PRIVATE_DEPS})
    pegnav_warnings(${t})
  else()
    add_library(${t} INTERFACE)
    target_include_directories(${t} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(${t} INTERFACE ${M_PUBLIC_DEPS})
  endif()
  add_library(pegnav::${name} ALIAS ${t})
endfunction()

# pegnav_add_tests(<name> SOURCES ... DEPS ...): one Catch2 binary, one ctest per test case.
function(pegnav_add_tests name)
  if(NOT PEGNAV_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(T "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE pegnav_test_main ${T_DEPS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  pegnav_warnings(${name})
  # "-w NoTests": a ctest whose filter matches no test case fails instead of passing empty
  # (a ';' in a test name splits it into two filters that match nothing).
  catch_discover_tests(${name} TEST_PREFIX "${name}:" EXTRA_ARGS -w NoTests
    PROPERTIES ENVIRONMENT "PEGNAV_PLUGIN_PATH=")
endfunction()

# pegnav_add_plugin(SOURCES ... [DEPS ...] [TEST_ONLY | BACKEND] [OUTPUT_DIR dir])
# Builds the plugin described by ./manifest.yaml (name, kind, version, summary) as
# pegnav_<name>.so. The registration file writes PEGNAV_PLUGIN(Type); name, version and kind
# come from the manifest, and the kind is checked against the concept the type models.
# BACKEND: the heavy half of a plugin whose registered .so loads it on first use
# (core/plugin_backend.hpp); it goes to lib/pegnav/backends, which the registry never scans.
function(pegnav_add_plugin)
  cmake_parse_arguments(P "TEST_ONLY;BACKEND" "OUTPUT_DIR" "SOURCES;DEPS" ${ARGN})
  set(manifest ${CMAKE_CURRENT_SOURCE_DIR}/manifest.yaml)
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
  target_link_libraries(${t} PRIVATE pegnav::core ${P_DEPS})
  target_compile_definitions(${t} PRIVATE
    PEGNAV_PLUGIN_NAME="${m_name}" PEGNAV_PLUGIN_VERSION="${m_version}"
    PEGNAV_PLUGIN_KIND=${m_kind})
  if(P_OUTPUT_DIR)
    set(dir ${P_OUTPUT_DIR})
  elseif(P_BACKEND)
    set(dir ${PROJECT_BINARY_DIR}/lib/pegnav/backends)
    set_property(GLOBAL APPEND PROPERTY PEGNAV_PLUGINS ${t})
    install(TARGETS ${t} LIBRARY DESTINATION lib/pegnav/backends)
  elseif(P_TEST_ONLY)
    set(dir ${PEGNAV_TEST_PLUGIN_DIR})
  else()
    set(dir ${PEGNAV_PLUGIN_DIR})
    set_property(GLOBAL APPEND PROPERTY PEGNAV_PLUGINS ${t})
    install(TARGETS ${t} LIBRARY DESTINATION lib/pegnav/plugins)
  endif()
  set_target_properties(${t} PROPERTIES
    PREFIX "pegnav_" OUTPUT_NAME ${m_name}
    LIBRARY_OUTPUT_DIRECTORY ${dir}
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_link_options(${t} PRIVATE -Wl,--no-undefined)
  pegnav_warnings(${t})
  set(PEGNAV_LAST_PLUGIN ${t} PARENT_SCOPE)
endfunction()
