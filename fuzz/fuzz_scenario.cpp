// libFuzzer target: any bytes as a scenario file. Bad input must end in InputError (the exit
// code 2 path); nothing else may escape, crash or trip a sanitizer.
#include "common/errors.hpp"
#include "io/scenario.hpp"

#include <cstdint>
#include <fstream>
#include <string>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = "/tmp/thermodem_fuzz_scenario_" + std::to_string(getpid()) + ".toml";
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), size);
    try {
        thermodem::io::load_scenario(path);
    } catch (const thermodem::InputError&) {
    }
    return 0;
}
