#include "app/borehole_study.hpp"

#include "app/child_runs.hpp"
#include "app/interrupt.hpp"
#include "common/errors.hpp"
#include "io/scenario.hpp"
#include "io/scenario_reader.hpp"
#include "run/borehole_monitor.hpp"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fmt/format.h>
#include <sys/wait.h>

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

struct StudyRun {
    StudyRun(std::string n, std::string file) : name(std::move(n)), scenario(std::move(file)) {}
    std::string name, scenario;
    pid_t pid = 0;
    int rc = -1;
    std::chrono::steady_clock::time_point start{};
};

/// Runs every job, at most `jobs` at once; on an interrupt or an error no child outlives the
/// study.
void run_all(std::vector<StudyRun>& runs, const std::string& out, int jobs, bool progress) {
    std::vector<StudyRun*> running;
    std::size_t next = 0;
    const auto stop_all = [&] {
        for (StudyRun* r : running) {
            kill(r->pid, SIGTERM);
            r->rc = wait_for(r->pid);
        }
    };
    try {
        while (next < runs.size() || !running.empty()) {
            while (next < runs.size() && static_cast<int>(running.size()) < jobs) {
                StudyRun& r = runs[next++];
                r.start = std::chrono::steady_clock::now();
                r.pid = spawn_run(r.scenario, fmt::format("{}/runs/{}", out, r.name),
                                  fmt::format("{}/runs/{}.log", out, r.name), 1, true);
                if (progress) fmt::print(stderr, "study: started {}\n", r.name);
                running.push_back(&r);
            }
            int status = 0;
            const pid_t done = waitpid(-1, &status, 0);
            if (done < 0) {
                if (errno != EINTR) throw RunError("study borehole: lost track of its runs");
                if (interrupt_requested()) break;
                continue;
            }
            for (std::size_t i = 0; i < running.size(); ++i) {
                if (running[i]->pid != done) continue;
                StudyRun& r = *running[i];
                r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
                const double wall =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - r.start)
                        .count();
                if (progress)
                    fmt::print(stderr, "study: {} finished (exit {}) in {:.0f} s\n", r.name, r.rc,
                               wall);
                running.erase(running.begin() + static_cast<long>(i));
                break;
            }
            if (interrupt_requested()) break;
        }
    } catch (...) {
        stop_all();
        throw;
    }
    stop_all(); // after an interrupt: the children stop too (they write what they have)
}

} // namespace

int run_borehole_study(const BoreholeStudyOptions& o) {
    check_study_scenario(o.homogeneous);
    check_study_scenario(o.heterogeneous);
    if (o.seeds.empty()) throw InputError("study borehole: --seeds needs at least one seed");
    fs::create_directories(o.out_dir + "/scenarios");
    fs::create_directories(o.out_dir + "/runs");
    std::vector<StudyRun> runs;
    {
        const std::string file = o.out_dir + "/scenarios/homogeneous.toml";
        write_scenario_copy(o.homogeneous, toml::parse_file(o.homogeneous), file,
                            "thermodem study borehole");
        runs.emplace_back("homogeneous", file);
    }
    for (long seed : o.seeds) {
        toml::table table = toml::parse_file(o.heterogeneous);
        if (!table["run"].as_table()) table.insert("run", toml::table{});
        table["run"].as_table()->insert_or_assign("seed", seed);
        const std::string name = fmt::format("heterogeneous_seed{}", seed);
        const std::string file = fmt::format("{}/scenarios/{}.toml", o.out_dir, name);
        write_scenario_copy(o.heterogeneous, std::move(table), file, "thermodem study borehole");
        runs.emplace_back(name, file);
    }
    run_all(runs, o.out_dir, o.jobs, o.progress);
    if (interrupt_requested()) {
        fmt::print(stderr, "study interrupted: the runs so far are in {}/runs\n", o.out_dir);
        return kExitInterrupted;
    }
    std::string failed;
    for (const StudyRun& r : runs)
        if (r.rc != 0)
            failed +=
                fmt::format(" {} (exit {}, see {}/runs/{}.log)", r.name, r.rc, o.out_dir, r.name);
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
