add_executable(thermodem-bench bench_dem_step.cpp bench_dem_step3d.cpp bench_heat_step.cpp)
target_link_libraries(thermodem-bench PRIVATE thermodem_core benchmark::benchmark)
