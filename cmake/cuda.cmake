# GPU build (preset `cuda`): CMAKE_CXX_COMPILER is the Kokkos install's nvcc_wrapper, which
# compiles every .cpp as CUDA. Included from the top-level CMakeLists.txt after mpcflow_options is
# defined; does nothing for a Kokkos without the CUDA backend.
if(MPCFLOW_CUDA AND NOT Kokkos_ENABLE_CUDA)
  message(FATAL_ERROR "MPCFLOW_CUDA is ON but the Kokkos in ${Kokkos_DIR} has no CUDA backend "
                      "(devices: ${Kokkos_DEVICES}); set Kokkos_ROOT to a CUDA build of Kokkos")
endif()
if(NOT Kokkos_ENABLE_CUDA)
  return()
endif()

# Device code that a GPU cannot run is an error, not a warning (nvcc 13.0 numbers):
#   20011, 20014  a __host__ function called from __host__ __device__ code (e.g. a KOKKOS_LAMBDA
#                 or a helper without KOKKOS_INLINE_FUNCTION calling a plain function);
#   20013, 20015  the same for a constexpr __host__ function (std::min, std::max, ...);
#   20094-20096   a host variable read, written or its address taken in device code;
#   20178         a KOKKOS_LAMBDA in a member function capturing `this` (use KOKKOS_CLASS_LAMBDA
#                 or copy members into locals).
# -ffp-contract=off (mpcflow_options) reaches only the host compiler; --fmad=false is its device
# twin, so GPU kernels round like the Serial build and the reference do.
# -march=native is left out (see CMakeLists.txt): the binaries may run on another machine's CPU.
foreach(diag 20011 20013 20014 20015 20094 20095 20096 20178)
  target_compile_options(mpcflow_options INTERFACE "SHELL:-Xcudafe --diag_error=${diag}")
endforeach()
target_compile_options(mpcflow_options INTERFACE --fmad=false)

# Host-only sources: nvcc_wrapper --host-only hands them straight to the host compiler.
#   src/scene      toml++ does not compile through nvcc's front end;
#   src/reference  plain C++ by design (no Kokkos, no kernels/);
#   src/analysis   host post-processing on std::vector (Eigen), no Kokkos.
# These files must not include Kokkos (directly or through a header): Kokkos_Setup_Cuda.hpp then
# stops with "KOKKOS_ENABLE_CUDA defined but the compiler is not defining the __CUDACC__ macro".
file(GLOB_RECURSE MPCFLOW_HOST_ONLY_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/src/scene/*.cpp ${PROJECT_SOURCE_DIR}/src/reference/*.cpp
  ${PROJECT_SOURCE_DIR}/src/analysis/*.cpp)
set_source_files_properties(${MPCFLOW_HOST_ONLY_SOURCES} PROPERTIES COMPILE_OPTIONS --host-only)
