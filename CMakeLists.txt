cmake_minimum_required(VERSION 3.16)
project(tippick VERSION 0.1.0 LANGUAGES CXX)

option(TIPPICK_BUILD_TESTS "Build the test suite" ON)
option(TIPPICK_BUILD_APPS "Build the tippick command line" ON)
option(TIPPICK_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" OFF)
option(TIPPICK_WERROR "Treat warnings as errors" OFF)
option(TIPPICK_FUZZ "Build libFuzzer harnesses (clang only); builds nothing else" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL 5.5 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fcl REQUIRED)
find_package(ompl 1.5 REQUIRED)
# MuJoCo 2.2.2 (libmujoco-dev; its imported target mujoco::mujoco needs libqhull-dev's headers).
find_package(mujoco 2.2 REQUIRED)
# std::thread: the Monte-Carlo trials run on several threads.
find_package(Threads REQUIRED)
# libompl itself only: it brings its Boost libraries along (OMPL_LIBRARIES also
# names Boost's development links, which Debian's libompl-dev does not install).
find_library(TIPPICK_OMPL_LIBRARY NAMES ompl PATHS ${OMPL_LIBRARY_DIR} NO_DEFAULT_PATH REQUIRED)
find_path(POLYCLIPPING_INCLUDE_DIR clipper.hpp PATH_SUFFIXES polyclipping REQUIRED)
find_library(POLYCLIPPING_LIBRARY polyclipping REQUIRED)

include(GNUInstallDirs)
set(CMAKE_INSTALL_RPATH "${CMAKE_INSTALL_FULL_LIBDIR}")

# --- the library ---------------------------------------------------------------
# One object library per module (docs/design.md, "Modules"), each given only the
# third-party libraries its row names, all linked into the one shared library.
# tests/tools/layering_test.py checks the includes between modules.
function(tippick_module name)
  add_library(tippick_${name} OBJECT ${ARGN})
  target_include_directories(tippick_${name}
    PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_definitions(tippick_${name} PRIVATE
    TIPPICK_SOURCE_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    TIPPICK_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/tippick")
  set_target_properties(tippick_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  if(TIPPICK_FUZZ)
    target_compile_options(tippick_${name} PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
  endif()
  set(TIPPICK_MODULES ${TIPPICK_MODULES} tippick_${name} PARENT_SCOPE)
endfunction()

tippick_module(geometry
  src/geometry/polygon.cc
  src/geometry/input_file.cc
  src/geometry/mesh_reader.cc
  src/geometry/mesh_text.cc
  src/geometry/mesh_off.cc
  src/geometry/mesh_obj.cc
  src/geometry/mesh_stl.cc
  src/geometry/mesh_ply.cc
  src/geometry/mesh_projection.cc
  src/geometry/mesh_silhouette.cc
  src/geometry/convex_partition.cc
)
target_link_libraries(tippick_geometry PUBLIC Eigen3::Eigen PRIVATE CGAL::CGAL)
tippick_module(mechanics
  src/mechanics/contact.cc
  src/mechanics/equilibrium.cc
  src/mechanics/equilibrium_lp.cc
  src/mechanics/grip_force.cc
  src/mechanics/closure.cc
  src/mechanics/antipodal.cc
)
target_link_libraries(tippick_mechanics PUBLIC Eigen3::Eigen PRIVATE CGAL::CGAL)
tippick_module(kinematics
  src/kinematics/dd_arm.cc
)
target_link_libraries(tippick_kinematics PUBLIC Eigen3::Eigen)
tippick_module(planning
  src/planning/plan.cc
  src/planning/robustness.cc
  src/planning/grasp_geometry.cc
  src/planning/certify.cc
  src/planning/recorder.cc
  src/planning/start_edges.cc
  src/planning/finish.cc
  src/planning/standoff.cc
  src/planning/timing.cc
  src/planning/analytic_procedure.cc
  src/planning/analytic_planner.cc
  src/planning/verify.cc
  src/planning/verify_steps.cc
  src/planning/printable.cc
  src/planning/collision.cc
  src/planning/hybrid_model.cc
  src/planning/hybrid_geometry.cc
  src/planning/hybrid_certify.cc
  src/planning/hybrid_record.cc
  src/planning/hybrid_operations.cc
  src/planning/ompl_hybrid.cc
  src/planning/ompl_benchmark.cc
  src/planning/planner_name.cc
)
target_link_libraries(tippick_planning PUBLIC Eigen3::Eigen PRIVATE CGAL::CGAL fcl)
tippick_module(trajectory
  src/trajectory/trajectory.cc
  src/trajectory/trajectory_file.cc
  src/trajectory/joint_torque.cc
  src/trajectory/robot_frame.cc
)
target_link_libraries(tippick_trajectory PUBLIC Eigen3::Eigen)
tippick_module(simulation
  src/simulation/mjcf_builder.cc
  src/simulation/physics_scene.cc
  src/simulation/finger_paths.cc
  src/simulation/physics.cc
  src/simulation/monte_carlo.cc
)
target_link_libraries(tippick_simulation PUBLIC Eigen3::Eigen PRIVATE mujoco::mujoco nlohmann_json::nlohmann_json Threads::Threads)
tippick_module(hardware
  src/hardware/iquart.cc
  src/hardware/clock.cc
  src/hardware/serial_port.cc
  src/hardware/event_log.cc
  src/hardware/motor_bus.cc
  src/hardware/arm_driver.cc
  src/hardware/simulated_motor.cc
  src/hardware/armsim.cc
  src/hardware/trajectory_execution.cc
  src/hardware/execution.cc
  src/hardware/reactive_machine.cc
)
target_link_libraries(tippick_hardware PUBLIC Eigen3::Eigen)
tippick_module(io
  src/io/yaml_field.cc
  src/io/object_file.cc
  src/io/plan_file.cc
  src/io/arm_file.cc
  src/io/cell_file.cc
  src/io/scene_file.cc
  src/io/bench_suite_file.cc
  src/io/svg_render.cc
  src/io/simulation_report.cc
  src/io/output_file.cc
  src/io/execution_plot.cc
)
target_link_libraries(tippick_io PUBLIC Eigen3::Eigen PRIVATE yaml-cpp nlohmann_json::nlohmann_json)
target_include_directories(tippick_geometry PRIVATE ${POLYCLIPPING_INCLUDE_DIR})
target_include_directories(tippick_planning SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})

add_library(tippick SHARED)
foreach(module ${TIPPICK_MODULES})
  target_sources(tippick PRIVATE $<TARGET_OBJECTS:${module}>)
endforeach()
add_library(tippick::tippick ALIAS tippick)
target_include_directories(tippick
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(tippick
  PUBLIC Eigen3::Eigen
  PRIVATE CGAL::CGAL yaml-cpp nlohmann_json::nlohmann_json ${POLYCLIPPING_LIBRARY} fcl ${TIPPICK_OMPL_LIBRARY} mujoco::mujoco
          Threads::Threads util)
set_target_properties(tippick PROPERTIES POSITION_INDEPENDENT_CODE ON)

function(tippick_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
  if(TIPPICK_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
foreach(module ${TIPPICK_MODULES})
  tippick_warnings(${module})
endforeach()

if(TIPPICK_FUZZ)
  foreach(harness fuzz_mesh fuzz_object fuzz_plan fuzz_scene fuzz_arm fuzz_cell fuzz_suite fuzz_iquart)
    add_executable(${harness} tests/fuzz/${harness}.cc)
    target_link_libraries(${harness} PRIVATE tippick)
    target_compile_definitions(${harness} PRIVATE
      TIPPICK_SOURCE_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
    target_compile_options(${harness} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${harness} PRIVATE -fsanitize=fuzzer,address,undefined)
  endforeach()
  return()
endif()

# --- the command line ----------------------------------------------------------
if(TIPPICK_BUILD_APPS)
  find_package(CLI11 REQUIRED)
  add_executable(tippick_cli
    apps/tippick/main.cc
    apps/tippick/inspect.cc
    apps/tippick/plan.cc
    apps/tippick/verify.cc
    apps/tippick/trajectory.cc
    apps/tippick/render.cc
    apps/tippick/bench.cc
    apps/tippick/simulate.cc
    apps/tippick/execute.cc
    apps/tippick/armsim.cc
    apps/tippick/outputs.cc
    apps/tippick/commands.h
  )
  set_target_properties(tippick_cli PROPERTIES OUTPUT_NAME tippick)
  target_link_libraries(tippick_cli PRIVATE tippick CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_compile_definitions(tippick_cli PRIVATE TIPPICK_VERSION="${PROJECT_VERSION}")
  tippick_warnings(tippick_cli)
  install(TARGETS tippick_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# --- install and package export ------------------------------------------------
install(TARGETS tippick EXPORT tippickTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/tippick DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/tippick)
install(EXPORT tippickTargets NAMESPACE tippick::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tippick)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/tippickConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/tippickConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tippick)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/tippickConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tippickConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/tippickConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tippick)

# --- tests ---------------------------------------------------------------------
if(TIPPICK_BUILD_TESTS)
  enable_testing()
  find_package(Catch2 2 REQUIRED)
  add_executable(tippick_tests
    tests/test_main.cc
    tests/geometry/polygon_test.cc
    tests/geometry/input_file_test.cc
    tests/geometry/mesh_reader_test.cc
    tests/geometry/mesh_projection_test.cc
    tests/mechanics/equilibrium_test.cc
    tests/mechanics/grip_force_test.cc
    tests/mechanics/closure_test.cc
    tests/mechanics/antipodal_test.cc
    tests/kinematics/dd_arm_test.cc
    tests/trajectory/trajectory_test.cc
    tests/trajectory/robot_frame_test.cc
    tests/io/object_file_test.cc
    tests/io/plan_file_test.cc
    tests/io/cell_file_test.cc
    tests/planning/analytic_planner_test.cc
    tests/planning/verify_test.cc
    tests/planning/robustness_test.cc
    tests/planning/collision_test.cc
    tests/planning/hybrid_model_test.cc
    tests/planning/ompl_planner_test.cc
    tests/planning/timing_test.cc
    tests/planning/quasistatic_test.cc
    tests/io/scene_file_test.cc
    tests/io/svg_render_test.cc
    tests/io/output_file_test.cc
    tests/simulation/calibration_test.cc
    tests/simulation/replay_test.cc
    tests/simulation/monte_carlo_test.cc
    tests/simulation/trajectory_replay_test.cc
    tests/simulation/arm_physics_test.cc
    tests/golden/replay_golden_test.cc
    tests/hardware/iquart_test.cc
    tests/hardware/serial_port_test.cc
    tests/hardware/motor_bus_test.cc
    tests/hardware/arm_driver_test.cc
    tests/hardware/simulated_motor_test.cc
    tests/hardware/armsim_test.cc
    tests/hardware/trajectory_execution_test.cc
    tests/hardware/execution_plot_test.cc
    tests/hardware/reactive_machine_test.cc
  )
  target_link_libraries(tippick_tests PRIVATE tippick Catch2::Catch2 CGAL::CGAL)
  # The tests reach the library's private headers (src/) as Box2D's tests do.
  target_include_directories(tippick_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_definitions(tippick_tests PRIVATE
    TIPPICK_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/tests/data"
    TIPPICK_SOURCE_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  tippick_warnings(tippick_tests)
  add_test(NAME unit COMMAND tippick_tests)
  add_test(NAME layering COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/tools/layering_test.py
           ${CMAKE_CURRENT_SOURCE_DIR})
  if(TIPPICK_BUILD_APPS)
    add_test(NAME cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli/cli_test.sh
             $<TARGET_FILE:tippick_cli> ${CMAKE_CURRENT_SOURCE_DIR})
    add_test(NAME cli_plan_files COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli/plan_files_test.py
             $<TARGET_FILE:tippick_cli> ${CMAKE_CURRENT_SOURCE_DIR})
    add_test(NAME cli_hostile COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli/hostile_cases.py
             $<TARGET_FILE:tippick_cli> ${CMAKE_CURRENT_SOURCE_DIR})
    add_test(NAME plans COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/tools/check_plan_test.sh $<TARGET_FILE:tippick_cli> ${CMAKE_CURRENT_SOURCE_DIR})
    add_test(NAME ompl_plans COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/tools/ompl_plans_test.py $<TARGET_FILE:tippick_cli> ${CMAKE_CURRENT_SOURCE_DIR})
    add_test(NAME bench_report COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/tools/bench_report_test.sh ${CMAKE_CURRENT_SOURCE_DIR} $<TARGET_FILE:tippick_cli>)
    set_tests_properties(bench_report PROPERTIES SKIP_RETURN_CODE 77)
    add_test(NAME golden_plans COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/golden/golden_plans_test.sh
             $<TARGET_FILE:tippick_cli> ${CMAKE_CURRENT_SOURCE_DIR})
    # execute against armsim over a pseudo-terminal, in real time: run alone
    # (`ctest -L e2e`), and never beside other tests, which would steal its clock.
    add_test(NAME e2e_execute COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/hardware/e2e_test.py
             $<TARGET_FILE:tippick_cli> ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/e2e)
    set_tests_properties(e2e_execute PROPERTIES LABELS e2e RUN_SERIAL TRUE TIMEOUT 900)
  endif()
endif()

# --- benchmarks ----------------------------------------------------------------
if(TIPPICK_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(tippick_microbench
    benchmarks/microbench.cc
    benchmarks/bench_util.cc
    benchmarks/equilibrium_bench.cc
    benchmarks/planning_bench.cc
    benchmarks/mesh_bench.cc
    benchmarks/geometric_bench.cc
  )
  target_link_libraries(tippick_microbench PRIVATE tippick benchmark::benchmark ${TIPPICK_OMPL_LIBRARY})
  # geometric_bench.cc builds on the library's private OMPL setup (src/planning/ompl_hybrid.h).
  target_include_directories(tippick_microbench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_include_directories(tippick_microbench SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  string(TOUPPER "${CMAKE_BUILD_TYPE}" TIPPICK_BENCH_CONFIG)
  target_compile_definitions(tippick_microbench PRIVATE
    TIPPICK_BENCH_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
    TIPPICK_BENCH_FLAGS="${CMAKE_BUILD_TYPE}: ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${TIPPICK_BENCH_CONFIG}}")
  tippick_warnings(tippick_microbench)
endif()
