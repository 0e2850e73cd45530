// Strict reading of TOML scenario tables. Every key read is remembered; finish() rejects any
// key left unread (a misspelt or unknown key). Every error names the file, the table and the
// key, says what was wrong and what is allowed.
#pragma once

#include "common/bounds.hpp"
#include "common/keywords.hpp"
#include "common/vec.hpp"

#include <optional>
#include <set>
#include <string>
#include <toml++/toml.h>
#include <vector>

namespace thermodem::io {

using thermodem::Bounds; ///< common/bounds.hpp

class Section {
  public:
    Section(const toml::table& table, std::string file, std::string path);

    bool has(const std::string& key) const;
    double number(const std::string& key, Bounds bounds);
    double number(const std::string& key, double fallback, Bounds bounds);
    std::optional<double> optional_number(const std::string& key, Bounds bounds);
    long integer(const std::string& key, long fallback, long min, long max);
    long integer(const std::string& key, long min, long max);
    bool boolean(const std::string& key, bool fallback);
    std::string string(const std::string& key);
    std::string string(const std::string& key, const std::string& fallback);
    std::string choice(const std::string& key, const std::vector<std::string>& allowed);
    std::string choice(const std::string& key, const std::vector<std::string>& allowed,
                       const std::string& fallback);
    /// A keyword choice parsed into its enum (common/keywords.hpp); with `fallback` optional.
    template <class E, std::size_t N>
    E choice(const std::string& key, const KeywordTable<E, N>& table) {
        const std::string value = choice(key, keyword_names(table));
        for (const auto& [e, name] : table)
            if (name == value) return e;
        return table.front().first; // not reached: choice() allowed only these
    }
    template <class E, std::size_t N>
    E choice(const std::string& key, const KeywordTable<E, N>& table, E fallback) {
        return has(key) ? choice(key, table) : (read_.insert(key), fallback);
    }
    Vec2 vec2(const std::string& key);
    /// Array of numbers; absent: empty.
    std::vector<double> numbers(const std::string& key);
    /// Array of strings; absent: empty.
    std::vector<std::string> strings(const std::string& key);
    /// Array of [a, b] number pairs; absent: empty.
    std::vector<std::pair<double, double>> pairs(const std::string& key);

    /// The keys of this table, in the file's order.
    std::vector<std::string> keys() const;
    /// The keys not read so far.
    std::vector<std::string> unread_keys() const;

    Section table(const std::string& key);
    std::optional<Section> optional_table(const std::string& key);
    std::vector<Section>
    tables(const std::string& key); ///< array of tables ([[key]]); may be empty

    /// Throws InputError for a key that was never read, listing the keys this table allows.
    void finish(const std::vector<std::string>& extra_allowed = {}) const;

    /// "file: [path] key" for messages.
    std::string where(const std::string& key) const;
    [[noreturn]] void fail(const std::string& key, const std::string& message) const;
    const std::string& file() const { return file_; }

  private:
    const toml::node* get(const std::string& key);
    double as_number(const std::string& key, const toml::node& node) const;

    const toml::table* table_;
    std::string file_;
    std::string path_;
    std::set<std::string> read_;
};

/// Parses a TOML file; a syntax error becomes an InputError with file:line:column.
toml::table parse_toml_file(const std::string& path);
/// The bytes of a scenario file (InputError when it is missing or not a regular file).
std::string read_toml_bytes(const std::string& path);
/// Parses TOML text; `origin` names it in the syntax error.
toml::table parse_toml_text(const std::string& text, const std::string& origin);

} // namespace thermodem::io
