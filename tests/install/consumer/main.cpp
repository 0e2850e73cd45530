// Runs a scenario through the installed library's public API: consumer SCENARIO OUT.
#include <thermodem/simulation.hpp>

#include <cstdio>

int main(int argc, char** argv) {
    if (argc != 3) return 2;
    thermodem::RunOptions options;
    options.out_dir = argv[2];
    thermodem::Simulation sim = thermodem::Simulation::from_file(argv[1], options);
    while (!sim.finished())
        sim.step(100);
    const int rc = sim.finish();
    std::printf("%ld steps, %s\n", sim.world().step_count(),
                std::string(thermodem::to_string(sim.stop_reason())).c_str());
    return rc;
}
