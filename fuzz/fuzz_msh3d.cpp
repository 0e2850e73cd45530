// libFuzzer target: any bytes as a 3D gmsh .msh file, read into a 3D tessellation and built
// into a specimen of sphero-polyhedra. Bad input must end in InputError; nothing else may
// escape or crash.
#include "common/errors.hpp"
#include "specimen/gmsh_mesher3d.hpp"
#include "specimen/specimen_builder3d.hpp"

#include <cstdint>
#include <fstream>
#include <string>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = "/tmp/thermodem_fuzz_mesh3d_" + std::to_string(getpid()) + ".msh";
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), size);
    try {
        const thermodem::specimen::Tessellation3D t = thermodem::specimen::read_msh3d(path);
        thermodem::specimen::build_specimen3(t, 1e-3);
    } catch (const thermodem::InputError&) {
    }
    return 0;
}
