cmake_minimum_required(VERSION 3.16)
project(mpcflow VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(MPCFLOW_NATIVE "Compile for the host CPU (-march=native)" ON)
option(MPCFLOW_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MPCFLOW_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(MPCFLOW_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer (preset sanitize)" OFF)
option(MPCFLOW_CUDA "Require a Kokkos with the CUDA backend (preset cuda, cmake/cuda.cmake)" OFF)

find_package(Kokkos REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)

# Compile options shared by every mpcflow target. fp-contract=off keeps the Serial, OpenMP
# and reference builds of a formula bitwise identical (no backend-dependent FMA fusion).
add_library(mpcflow_options INTERFACE)
target_compile_options(mpcflow_options INTERFACE
  $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-Wall -Wextra -ffp-contract=off>)
if(MPCFLOW_NATIVE AND NOT Kokkos_ENABLE_CUDA)
  target_compile_options(mpcflow_options INTERFACE $<$<CXX_COMPILER_ID:GNU,Clang>:-march=native>)
endif()
# Sanitizers: any memory error or undefined behaviour aborts the process (no recovery), so a
# test that trips one fails. Kokkos itself is not instrumented.
if(MPCFLOW_SANITIZE)
  target_compile_options(mpcflow_options INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all
                                                   -fno-omit-frame-pointer)
  target_link_options(mpcflow_options INTERFACE -fsanitize=address,undefined)
endif()
include(cmake/cuda.cmake)

# Header-only kernels: no I/O, no configuration, templates on Real and execution space.
add_library(mpcflow_kernels INTERFACE)
target_include_directories(mpcflow_kernels INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(mpcflow_kernels INTERFACE Kokkos::kokkos mpcflow_options)

# Serial reference implementation: plain loops over std::vector, no Kokkos, no kernels/.
file(GLOB_RECURSE MPCFLOW_REFERENCE_SOURCES CONFIGURE_DEPENDS src/reference/*.cpp)
add_library(mpcflow_reference STATIC ${MPCFLOW_REFERENCE_SOURCES})
target_include_directories(mpcflow_reference PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mpcflow_reference PUBLIC mpcflow_options)

# The program around the kernels (scene, pipeline, analysis, io).
file(GLOB_RECURSE MPCFLOW_LIB_SOURCES CONFIGURE_DEPENDS
  src/state/*.cpp src/scene/*.cpp src/pipeline/*.cpp src/analysis/*.cpp src/io/*.cpp)
add_library(mpcflow_lib STATIC ${MPCFLOW_LIB_SOURCES})
target_link_libraries(mpcflow_lib PUBLIC mpcflow_kernels Eigen3::Eigen tomlplusplus::tomlplusplus
                                         nlohmann_json::nlohmann_json)

# The default scene is compiled into the program, so `mpcflow run` works from any directory.
set(MPCFLOW_DEFAULT_SCENE_FILE ${PROJECT_SOURCE_DIR}/configs/rbc_capillary_default.toml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${MPCFLOW_DEFAULT_SCENE_FILE})
file(READ ${MPCFLOW_DEFAULT_SCENE_FILE} MPCFLOW_DEFAULT_SCENE)
configure_file(src/cli/default_scene.hpp.in ${PROJECT_BINARY_DIR}/generated/default_scene.hpp @ONLY)

file(GLOB MPCFLOW_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
add_executable(mpcflow ${MPCFLOW_CLI_SOURCES})
target_link_libraries(mpcflow PRIVATE mpcflow_lib CLI11::CLI11)
target_include_directories(mpcflow PRIVATE ${PROJECT_BINARY_DIR}/generated)
set_target_properties(mpcflow PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

if(MPCFLOW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MPCFLOW_BUILD_BENCH)
  add_subdirectory(bench)
endif()
