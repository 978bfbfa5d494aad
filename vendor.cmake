# Dependency discovery from Debian's packages (no Conan, no downloads at configure time).
# Every dependency that is missing stops the configure step with the Debian package to
# install; scripts/deps installs them all.

set(PEGNAV_MISSING "")

# pegnav_require(<debian-package> <found-variable> <what>)
macro(pegnav_require pkg found what)
  if(NOT ${found})
    list(APPEND PEGNAV_MISSING "${pkg}")
    message(SEND_ERROR "pegnav: ${what} not found. Install it with: apt-get install ${pkg}")
  endif()
endmacro()

find_package(Eigen3 3.3 QUIET NO_MODULE)
pegnav_require(libeigen3-dev Eigen3_FOUND "Eigen3")

find_package(Boost 1.74 QUIET CONFIG COMPONENTS graph)
pegnav_require(libboost-graph-dev Boost_FOUND "Boost.Graph")

find_package(fmt QUIET CONFIG)
pegnav_require(libfmt-dev fmt_FOUND "fmt")

find_package(range-v3 QUIET CONFIG)
pegnav_require(librange-v3-dev range-v3_FOUND "range-v3")

find_package(yaml-cpp QUIET CONFIG)
pegnav_require(libyaml-cpp-dev yaml-cpp_FOUND "yaml-cpp")

find_package(CLI11 QUIET CONFIG)
pegnav_require(libcli11-dev CLI11_FOUND "CLI11")

find_package(nlohmann_json 3 QUIET CONFIG)
pegnav_require(nlohmann-json3-dev nlohmann_json_FOUND "nlohmann-json")

find_package(PNG QUIET)
pegnav_require(libpng-dev PNG_FOUND "libpng")

find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(CAIRO QUIET IMPORTED_TARGET cairo)
endif()
pegnav_require(libcairo2-dev CAIRO_FOUND "cairo")

if(PEGNAV_BUILD_TESTS)
  find_package(Catch2 2 QUIET CONFIG)
  pegnav_require(catch2 Catch2_FOUND "Catch2 (v2)")
endif()

if(PEGNAV_BUILD_BENCHMARKS)
  find_package(benchmark QUIET CONFIG)
  pegnav_require(libbenchmark-dev benchmark_FOUND "Google Benchmark")
endif()

if(PEGNAV_WITH_TORCH)
  find_package(Torch QUIET CONFIG)
  pegnav_require(libtorch-dev Torch_FOUND
                 "LibTorch (or configure with -DPEGNAV_WITH_TORCH=OFF for a light core)")
endif()

if(PEGNAV_WITH_PYTHON)
  # Debian's interpreter by default (python3-numpy and python3-pytest belong to it), not
  # whichever python3 comes first on PATH; -DPython_EXECUTABLE=... chooses another.
  if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3.9 QUIET COMPONENTS Interpreter Development.Module)
  pegnav_require(python3-dev Python_FOUND "Python 3 and its headers")
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 QUIET CONFIG)
  pegnav_require(pybind11-dev pybind11_FOUND "pybind11 (or configure with -DPEGNAV_WITH_PYTHON=OFF)")
  if(Python_FOUND)
    # found_var: whether the interpreter imports `module`.
    function(_pegnav_python_imports module found_var)
      execute_process(COMMAND ${Python_EXECUTABLE} -c "import ${module}" RESULT_VARIABLE _rc
                      OUTPUT_QUIET ERROR_QUIET)
      if(_rc EQUAL 0)
        set(${found_var} TRUE PARENT_SCOPE)
      else()
        set(${found_var} FALSE PARENT_SCOPE)
      endif()
    endfunction()
    _pegnav_python_imports(numpy _numpy_found)
    pegnav_require(python3-numpy _numpy_found "NumPy for ${Python_EXECUTABLE}")
    if(PEGNAV_BUILD_TESTS)
      _pegnav_python_imports(pytest _pytest_found)
      pegnav_require(python3-pytest _pytest_found "pytest for ${Python_EXECUTABLE}")
    endif()
  endif()
endif()

# ROS 1 (optional): the ROS node in adapters/ros is built when Debian's ROS packages are found
# (scripts/deps installs them). Debian's message packages ship catkin CMake files that need
# catkin itself, so the headers are found directly and roscpp / tf2_ros through pkg-config.
option(PEGNAV_WITH_ROS "Build the ROS 1 node (adapters/ros) when Debian's ROS packages are found" ON)
set(PEGNAV_ROS_FOUND OFF)
if(PEGNAV_WITH_ROS)
  set(_pegnav_ros_missing "")
  if(PkgConfig_FOUND)
    pkg_check_modules(PEGNAV_ROSCPP QUIET IMPORTED_TARGET roscpp tf2_ros)
  endif()
  if(NOT PEGNAV_ROSCPP_FOUND)
    list(APPEND _pegnav_ros_missing libroscpp-dev libtf2-ros-dev)
  endif()
  foreach(_pair "sensor_msgs/LaserScan.h=libsensor-msgs-dev" "nav_msgs/Odometry.h=libnav-msgs-dev"
                "geometry_msgs/PoseStamped.h=libgeometry-msgs-dev"
                "visualization_msgs/MarkerArray.h=libvisualization-msgs-dev"
                "std_msgs/String.h=libstd-msgs-dev")
    string(REPLACE "=" ";" _pair "${_pair}")
    list(GET _pair 0 _header)
    list(GET _pair 1 _pkg)
    string(MAKE_C_IDENTIFIER "PEGNAV_ROS_${_header}" _var)
    find_path(${_var} ${_header})
    if(NOT ${_var})
      list(APPEND _pegnav_ros_missing ${_pkg})
    endif()
  endforeach()
  # The node's test starts a real master and the node through its launch file.
  find_program(PEGNAV_ROSMASTER rosmaster)
  find_program(PEGNAV_ROSLAUNCH roslaunch)
  if(_pegnav_ros_missing)
    list(JOIN _pegnav_ros_missing " " _m)
    message(STATUS "pegnav: ROS 1 not found, the ROS node is not built. Install it with: "
                   "apt-get install ${_m} python3-rosmaster (or run scripts/deps)")
  else()
    set(PEGNAV_ROS_FOUND ON)
    add_library(pegnav_ros1 INTERFACE IMPORTED)
    target_link_libraries(pegnav_ros1 INTERFACE PkgConfig::PEGNAV_ROSCPP)
    if(NOT PEGNAV_ROSMASTER OR NOT PEGNAV_ROSLAUNCH)
      message(STATUS "pegnav: rosmaster or roslaunch not found, the ROS node's test is not "
                     "registered. Install them with: apt-get install python3-rosmaster python3-roslaunch")
    endif()
  endif()
endif()

if(PEGNAV_MISSING)
  list(JOIN PEGNAV_MISSING " " _pegnav_missing)
  message(FATAL_ERROR "pegnav: missing dependencies. Run: apt-get install ${_pegnav_missing}")
endif()

# Third-party headers are system includes so that -Werror judges our code only.
foreach(_t Eigen3::Eigen fmt::fmt range-v3::range-v3 yaml-cpp CLI11::CLI11 nlohmann_json::nlohmann_json
           torch torch_cpu c10 pybind11::headers Python::Module)
  if(TARGET ${_t})
    get_target_property(_inc ${_t} INTERFACE_INCLUDE_DIRECTORIES)
    if(_inc)
      set_target_properties(${_t} PROPERTIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${_inc}")
    endif()
  endif()
endforeach()

# MPI (optional): `pegnav eval --mpi` spreads an evaluation over the ranks of an MPI job
# (modules/mpi). Debian's Open MPI: libopenmpi-dev (headers, libmpi) and openmpi-bin (mpirun).
option(PEGNAV_WITH_MPI "Build pegnav eval --mpi (modules/mpi) when MPI is found" ON)
set(PEGNAV_MPI_FOUND OFF)
if(PEGNAV_WITH_MPI)
  find_package(MPI QUIET COMPONENTS C)
  find_program(PEGNAV_MPIRUN NAMES mpirun mpiexec)
  if(MPI_C_FOUND)
    set(PEGNAV_MPI_FOUND ON)
    if(NOT PEGNAV_MPIRUN)
      message(STATUS "pegnav: mpirun not found, the --mpi tests are not registered. Install it "
                     "with: apt-get install openmpi-bin")
    endif()
  else()
    message(STATUS "pegnav: MPI not found, pegnav eval --mpi runs as one process. Install it with: "
                   "apt-get install libopenmpi-dev openmpi-bin (or run scripts/deps)")
  endif()
endif()
