# Helpers shared by every module, plugin, test and benchmark.

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
# Plugins live relative to the executables: <prefix>/bin/pegnav finds <prefix>/lib/pegnav/plugins.
set(PEGNAV_PLUGIN_DIR ${PROJECT_BINARY_DIR}/lib/pegnav/plugins)
set(PEGNAV_TEST_PLUGIN_DIR ${PROJECT_BINARY_DIR}/lib/pegnav/test_plugins)

# The install layout is fixed, so that every path between its parts can be relative ($ORIGIN
# RPATHs, the registry's plugin folder next to libpegnav_plugin.so) and a prefix can be moved:
#   <prefix>/bin/pegnav, pegnav-train        <prefix>/include/pegnav/<module>/
#   <prefix>/lib/libpegnav_<module>.so.*     <prefix>/lib/pegnav/{plugins,backends,models}/
#   <prefix>/lib/cmake/pegnav/               <prefix>/lib/pkgconfig/pegnav.pc
set(PEGNAV_INSTALL_BINDIR bin)
set(PEGNAV_INSTALL_LIBDIR lib)
set(PEGNAV_INSTALL_INCLUDEDIR include)
# Executables in bin/ and libraries in lib/ both find lib/ so (plugins set their own).
set(CMAKE_INSTALL_RPATH "$ORIGIN/../lib")

function(pegnav_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wnon-virtual-dtor)
  if(PEGNAV_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# pegnav_add_module(<name> [SOURCES ...] [PUBLIC_DEPS ...] [PRIVATE_DEPS ...] [INTERNAL])
# Creates pegnav_<name> (alias pegnav::<name>) with include/ as its public header surface: a
# shared library with a versioned SONAME, installed and exported as pegnav::<name>
# (pegnav_export). INTERNAL: a static library for this build's executables only, not installed.
function(pegnav_add_module name)
  cmake_parse_arguments(M "INTERNAL" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(t pegnav_${name})
  set(include_dir ${CMAKE_CURRENT_SOURCE_DIR}/include)
  if(M_SOURCES)
    if(M_INTERNAL)
      add_library(${t} STATIC ${M_SOURCES})
    else()
      add_library(${t} SHARED ${M_SOURCES})
    endif()
    target_link_libraries(${t} PUBLIC ${M_PUBLIC_DEPS} PRIVATE ${M_PRIVATE_DEPS})
    target_compile_features(${t} PUBLIC cxx_std_20)
    pegnav_warnings(${t})
  else()
    add_library(${t} INTERFACE)
    target_link_libraries(${t} INTERFACE ${M_PUBLIC_DEPS})
    target_compile_features(${t} INTERFACE cxx_std_20)
  endif()
  add_library(pegnav::${name} ALIAS ${t})
  if(M_INTERNAL)
    target_include_directories(${t} PUBLIC ${include_dir})
  else()
    pegnav_export(${t} INCLUDE_DIR ${include_dir})
  endif()
endfunction()

# pegnav_export(<target> [INCLUDE_DIR <dir>])
# Installs a library into lib/ and the pegnav package as pegnav::<target without "pegnav_">
# (find_package(pegnav) then provides it). A shared library gets the project's SONAME and finds
# its siblings through $ORIGIN. INCLUDE_DIR becomes its public include directory (that folder in
# the build tree, <prefix>/include once installed) and its contents are installed into include/.
# Adding a library to the package is one line after add_library: pegnav_export(pegnav_c ...).
function(pegnav_export target)
  cmake_parse_arguments(E "" "INCLUDE_DIR" "" ${ARGN})
  get_target_property(type ${target} TYPE)
  set(scope PUBLIC)
  if(type STREQUAL "INTERFACE_LIBRARY")
    set(scope INTERFACE)
  endif()
  if(E_INCLUDE_DIR)
    target_include_directories(${target} ${scope}
      $<BUILD_INTERFACE:${E_INCLUDE_DIR}> $<INSTALL_INTERFACE:${PEGNAV_INSTALL_INCLUDEDIR}>)
    install(DIRECTORY ${E_INCLUDE_DIR}/ DESTINATION ${PEGNAV_INSTALL_INCLUDEDIR})
  endif()
  string(REGEX REPLACE "^pegnav_" "" export_name ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
  if(type STREQUAL "SHARED_LIBRARY")
    set_target_properties(${target} PROPERTIES
      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR} INSTALL_RPATH "$ORIGIN")
    set_property(GLOBAL APPEND PROPERTY PEGNAV_EXPORTED_LIBRARIES ${target})
  endif()
  install(TARGETS ${target} EXPORT pegnavTargets
    LIBRARY DESTINATION ${PEGNAV_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${PEGNAV_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${PEGNAV_INSTALL_BINDIR})
endfunction()

# pegnav_add_tests(<name> SOURCES ... DEPS ...): one Catch2 binary, one ctest per test case.
function(pegnav_add_tests name)
  if(NOT PEGNAV_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(T "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE pegnav_test_main pegnav_test_support ${T_DEPS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  pegnav_warnings(${name})
  # "-w NoTests": a ctest whose filter matches no test case fails instead of passing empty
  # (a ';' in a test name splits it into two filters that match nothing).
  catch_discover_tests(${name} TEST_PREFIX "${name}:" EXTRA_ARGS -w NoTests
    PROPERTIES ENVIRONMENT "PEGNAV_PLUGIN_PATH=")
endfunction()

# pegnav_add_plugin: the same function that out-of-tree plugins get from find_package(pegnav).
include(${CMAKE_CURRENT_LIST_DIR}/pegnav_plugin.cmake)
