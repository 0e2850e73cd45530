#pragma once

#include <string>
#include <vector>

namespace thermodem {

/// "a, b, c" (used in messages that list what is allowed).
inline std::string join(const std::vector<std::string>& items, const std::string& sep = ", ") {
    std::string out;
    for (const std::string& s : items)
        out += (out.empty() ? "" : sep) + s;
    return out;
}

} // namespace thermodem
