include(GoogleTest)

# ctest -j runs tests side by side on a machine with few cores. Each test process therefore
# runs one OpenMP thread (more threads than cores make OpenMP barriers spin against each
# other: a 100x slowdown measured on the 2-core CI machine). The one test that needs several
# threads (cli.determinism_threads) reserves two processors instead.
set(THERMODEM_TEST_ENV OMP_NUM_THREADS=1)

# Unit tests: fast, run in both the release and the ASan+UBSan builds (label "unit").
# THERMODEM_TEST_PROCESSORS (default 1): the processors each of its tests reserves.
function(thermodem_unit_test name)
  if(NOT DEFINED THERMODEM_TEST_PROCESSORS)
    set(THERMODEM_TEST_PROCESSORS 1)
  endif()
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE thermodem_core GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(${name} PROPERTIES LABELS unit ENVIRONMENT ${THERMODEM_TEST_ENV}
                    PROCESSORS ${THERMODEM_TEST_PROCESSORS} DISCOVERY_TIMEOUT 60)
endfunction()

thermodem_unit_test(test_geometry geometry/test_sphero_polygon.cpp geometry/test_convex_closest_point.cpp
                    geometry/test_sphero_polyhedron.cpp geometry/test_face_quadrature.cpp)
thermodem_unit_test(test_specimen specimen/test_specimen.cpp specimen/test_voronoi.cpp)
thermodem_unit_test(test_specimen3d specimen/test_tessellation3d.cpp)
thermodem_unit_test(test_dem dem/test_laws.cpp dem/test_law_table.cpp dem/test_contacts.cpp
                    dem/test_bonds.cpp dem/test_broad_phase.cpp dem/test_guard.cpp
                    dem/test_rigid_motion.cpp dem/test_polyhedron_contact.cpp
                    dem/test_face_bond3.cpp dem/test_contact_lanes.cpp dem/test_engine.cpp)
# The face-bond and contact-lane tests compare vectorised forms with plain loops bit for bit:
# compiled without fused multiply-add contraction and vectorised, as the 3D kernels' unit is
# (src/CMakeLists.txt).
set_source_files_properties(dem/test_face_bond3.cpp dem/test_contact_lanes.cpp PROPERTIES
                            COMPILE_OPTIONS "-ffp-contract=off;-fno-rounding-math")
# test_dem3 runs a world at 1 and 2 OpenMP threads (bitwise the same): two processors.
set(THERMODEM_TEST_PROCESSORS 2)
thermodem_unit_test(test_dem3 dem/test_world3.cpp dem/test_guard3.cpp)
unset(THERMODEM_TEST_PROCESSORS)
thermodem_unit_test(test_io io/test_scenario.cpp io/test_vtu3.cpp)
thermodem_unit_test(test_lbm lbm/test_heat_lattice_unit.cpp lbm/test_crack_interfaces.cpp)
thermodem_unit_test(test_coupling coupling/test_coupling_unit.cpp coupling/test_increment_halving.cpp)
thermodem_unit_test(test_measure measure/test_crack_analysis.cpp)
thermodem_unit_test(test_run run/test_simulation_api.cpp)

# Physics tests: longer quasi-static runs (label "physics"), release build only.
add_executable(test_physics dem/test_quasi_static.cpp lbm/test_heat_lattice.cpp
               coupling/test_coupled_benchmarks.cpp coupling/test_thermal_expansion.cpp)
target_link_libraries(test_physics PRIVATE thermodem_core GTest::gtest_main)
target_compile_definitions(test_physics PRIVATE
                           THERMODEM_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_include_directories(test_physics PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gtest_discover_tests(test_physics PROPERTIES LABELS physics ENVIRONMENT ${THERMODEM_TEST_ENV}
                    DISCOVERY_TIMEOUT 60)

# Command-line tests (label "cli"): bad-input catalogue and thread-count determinism.
file(GLOB BAD_INPUTS ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs/*.toml)
foreach(bad ${BAD_INPUTS})
  get_filename_component(stem ${bad} NAME_WE)
  add_test(NAME bad_input.${stem}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/expect_error.sh $<TARGET_FILE:thermodem> ${bad})
  # a sweep file ("# command: sweep") is read by the Python package: not in sanitizer builds
  file(STRINGS ${bad} head LIMIT_COUNT 2)
  if(head MATCHES "# command: sweep")
    if(TARGET thermodem_python)
      set_tests_properties(bad_input.${stem} PROPERTIES LABELS "cli;python"
                           ENVIRONMENT ${THERMODEM_TEST_ENV})
    else()
      set_tests_properties(bad_input.${stem} PROPERTIES DISABLED TRUE)
    endif()
  else()
    set_tests_properties(bad_input.${stem} PROPERTIES LABELS "cli;unit" ENVIRONMENT ${THERMODEM_TEST_ENV})
  endif()
endforeach()
# thermodem_cli_test(NAME SCRIPT SCENARIO LABELS [THREADS]): runs tests/app/SCRIPT on thermodem,
# a scenario and a work folder; THREADS: the script compares thread counts and reserves two
# processors, otherwise it runs with one OpenMP thread like every other test.
function(thermodem_cli_test name script scenario labels)
  add_test(NAME cli.${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/${script} $<TARGET_FILE:thermodem> ${scenario}
                   ${CMAKE_CURRENT_BINARY_DIR}/${name})
  if(ARGN STREQUAL "THREADS")
    set_tests_properties(cli.${name} PROPERTIES LABELS "${labels}" PROCESSORS 2)
  else()
    set_tests_properties(cli.${name} PROPERTIES LABELS "${labels}" ENVIRONMENT ${THERMODEM_TEST_ENV})
  endif()
endfunction()

set(APP ${CMAKE_CURRENT_SOURCE_DIR}/app)
thermodem_cli_test(determinism_threads determinism.sh ${APP}/small_ucs.toml cli THREADS)
thermodem_cli_test(run_outputs run_outputs.sh ${APP}/small_ucs.toml cli)
thermodem_cli_test(thermal_outputs thermal_outputs.sh
                   ${CMAKE_SOURCE_DIR}/examples/heat_fixed_temperature.toml cli)
thermodem_cli_test(coupled_outputs coupled_outputs.sh ${APP}/small_coupled.toml cli THREADS)
thermodem_cli_test(guard_stops_unstable guard_stops_unstable.sh ${APP}/unstable.toml "cli;unit")
thermodem_cli_test(guard_stops_unstable3d guard_stops_unstable.sh ${APP}/unstable3d.toml "cli;unit")
thermodem_cli_test(resume resume.sh ${APP}/small_ucs_checkpoints.toml cli)
thermodem_cli_test(coupled_resume coupled_resume.sh ${APP}/small_coupled.toml cli)
thermodem_cli_test(crack_conduction crack_conduction.sh ${APP}/small_coupled.toml cli)
thermodem_cli_test(borehole_resume coupled_resume.sh ${APP}/small_borehole.toml cli)
# restart at several interrupt points, for every kind of run
foreach(kind toy_ucs toy_brazilian small_coupled small_borehole small_dynamic small_staged
             brazilian3d_interrupt)
  thermodem_cli_test(interrupt_points.${kind} interrupt_points.sh ${APP}/${kind}.toml cli)
endforeach()
thermodem_cli_test(staged staged.sh ${APP}/small_staged.toml cli)
thermodem_cli_test(three_d three_d.sh ${APP} cli)
thermodem_cli_test(thermal_treatment thermal_treatment.sh ${CMAKE_SOURCE_DIR}/examples cli THREADS)
thermodem_cli_test(toy_calibration toy_calibration.sh ${APP} cli THREADS)
thermodem_cli_test(granite_regression granite_regression.sh
                   ${CMAKE_SOURCE_DIR}/examples/calibration/ucs_triangles_1cm.toml cli)
thermodem_cli_test(crushed_after_peak crushed_after_peak.sh
                   ${CMAKE_SOURCE_DIR}/examples/calibration/ucs_voronoi_1cm.toml cli)
thermodem_cli_test(borehole_study borehole_study.sh ${APP} cli THREADS)

# Python package tests (label "python"): pytest on the build tree's package (tests/python).
if(TARGET thermodem_python)
  add_test(NAME python.package
           COMMAND ${THERMODEM_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   --ignore=${CMAKE_CURRENT_SOURCE_DIR}/python/test_sweeps.py
                   ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.package PROPERTIES LABELS "python"
                       ENVIRONMENT "THERMODEM_BUILD=${CMAKE_BINARY_DIR};OMP_NUM_THREADS=1")
  # sweeps, calibrations and studies on the local, MPI (mpiexec) and Dask executors
  add_test(NAME python.sweeps
           COMMAND ${THERMODEM_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/python/test_sweeps.py)
  set_tests_properties(python.sweeps PROPERTIES LABELS "python" PROCESSORS 2
                       ENVIRONMENT "THERMODEM_BUILD=${CMAKE_BINARY_DIR};OMP_NUM_THREADS=1")
  # the thermal-shock example through `thermodem sweep` and its report (two runs side by side)
  add_test(NAME cli.thermal_shock
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/thermal_shock.sh $<TARGET_FILE:thermodem>
                   ${CMAKE_CURRENT_SOURCE_DIR}/app/thermal_shock_sweep.toml
                   ${CMAKE_CURRENT_BINARY_DIR}/thermal_shock)
  set_tests_properties(cli.thermal_shock PROPERTIES LABELS "cli;python" PROCESSORS 2
                       ENVIRONMENT "OMP_NUM_THREADS=1")
  # cmake --install into a fresh prefix: the program, the Python package (found relative to
  # it) and a C++ program built against the installed CMake package
  add_test(NAME cli.install
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/install.sh ${CMAKE_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/install ${CMAKE_SOURCE_DIR})
  set_tests_properties(cli.install PROPERTIES LABELS "cli" ENVIRONMENT ${THERMODEM_TEST_ENV})
endif()
