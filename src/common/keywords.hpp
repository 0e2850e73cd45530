// Keyword tables: the enum a scenario keyword stands for, parsed once when the scenario is read
// (io::Section::choice) and written back by name in outputs (summary.json, run.log).
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace thermodem {

template <class E, std::size_t N>
using KeywordTable = std::array<std::pair<E, std::string_view>, N>;

/// The keyword of `value` (every enumerator has one).
template <class E, std::size_t N>
constexpr std::string_view keyword_of(const KeywordTable<E, N>& table, E value) {
    for (const auto& [e, name] : table)
        if (e == value) return name;
    return {};
}

/// The keywords of a table, in its order (for "allowed: ..." messages).
template <class E, std::size_t N>
std::vector<std::string> keyword_names(const KeywordTable<E, N>& table) {
    std::vector<std::string> names;
    for (const auto& entry : table)
        names.emplace_back(entry.second);
    return names;
}

} // namespace thermodem
