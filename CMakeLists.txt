cmake_minimum_required(VERSION 3.18)
project(camsync VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

if(DEFINED SKBUILD_PROJECT_NAME)
  set(camsync_python_default ON)
else()
  set(camsync_python_default OFF)
endif()
option(CAMSYNC_BUILD_PYTHON "Build the Python extension (on under scikit-build-core)" ${camsync_python_default})
option(CAMSYNC_BUILD_EXAMPLES "Build the C++ example and benchmark programs" ON)
option(CAMSYNC_BUILD_TESTS "Build the C++ tests (CTest)" ON)

# The core library: solvers and their numerical utilities, usable without Python.
add_library(camsync
  cpp/camsync/util/normalization.cc
  cpp/camsync/util/polynomial.cc
  cpp/camsync/util/symmetric_eigen.cc
  cpp/camsync/util/trajectory.cc
  cpp/camsync/solvers/f_7pt.cc
  cpp/camsync/solvers/f_8pt.cc
  cpp/camsync/solvers/f_beta_8pt.cc
  cpp/camsync/solvers/f_beta_9pt.cc
  cpp/camsync/solvers/h_4pt.cc
  cpp/camsync/solvers/h_beta_5pt.cc
  cpp/camsync/solvers/p3p.cc
  cpp/camsync/solvers/p_beta_6pt.cc
  cpp/camsync/solvers/pose_beta_3p5pt.cc
  cpp/camsync/solvers/registry.cc
  cpp/camsync/robust/camera_estimator.cc
  cpp/camsync/robust/estimators.cc
  cpp/camsync/robust/refinement.cc
  cpp/camsync/robust/scoring.cc
  cpp/camsync/image/background.cc
  cpp/camsync/image/blobs.cc
  cpp/camsync/image/downscale.cc
)
target_include_directories(camsync PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/cpp>)
target_link_libraries(camsync PUBLIC Eigen3::Eigen)
target_compile_options(camsync PRIVATE -Wall -Wextra)
# The scoring's `omp simd` reductions (vector lanes only: no OpenMP runtime, no threads).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(camsync PUBLIC -fopenmp-simd)
endif()

# Random exact problem instances and the solver benchmark (stability and runtime).
add_library(camsync_benchmark
  benchmark/problem_generator.cc
  benchmark/solver_benchmark.cc
)
target_include_directories(camsync_benchmark PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(camsync_benchmark PUBLIC camsync)

if(CAMSYNC_BUILD_EXAMPLES AND NOT CAMSYNC_BUILD_PYTHON)
  add_executable(camsync_example cpp/examples/solve_example.cc)
  target_link_libraries(camsync_example PRIVATE camsync)
  add_executable(camsync_benchmark_solvers benchmark/main.cc)
  target_link_libraries(camsync_benchmark_solvers PRIVATE camsync_benchmark)
endif()

# The core's own tests: each solver on exact data, the generic RANSAC with a mock estimator, the
# error functions, the refiner, the batched eigenvalues, the background mixture and the blob finder.
if(CAMSYNC_BUILD_TESTS AND NOT CAMSYNC_BUILD_PYTHON)
  enable_testing()
  foreach(name solvers errors ransac refinement eigen pose background blobs)
    add_executable(camsync_test_${name} tests/cpp/test_${name}.cc)
    target_link_libraries(camsync_test_${name} PRIVATE camsync_benchmark)
    target_include_directories(camsync_test_${name} PRIVATE tests/cpp)
    add_test(NAME ${name} COMMAND camsync_test_${name})
  endforeach()
endif()

if(CAMSYNC_BUILD_PYTHON)
  find_package(Python 3.11 COMPONENTS Interpreter Development.Module REQUIRED)
  execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                  OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT)
  find_package(nanobind CONFIG REQUIRED)
  nanobind_add_module(_core NB_STATIC bindings/module.cc bindings/convert.cc bindings/parse.cc bindings/solvers.cc
                      bindings/ransac.cc bindings/errors.cc bindings/refinement.cc bindings/trajectory.cc
                      bindings/prior.cc bindings/background.cc bindings/image.cc)
  target_link_libraries(_core PRIVATE camsync)
  # The problem generator and the solver benchmark: a module of their own, apart from the core's.
  nanobind_add_module(_benchmark NB_STATIC bindings/benchmark.cc bindings/convert.cc)
  target_link_libraries(_benchmark PRIVATE camsync_benchmark)
  install(TARGETS _core _benchmark LIBRARY DESTINATION camsync)
endif()
