#include "app/child_runs.hpp"
#include "app/installation.hpp"

#include "common/errors.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

extern char** environ;

namespace thermodem::app {

namespace fs = std::filesystem;

std::string resolve_relative_to(const std::string& file, const std::string& path) {
    if (path.empty() || fs::path(path).is_absolute()) return path;
    return (fs::path(file).parent_path() / path).string();
}

void write_scenario_copy(const std::string& base_file, toml::table scenario, const std::string& out,
                         const std::string& origin) {
    if (toml::table* sp = scenario["specimen"].as_table())
        for (const char* key : {"path", "from_checkpoint"})
            if (auto path = (*sp)[key].value<std::string>())
                sp->insert_or_assign(key,
                                     fs::absolute(resolve_relative_to(base_file, *path)).string());
    if (toml::table* out_table = scenario["output"].as_table()) out_table->erase("figures");
    std::ofstream f(out);
    f << "# written by " << origin << " from " << base_file << "\n" << scenario << "\n";
    if (!f) throw RunError(fmt::format("{}: cannot write the scenario", out));
}

pid_t spawn_run(const std::string& scenario, const std::string& out, const std::string& log,
                int threads, bool figures) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    const std::string& exe = program_path();
    std::vector<std::string> args = {
        "thermodem", "run",        scenario, "-o", out, "--threads", std::to_string(threads),
        "--quiet",   "--overwrite"}; // the calibration or study owns the folder
    if (!figures) args.push_back("--no-figures");
    std::vector<char*> argv;
    for (std::string& a : args)
        argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    const int rc = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) throw RunError(fmt::format("cannot start {} ({})", exe, std::strerror(rc)));
    return pid;
}

int exit_code_of(int wait_status) {
    return WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : 128 + WTERMSIG(wait_status);
}

int wait_for(pid_t pid) {
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) return -1;
    return exit_code_of(status);
}

namespace {

/// This process's environment with the package next to this program first on PYTHONPATH (then
/// the PYTHONPATH it had) and THERMODEM_PROGRAM set to this program, so that the package's
/// scripts start the same program's child runs.
std::vector<std::string> python_environment() {
    std::vector<std::string> env;
    const std::string package_dir = python_package_dir();
    std::string python_path = package_dir;
    for (char** e = environ; *e; ++e) {
        const std::string entry = *e;
        if (entry.rfind("PYTHONPATH=", 0) == 0) {
            const std::string before = entry.substr(11);
            if (!before.empty()) python_path += (python_path.empty() ? "" : ":") + before;
        } else if (entry.rfind("THERMODEM_PROGRAM=", 0) != 0) {
            env.push_back(entry);
        }
    }
    if (!python_path.empty()) env.push_back("PYTHONPATH=" + python_path);
    if (program_path_known()) env.push_back("THERMODEM_PROGRAM=" + program_path());
    return env;
}

std::vector<char*> c_strings(std::vector<std::string>& strings) {
    std::vector<char*> pointers;
    for (std::string& s : strings)
        pointers.push_back(s.data());
    pointers.push_back(nullptr);
    return pointers;
}

/// $THERMODEM_PYTHON (a site's interpreter with its mpi4py or Dask); else Debian's, which has
/// the python3-* modules the scripts use; else the one on PATH.
std::string python_interpreter() {
    if (const char* chosen = std::getenv("THERMODEM_PYTHON"); chosen && *chosen) return chosen;
    return std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

} // namespace

int run_python_module(const std::string& module, const std::vector<std::string>& arguments) {
    std::vector<std::string> args = {python_interpreter(), "-m", "thermodem." + module};
    args.insert(args.end(), arguments.begin(), arguments.end());
    std::vector<std::string> env = python_environment();
    std::vector<char*> argv = c_strings(args), envp = c_strings(env);
    pid_t pid = 0;
    if (posix_spawnp(&pid, python_interpreter().c_str(), nullptr, nullptr, argv.data(),
                     envp.data()) != 0)
        return 1;
    const int status = wait_for(pid);
    return status < 0 ? 1 : status;
}

void exec_python_cli(const std::vector<std::string>& arguments, bool under_mpi) {
    // argv[0] the interpreter's path: Python's sys.executable, which Dask and mpi4py start
    // their workers with, comes from it
    std::vector<std::string> args = {python_interpreter()};
    if (under_mpi) args.insert(args.end(), {"-m", "mpi4py.futures"});
    args.insert(args.end(), {"-m", "thermodem"});
    args.insert(args.end(), arguments.begin(), arguments.end());
    std::vector<std::string> env = python_environment();
    std::vector<char*> argv = c_strings(args), envp = c_strings(env);
    execvpe(python_interpreter().c_str(), argv.data(), envp.data());
    throw RunError(fmt::format("cannot start {} -m thermodem ({})", python_interpreter(),
                               std::strerror(errno)));
}

int make_figures(const std::string& out_dir) {
    return run_python_module("figures", {out_dir});
}

} // namespace thermodem::app
