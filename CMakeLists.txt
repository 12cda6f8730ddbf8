cmake_minimum_required(VERSION 3.18)
# Debian's VTK exports an MPI target that needs the C language enabled.
project(hoi VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(HOI_BUILD_GUI "Build the Qt/VTK workbench and widgets" ON)
option(HOI_BUILD_TESTS "Build the tests" ON)
option(HOI_BUILD_BENCHMARKS "Build Google Benchmark targets in tests/bench" ON)
option(HOI_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HOI_FUZZ "Build the readers' libFuzzer harnesses (clang; with AddressSanitizer and UBSan)" OFF)
set(HOI_FUZZ_RUNS 30000 CACHE STRING "Inputs `ctest -L fuzz` tries on each harness, from a fixed seed (-1: no limit)")
set(HOI_FUZZ_SECONDS 60 CACHE STRING "At most this long a harness under `ctest -L fuzz`")

# Executables land in build/bin unless the caller chose another place.
if(NOT CMAKE_RUNTIME_OUTPUT_DIRECTORY)
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

if(HOI_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(HOI_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "HOI_FUZZ needs clang (libFuzzer): configure with CC=clang-14 CXX=clang++-14 (scripts/setup.sh fuzz)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings for our own code only; third-party headers come in as SYSTEM.
set(HOI_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wno-deprecated-copy)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND HOI_WARNINGS -Wno-maybe-uninitialized)  # GCC 12 false positives inside Eigen expressions
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Ceres REQUIRED)
find_package(PCL REQUIRED COMPONENTS common io kdtree sample_consensus segmentation)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(mujoco REQUIRED)  # Debian libmujoco-dev: the benchmark's independent physics (core/sim)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OPENNI2 REQUIRED IMPORTED_TARGET libopenni2)

# OpenNI2 loads its drivers from OpenNI2/Drivers beside libOpenNI2.so.0 (its ini names no other
# place). So that the project's own driver (the virtual device of app/openni_driver) is found
# without installing anything into the system, build/openni2 holds a link to the system's
# libOpenNI2.so.0, links to the system's drivers in OpenNI2/Drivers, and the project's driver
# there too; every program of the build loads libOpenNI2 from it (build RPATH).
find_library(HOI_SYSTEM_OPENNI2 NAMES OpenNI2 PATHS ${OPENNI2_LIBRARY_DIRS} REQUIRED)
get_filename_component(HOI_SYSTEM_OPENNI2_DIR "${HOI_SYSTEM_OPENNI2}" DIRECTORY)
set(HOI_OPENNI2_DIR ${CMAKE_BINARY_DIR}/openni2)
set(HOI_OPENNI2_DRIVERS_DIR ${HOI_OPENNI2_DIR}/OpenNI2/Drivers)
file(MAKE_DIRECTORY ${HOI_OPENNI2_DRIVERS_DIR})
file(CREATE_LINK ${HOI_SYSTEM_OPENNI2_DIR}/libOpenNI2.so.0 ${HOI_OPENNI2_DIR}/libOpenNI2.so.0 SYMBOLIC)
file(GLOB HOI_SYSTEM_OPENNI2_DRIVERS ${HOI_SYSTEM_OPENNI2_DIR}/OpenNI2/Drivers/lib*.so.0)
foreach(driver IN LISTS HOI_SYSTEM_OPENNI2_DRIVERS)
  get_filename_component(driver_name ${driver} NAME)
  file(CREATE_LINK ${driver} ${HOI_OPENNI2_DRIVERS_DIR}/${driver_name} SYMBOLIC)
endforeach()
set(CMAKE_BUILD_RPATH ${HOI_OPENNI2_DIR})

add_subdirectory(core)
if(HOI_BUILD_GUI)
  add_subdirectory(widgets)
endif()
add_subdirectory(app)

if(HOI_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
