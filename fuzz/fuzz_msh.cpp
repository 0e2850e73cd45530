// libFuzzer target: any bytes as a gmsh .msh file, read into a tessellation and built into a
// specimen. Bad input must end in InputError; nothing else may escape or crash.
#include "common/errors.hpp"
#include "specimen/gmsh_mesher.hpp"
#include "specimen/specimen_builder.hpp"

#include <cstdint>
#include <fstream>
#include <string>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = "/tmp/thermodem_fuzz_mesh_" + std::to_string(getpid()) + ".msh";
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), size);
    try {
        const thermodem::specimen::Tessellation t = thermodem::specimen::read_msh(path);
        thermodem::specimen::build_specimen(t, 1e-4);
    } catch (const thermodem::InputError&) {
    }
    return 0;
}
