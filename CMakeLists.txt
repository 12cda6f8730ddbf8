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

# Warnings for our own code only; third-party headers come in as SYSTEM.
set(HOI_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wno-deprecated-copy
    -Wno-maybe-uninitialized)  # GCC 12 false positives inside Eigen expressions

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

add_subdirectory(core)
if(HOI_BUILD_GUI)
  add_subdirectory(widgets)
endif()
add_subdirectory(app)

if(HOI_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
