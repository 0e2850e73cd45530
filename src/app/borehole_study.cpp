#include "app/borehole_study.hpp"

#include "app/child_runs.hpp"
#include "app/interrupt.hpp"
#include "app/run_launcher.hpp"
#include "common/errors.hpp"
#include "io/scenario.hpp"
#include "io/scenario_reader.hpp"
#include "run/borehole_monitor.hpp"

#include <filesystem>
#include <fmt/format.h>

namespace thermodem::app {

namespace fs = std::filesystem;

namespace {

/// Refuses a scenario the study cannot compare: not coupled, or without a heated borehole.
void check_study_scenario(const std::string& file) {
    const io::Scenario sc = io::load_scenario(file);
    const bool borehole = io::is_coupled(sc) &&
                          sc.coupling->mode == io::CouplingMode::quasi_static &&
                          run::find_borehole_region(sc) != nullptr;
    if (!borehole)
        throw InputError(fmt::format(
            "{}: the borehole study needs a quasi-static coupled scenario with a heated "
            "borehole: a [[thermal.region]] with shape \"circle\", role \"void\" or \"heater\" "
            "and a fixed_temperature condition",
            file));
}

} // namespace

int run_borehole_study(const BoreholeStudyOptions& o) {
    check_study_scenario(o.homogeneous);
    check_study_scenario(o.heterogeneous);
    if (o.seeds.empty()) throw InputError("study borehole: --seeds needs at least one seed");
    fs::create_directories(o.out_dir + "/scenarios");
    fs::create_directories(o.out_dir + "/runs");
    std::vector<ChildRun> runs;
    const auto add_run = [&](const std::string& name, const std::string& file) {
        runs.push_back({name, file, fmt::format("{}/runs/{}", o.out_dir, name),
                        fmt::format("{}/runs/{}.log", o.out_dir, name), o.run_threads, true});
    };
    {
        const std::string file = o.out_dir + "/scenarios/homogeneous.toml";
        write_scenario_copy(o.homogeneous, toml::parse_file(o.homogeneous), file,
                            "thermodem study borehole");
        add_run("homogeneous", file);
    }
    for (long seed : o.seeds) {
        toml::table table = toml::parse_file(o.heterogeneous);
        if (!table["run"].as_table()) table.insert("run", toml::table{});
        table["run"].as_table()->insert_or_assign("seed", seed);
        const std::string name = fmt::format("heterogeneous_seed{}", seed);
        const std::string file = fmt::format("{}/scenarios/{}.toml", o.out_dir, name);
        write_scenario_copy(o.heterogeneous, std::move(table), file, "thermodem study borehole");
        add_run(name, file);
    }
    LocalRunLauncher local(o.jobs, o.progress ? "study" : "");
    const std::vector<int> exit_codes = (o.launcher ? *o.launcher : local).run(runs);
    if (interrupt_requested()) {
        fmt::print(stderr, "study interrupted: the runs so far are in {}/runs\n", o.out_dir);
        return kExitInterrupted;
    }
    std::string failed;
    for (std::size_t i = 0; i < runs.size(); ++i)
        if (exit_codes[i] != 0)
            failed +=
                fmt::format(" {} (exit {}, see {})", runs[i].name, exit_codes[i], runs[i].log);
    if (!failed.empty()) throw RunError("study borehole: runs failed:" + failed);
    if (run_python_module("borehole_report", {o.out_dir}) != 0)
        throw RunError(fmt::format("study borehole: the comparison (tools/borehole_study.py) "
                                   "failed; the runs are complete in {}/runs",
                                   o.out_dir));
    if (o.progress)
        fmt::print(stderr, "study: report in {}/report.md, figures in {}/study_sheet.png\n",
                   o.out_dir, o.out_dir);
    return 0;
}

} // namespace thermodem::app
