#include "app/installation.hpp"

#include "common/errors.hpp"

#include <filesystem>
#include <fmt/format.h>

namespace thermodem::app {

namespace fs = std::filesystem;

namespace {
std::string& stored_program() {
    static std::string path;
    return path;
}
} // namespace

void set_program_path(const std::string& path) {
    std::error_code ec;
    const fs::path p = fs::weakly_canonical(path, ec);
    stored_program() = ec ? path : p.string();
}

const std::string& program_path() {
    if (stored_program().empty())
        throw RunError("the thermodem program is not known (app::set_program_path): child runs "
                       "need it");
    return stored_program();
}

bool program_path_known() {
    return !stored_program().empty();
}

std::string python_package_dir() {
    if (stored_program().empty()) return {};
    const fs::path bin = fs::path(stored_program()).parent_path();
    // the build tree, then the install tree (THERMODEM_PYTHON_DIR is relative to the prefix)
    for (const fs::path& dir : {bin / "python", bin / ".." / THERMODEM_PYTHON_DIR}) {
        std::error_code ec;
        if (fs::is_regular_file(dir / "thermodem" / "__init__.py", ec))
            return fs::weakly_canonical(dir, ec).string();
    }
    return {};
}

} // namespace thermodem::app
