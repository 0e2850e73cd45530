#include "app/child_runs.hpp"
#include "app/installation.hpp"

#include "common/errors.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <spawn.h>
#include <sys/wait.h>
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
        if (auto path = (*sp)["path"].value<std::string>())
            sp->insert_or_assign("path",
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

int wait_for(pid_t pid) {
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

int run_python_module(const std::string& module, const std::vector<std::string>& arguments) {
    const bool debian_python = std::filesystem::exists("/usr/bin/python3");
    std::vector<std::string> args = {"python3", "-m", "thermodem." + module};
    args.insert(args.end(), arguments.begin(), arguments.end());
    std::vector<char*> argv;
    for (std::string& a : args)
        argv.push_back(a.data());
    argv.push_back(nullptr);
    // the package next to this program first (PYTHONPATH), then the interpreter's own path
    std::vector<std::string> env;
    const std::string package_dir = python_package_dir();
    std::string python_path = package_dir;
    for (char** e = environ; *e; ++e) {
        const std::string entry = *e;
        if (entry.rfind("PYTHONPATH=", 0) == 0) {
            const std::string before = entry.substr(11);
            if (!before.empty()) python_path += (python_path.empty() ? "" : ":") + before;
        } else {
            env.push_back(entry);
        }
    }
    if (!python_path.empty()) env.push_back("PYTHONPATH=" + python_path);
    std::vector<char*> envp;
    for (std::string& e : env)
        envp.push_back(e.data());
    envp.push_back(nullptr);
    pid_t pid = 0;
    // Debian's interpreter has the python3-* modules the scripts use; else the one on PATH
    const int rc =
        debian_python
            ? posix_spawn(&pid, "/usr/bin/python3", nullptr, nullptr, argv.data(), envp.data())
            : posix_spawnp(&pid, "python3", nullptr, nullptr, argv.data(), envp.data());
    if (rc != 0) return 1;
    const int status = wait_for(pid);
    return status < 0 ? 1 : status;
}

int make_figures(const std::string& out_dir) {
    return run_python_module("figures", {out_dir});
}

} // namespace thermodem::app
