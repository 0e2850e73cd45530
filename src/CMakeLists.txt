# thermodem_core: the library (geometry, specimens, DEM, heat lattice, coupling, measurements,
# I/O and the run drivers behind thermodem::Simulation). It knows nothing of processes,
# signals or stdout, and is position-independent so that the Python module can link it.
add_library(thermodem_core
  geometry/sphero_polygon.cpp
  geometry/sphero_polyhedron.cpp
  geometry/face_quadrature.cpp
  specimen/tessellation.cpp
  specimen/square_grid.cpp
  specimen/gmsh_mesher.cpp
  specimen/voronoi.cpp
  specimen/tessellation3d.cpp
  specimen/voronoi3d.cpp
  specimen/gmsh_mesher3d.cpp
  specimen/specimen_builder.cpp
  specimen/specimen_builder3d.cpp
  specimen/grain_groups.cpp
  specimen/material_assignment.cpp
  dem/world.cpp
  dem/polyhedron_contact.cpp
  dem/world3.cpp
  dem/guard3.cpp
  dem/broad_phase3.cpp
  dem/guard.cpp
  dem/laws/law_table.cpp
  dem/laws/law_kernels3.cpp
  dem/broad_phase.cpp
  dem/time_step.cpp
  measure/measurements.cpp
  measure/crack_analysis.cpp
  measure/measurements3.cpp
  io/scenario_reader.cpp
  io/scenario.cpp
  io/plausibility.cpp
  io/vtk_writer.cpp
  io/vtu_writer3.cpp
  io/output.cpp
  io/checkpoint.cpp
  io/vti_writer.cpp
  lbm/heat_lattice.cpp
  coupling/thermal_expansion.cpp
  coupling/grain_lattice_map.cpp
  coupling/crack_conduction.cpp
  coupling/relaxation.cpp
  coupling/increment_halving.cpp
  run/simulation.cpp
  run/prepared_world.cpp
  run/grain_run.cpp
  run/mechanical_run.cpp
  run/prepared_world3.cpp
  run/thermal_run.cpp
  run/lattice_setup.cpp
  run/coupled_run.cpp
  run/staged_run.cpp
  run/borehole_monitor.cpp
)
set_target_properties(thermodem_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The 3D step's units round every product on its own (no fused multiply-add contraction):
# with contraction, where the compiler fuses a*b + c depends on how it inlined the code, so
# an edit that leaves the arithmetic alone could still change the bits of 3D results. Without
# it, a restructuring of the 3D engine is proven by byte-identical outputs, as in 2D. (An
# inline helper that a compiler emits out of line in both a contracted 2D unit and one of
# these could still be taken from either by the linker; at -O3 they are inlined.)
set_source_files_properties(dem/polyhedron_contact.cpp dem/world3.cpp dem/broad_phase3.cpp
  PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# The 3D kernels' unit also drops the -frounding-math that CGAL's targets pass on (it uses no
# CGAL): with it, GCC 12 treats each sqrt as a call that reads the rounding mode and vectorises
# none of the lane loops of the bonds and bonded contacts (dem/laws/contact_lanes.hpp). The
# step runs in the default rounding mode, so the results are the same bits.
set_source_files_properties(dem/laws/law_kernels3.cpp PROPERTIES COMPILE_OPTIONS
  "-ffp-contract=off;-fno-rounding-math")
target_include_directories(thermodem_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/thermodem-${PROJECT_VERSION}>
  ${GMSH_INCLUDE_DIR})
target_link_libraries(thermodem_core PUBLIC Eigen3::Eigen tomlplusplus::tomlplusplus fmt::fmt
  nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX HDF5::HDF5 ${GMSH_LIBRARY} CGAL::CGAL
  ZLIB::ZLIB ${VORO_LIBRARY})
target_include_directories(thermodem_core PRIVATE ${VORO_INCLUDE_DIR})
target_compile_definitions(thermodem_core PUBLIC THERMODEM_VERSION="${PROJECT_VERSION}")
target_compile_options(thermodem_core INTERFACE ${THERMODEM_INTERFACE_FLAGS})

# thermodem_app: the command line's orchestration (calibration, studies, child processes,
# signals, the figure scripts), shared by the program and the Python module.
add_library(thermodem_app
  app/interrupt.cpp
  app/installation.cpp
  app/child_runs.cpp
  app/run_launcher.cpp
  app/calibration.cpp
  app/borehole_study.cpp
)
set_target_properties(thermodem_app PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(thermodem_app PUBLIC thermodem_core NLopt::nlopt)
target_compile_definitions(thermodem_app PRIVATE THERMODEM_PYTHON_DIR="${THERMODEM_PYTHON_DIR}")

add_executable(thermodem app/main.cpp)
target_link_libraries(thermodem PRIVATE thermodem_app CLI11::CLI11)
