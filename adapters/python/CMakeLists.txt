# The Python package `pegnav` (pybind11): build/python/pegnav/ in the build tree (importable
# with PYTHONPATH=build/python), <prefix>/<the interpreter's Debian site folder>/pegnav once
# installed (e.g. <prefix>/lib/python3/dist-packages/pegnav). The extension finds the pegnav
# libraries through its RPATH and the plugins the way every pegnav program does: next to
# libpegnav_plugin (<lib>/pegnav/plugins), then PEGNAV_PLUGIN_PATH. docs/python.md.

set(_py_out ${PROJECT_BINARY_DIR}/python/pegnav)

# Where the interpreter keeps distribution packages under a prefix, relative to it: Debian's
# scheme (deb_system: lib/python3/dist-packages), else the standard one.
execute_process(
  COMMAND ${Python_EXECUTABLE} -c
    "import sysconfig as s; n = 'deb_system' if 'deb_system' in s.get_scheme_names() else 'posix_prefix'; print(s.get_path('platlib', n, {'base': '', 'platbase': ''}).lstrip('/'))"
  OUTPUT_VARIABLE PEGNAV_PYTHON_SITE_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
set(PEGNAV_PYTHON_SITE_DIR ${PEGNAV_PYTHON_SITE_DIR} CACHE STRING
    "Python site folder, relative to the install prefix")
file(RELATIVE_PATH _py_to_lib /x/${PEGNAV_PYTHON_SITE_DIR}/pegnav /x/${PEGNAV_INSTALL_LIBDIR})

# NO_EXTRAS: no LTO (it took minutes of serial link time for no measurable gain).
pybind11_add_module(pegnav_python MODULE NO_EXTRAS src/module.cpp src/env.cpp)
target_link_libraries(pegnav_python PRIVATE pegnav::nav pegnav::mapgen fmt::fmt)
set_target_properties(pegnav_python PROPERTIES
  OUTPUT_NAME _pegnav
  LIBRARY_OUTPUT_DIRECTORY ${_py_out}
  INSTALL_RPATH "$ORIGIN/${_py_to_lib}")
pegnav_warnings(pegnav_python)

# The pure-Python part next to the extension (copied again whenever a file changes).
set(_py_files pegnav/__init__.py pegnav/sim.py)
foreach(_f IN LISTS _py_files)
  configure_file(${_f} ${PROJECT_BINARY_DIR}/python/${_f} COPYONLY)
endforeach()

install(TARGETS pegnav_python LIBRARY DESTINATION ${PEGNAV_PYTHON_SITE_DIR}/pegnav)
install(FILES ${_py_files} DESTINATION ${PEGNAV_PYTHON_SITE_DIR}/pegnav)

if(PEGNAV_BUILD_TESTS)
  # pytest, with the package of this build tree and only its plugins.
  add_test(NAME python:pytest
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python:pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PEGNAV_PLUGIN_PATH="
    TIMEOUT 900)
  # The examples (examples/python), short runs.
  set(_ex ${PROJECT_SOURCE_DIR}/examples/python)
  add_test(NAME examples:python_random_env
           COMMAND ${Python_EXECUTABLE} ${_ex}/random_env.py --episodes 2 --difficulty easy)
  add_test(NAME examples:python_own_simulator COMMAND ${Python_EXECUTABLE} ${_ex}/own_simulator.py)
  set_tests_properties(examples:python_random_env PROPERTIES PASS_REGULAR_EXPRESSION "SPL")
  set_tests_properties(examples:python_own_simulator PROPERTIES PASS_REGULAR_EXPRESSION ": reached")
  set(_ex_tests examples:python_random_env examples:python_own_simulator)
  if(PEGNAV_WITH_TORCH)  # the learned plugin exists only with LibTorch
    add_test(NAME examples:python_learned_vs_env
             COMMAND ${Python_EXECUTABLE} ${_ex}/learned_vs_env.py --episodes 3 --difficulty easy)
    set_tests_properties(examples:python_learned_vs_env PROPERTIES
      PASS_REGULAR_EXPRESSION "learned +SR [0-9.]+ +SPL")
    list(APPEND _ex_tests examples:python_learned_vs_env)
  endif()
  # mpi4py: the evaluation and VectorEnv rollouts over 2 ranks of a real mpirun.
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import mpi4py" RESULT_VARIABLE _no_mpi4py
                  OUTPUT_QUIET ERROR_QUIET)
  if(PEGNAV_MPIRUN AND _no_mpi4py EQUAL 0)
    add_test(NAME examples:python_mpi
             COMMAND ${PROJECT_SOURCE_DIR}/tests/cli/python_mpi_test.sh ${Python_EXECUTABLE}
                     ${PEGNAV_MPIRUN} ${_ex}/mpi_eval.py)
    set_tests_properties(examples:python_mpi PROPERTIES PROCESSORS 2)
    list(APPEND _ex_tests examples:python_mpi)
  else()
    message(STATUS "pegnav: mpi4py or mpirun not found, examples:python_mpi is not registered. "
                   "Install them with: apt-get install python3-mpi4py openmpi-bin")
  endif()
  set_tests_properties(${_ex_tests} PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PEGNAV_PLUGIN_PATH=" TIMEOUT 600)
endif()
