find_package(GTest REQUIRED)
# One test binary holds every test file; new tests are picked up without editing this list.
file(GLOB MPCFLOW_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# The sanitizer build (preset sanitize, CI) compiles the tests of the program around the kernels:
# scene validation and its fuzz test, checkpoints and exact restart, run loop, whole pipelines (solvent, membrane, coupled)
# (which run every solvent and membrane kernel); the kernel-against-reference files, each a
# heavy compile under the sanitizers, are left to the default build.
if(MPCFLOW_SANITIZE)
  list(TRANSFORM MPCFLOW_TEST_SOURCES REPLACE ".*/" "")
  list(FILTER MPCFLOW_TEST_SOURCES INCLUDE REGEX
       "^(main|scene_test|scene_fuzz_test|scene_warnings_test|checkpoint_test|resume_test|run_stability_test|solvent_pipeline_test|membrane_scene_test|coupled_pipeline_test)\\.cpp$")
  list(TRANSFORM MPCFLOW_TEST_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
endif()
add_executable(mpcflow-tests ${MPCFLOW_TEST_SOURCES})
target_link_libraries(mpcflow-tests PRIVATE mpcflow_lib GTest::gtest)
if(NOT MPCFLOW_SANITIZE)  # the subset above uses no serial twin
  target_link_libraries(mpcflow-tests PRIVATE mpcflow_reference)
endif()
target_compile_definitions(mpcflow-tests PRIVATE MPCFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Fast tests run at 1 and 2 OpenMP threads (the kernels must not depend on the thread count);
# the physics validations ("Physics*") run once at 2 threads. Entries using 2 threads are
# RUN_SERIAL: oversubscribed OpenMP barriers would slow them many times over under ctest -j.
foreach(nt 1 2)
  add_test(NAME unit-omp${nt} COMMAND mpcflow-tests --gtest_filter=-Physics*:*/Physics*)
  set_tests_properties(unit-omp${nt} PROPERTIES
    ENVIRONMENT "OMP_NUM_THREADS=${nt};OMP_PROC_BIND=false" TIMEOUT 900)
  if(nt GREATER 1)
    set_tests_properties(unit-omp${nt} PROPERTIES RUN_SERIAL TRUE)
  endif()
endforeach()
add_test(NAME physics COMMAND mpcflow-tests --gtest_filter=Physics*:*/Physics*)
set_tests_properties(physics PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2;OMP_PROC_BIND=false"
  TIMEOUT 1200 RUN_SERIAL TRUE)

# End-to-end: the CLI on its scenes, bad input rejected without output.
add_test(NAME cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:mpcflow>
         ${PROJECT_SOURCE_DIR})
set_tests_properties(cli PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 600 RUN_SERIAL TRUE)

# The bending-rigidity spectrum analysis (scripts/validate_bending_rigidity.py) on synthetic
# surfaces; needs Debian's python3 with python3-numpy (scripts/setup.sh installs it).
find_program(MPCFLOW_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(MPCFLOW_PYTHON3)
  add_test(NAME bending-spectrum COMMAND ${MPCFLOW_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/bending_spectrum_test.py)
  set_tests_properties(bending-spectrum PROPERTIES TIMEOUT 300)
  # the membrane slices of scripts/plot_run.py (plane cuts, the .vtp reader); python3-matplotlib
  add_test(NAME plot-run COMMAND ${MPCFLOW_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/plot_run_test.py)
  set_tests_properties(plot-run PROPERTIES TIMEOUT 120)
  # scripts/flow_sweep.py: two short stages from a short run's end state
  add_test(NAME flow-sweep COMMAND ${MPCFLOW_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/flow_sweep_test.py $<TARGET_FILE:mpcflow>)
  set_tests_properties(flow-sweep PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
  # scripts/rotate_checkpoint.py: a short run's end state turned about the axis, and run on
  add_test(NAME rotate-checkpoint COMMAND ${MPCFLOW_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/rotate_checkpoint_test.py $<TARGET_FILE:mpcflow>)
  set_tests_properties(rotate-checkpoint PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
  # scripts/tilt_statistics.py: the tilt vector's statistics on series of known law
  add_test(NAME tilt-statistics COMMAND ${MPCFLOW_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/tilt_statistics_test.py)
  set_tests_properties(tilt-statistics PROPERTIES TIMEOUT 120)
  # scripts/escape_times.py: the censored rate estimate, the escape criterion, the command line
  add_test(NAME escape-times COMMAND ${MPCFLOW_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/escape_times_test.py)
  set_tests_properties(escape-times PROPERTIES TIMEOUT 120)
endif()

# Diagnostic, not a test: replays and classifies the leaks of a run traced with run.leak_trace.
# Host only: it replays the kernel's crossing test in long double, which Kokkos' CUDA math
# functions do not take (no long double on the device).
if(NOT MPCFLOW_SANITIZE AND NOT Kokkos_ENABLE_CUDA)
  add_executable(mpcflow-leak-replay tools/leak_replay.cpp)
  target_link_libraries(mpcflow-leak-replay PRIVATE mpcflow_lib mpcflow_reference GTest::gtest)
endif()
