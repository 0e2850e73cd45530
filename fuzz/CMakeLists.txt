# libFuzzer targets (tools/build.sh fuzz): the scenario reader and the 2D and 3D .msh readers must turn
# any input into a result or an InputError, never a crash, a hang or undefined behaviour.
foreach(target fuzz_scenario fuzz_msh fuzz_msh3d)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE thermodem_core)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
