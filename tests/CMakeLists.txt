include(GoogleTest)

# ctest -j runs tests side by side on a machine with few cores. Each test process therefore
# runs one OpenMP thread (more threads than cores make OpenMP barriers spin against each
# other: a 100x slowdown measured on the 2-core CI machine). The one test that needs several
# threads (cli.determinism_threads) reserves two processors instead.
set(THERMODEM_TEST_ENV OMP_NUM_THREADS=1)

# Unit tests: fast, run in both the release and the ASan+UBSan builds (label "unit").
function(thermodem_unit_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE thermodem_core GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(${name} PROPERTIES LABELS unit ENVIRONMENT ${THERMODEM_TEST_ENV}
                    DISCOVERY_TIMEOUT 60)
endfunction()

thermodem_unit_test(test_geometry geometry/test_sphero_polygon.cpp)
thermodem_unit_test(test_specimen specimen/test_specimen.cpp)
thermodem_unit_test(test_dem dem/test_laws.cpp dem/test_contacts.cpp dem/test_bonds.cpp dem/test_broad_phase.cpp
                    dem/test_guard.cpp)
thermodem_unit_test(test_io io/test_scenario.cpp)
thermodem_unit_test(test_lbm lbm/test_heat_lattice_unit.cpp)
thermodem_unit_test(test_coupling coupling/test_coupling_unit.cpp)

# Physics tests: longer quasi-static runs (label "physics"), release build only.
add_executable(test_physics dem/test_quasi_static.cpp lbm/test_heat_lattice.cpp
               coupling/test_coupled_benchmarks.cpp)
target_link_libraries(test_physics PRIVATE thermodem_core GTest::gtest_main)
target_include_directories(test_physics PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gtest_discover_tests(test_physics PROPERTIES LABELS physics ENVIRONMENT ${THERMODEM_TEST_ENV}
                    DISCOVERY_TIMEOUT 60)

# Command-line tests (label "cli"): bad-input catalogue and thread-count determinism.
file(GLOB BAD_INPUTS ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs/*.toml)
foreach(bad ${BAD_INPUTS})
  get_filename_component(stem ${bad} NAME_WE)
  add_test(NAME bad_input.${stem}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/expect_error.sh $<TARGET_FILE:thermodem> ${bad})
  set_tests_properties(bad_input.${stem} PROPERTIES LABELS "cli;unit" ENVIRONMENT ${THERMODEM_TEST_ENV})
endforeach()
add_test(NAME cli.determinism_threads
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/determinism.sh $<TARGET_FILE:thermodem>
                 ${CMAKE_CURRENT_SOURCE_DIR}/app/small_ucs.toml ${CMAKE_CURRENT_BINARY_DIR}/determinism)
set_tests_properties(cli.determinism_threads PROPERTIES LABELS cli PROCESSORS 2)
add_test(NAME cli.run_outputs
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/run_outputs.sh $<TARGET_FILE:thermodem>
                 ${CMAKE_CURRENT_SOURCE_DIR}/app/small_ucs.toml ${CMAKE_CURRENT_BINARY_DIR}/run_outputs)
set_tests_properties(cli.run_outputs PROPERTIES LABELS cli ENVIRONMENT ${THERMODEM_TEST_ENV})
add_test(NAME cli.thermal_outputs
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/thermal_outputs.sh $<TARGET_FILE:thermodem>
                 ${CMAKE_SOURCE_DIR}/examples/heat_fixed_temperature.toml ${CMAKE_CURRENT_BINARY_DIR}/thermal_outputs)
set_tests_properties(cli.thermal_outputs PROPERTIES LABELS cli ENVIRONMENT ${THERMODEM_TEST_ENV})
add_test(NAME cli.coupled_outputs
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/coupled_outputs.sh $<TARGET_FILE:thermodem>
                 ${CMAKE_CURRENT_SOURCE_DIR}/app/small_coupled.toml ${CMAKE_CURRENT_BINARY_DIR}/coupled_outputs)
set_tests_properties(cli.coupled_outputs PROPERTIES LABELS cli PROCESSORS 2)
add_test(NAME cli.guard_stops_unstable
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/guard_stops_unstable.sh $<TARGET_FILE:thermodem>
                 ${CMAKE_CURRENT_SOURCE_DIR}/app/unstable.toml ${CMAKE_CURRENT_BINARY_DIR}/guard_stops_unstable)
set_tests_properties(cli.guard_stops_unstable PROPERTIES LABELS "cli;unit" ENVIRONMENT ${THERMODEM_TEST_ENV})
add_test(NAME cli.resume
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/resume.sh $<TARGET_FILE:thermodem>
                 ${CMAKE_CURRENT_SOURCE_DIR}/app/small_ucs_checkpoints.toml ${CMAKE_CURRENT_BINARY_DIR}/resume)
set_tests_properties(cli.resume PROPERTIES LABELS cli ENVIRONMENT ${THERMODEM_TEST_ENV})
add_test(NAME cli.coupled_resume
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/coupled_resume.sh $<TARGET_FILE:thermodem>
                 ${CMAKE_CURRENT_SOURCE_DIR}/app/small_coupled.toml ${CMAKE_CURRENT_BINARY_DIR}/coupled_resume)
set_tests_properties(cli.coupled_resume PROPERTIES LABELS cli ENVIRONMENT ${THERMODEM_TEST_ENV})
