#include "io/scenario_reader.hpp"

#include "common/errors.hpp"

#include "common/strings.hpp"
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

namespace thermodem::io {

Section::Section(const toml::table& table, std::string file, std::string path)
    : table_(&table), file_(std::move(file)), path_(std::move(path)) {}

std::string Section::where(const std::string& key) const {
    if (path_.empty()) return fmt::format("{}: {}", file_, key);
    if (key.empty()) return fmt::format("{}: [{}]", file_, path_);
    return fmt::format("{}: [{}] {}", file_, path_, key);
}

void Section::fail(const std::string& key, const std::string& message) const {
    throw InputError(fmt::format("{}: {}", where(key), message));
}

bool Section::has(const std::string& key) const {
    return table_->contains(key);
}

const toml::node* Section::get(const std::string& key) {
    read_.insert(key);
    return table_->get(key);
}

namespace {
std::string type_name(const toml::node& n) {
    switch (n.type()) {
    case toml::node_type::string:
        return "a string";
    case toml::node_type::integer:
        return "an integer";
    case toml::node_type::floating_point:
        return "a number";
    case toml::node_type::boolean:
        return "a boolean";
    case toml::node_type::array:
        return "an array";
    case toml::node_type::table:
        return "a table";
    default:
        return "a date/time";
    }
}
} // namespace

double Section::as_number(const std::string& key, const toml::node& node) const {
    if (auto f = node.value_exact<double>()) return *f;
    if (auto i = node.value_exact<std::int64_t>()) return static_cast<double>(*i);
    fail(key, fmt::format("expected a number, got {}", type_name(node)));
}

double Section::number(const std::string& key, Bounds bounds) {
    const toml::node* n = get(key);
    if (!n) fail(key, fmt::format("missing required key (a number {})", bounds.describe()));
    const double x = as_number(key, *n);
    if (!bounds.contains(x)) fail(key, fmt::format("must be {}, got {:g}", bounds.describe(), x));
    return x;
}

double Section::number(const std::string& key, double fallback, Bounds bounds) {
    return has(key) ? number(key, bounds) : (read_.insert(key), fallback);
}

std::optional<double> Section::optional_number(const std::string& key, Bounds bounds) {
    if (!has(key)) {
        read_.insert(key);
        return std::nullopt;
    }
    return number(key, bounds);
}

long Section::integer(const std::string& key, long min, long max) {
    const toml::node* n = get(key);
    if (!n) fail(key, fmt::format("missing required key (an integer in [{}, {}])", min, max));
    const auto i = n->value_exact<std::int64_t>();
    if (!i) fail(key, fmt::format("expected an integer, got {}", type_name(*n)));
    if (*i < min || *i > max)
        fail(key, fmt::format("must be an integer in [{}, {}], got {}", min, max, *i));
    return static_cast<long>(*i);
}

long Section::integer(const std::string& key, long fallback, long min, long max) {
    return has(key) ? integer(key, min, max) : (read_.insert(key), fallback);
}

bool Section::boolean(const std::string& key, bool fallback) {
    const toml::node* n = get(key);
    if (!n) return fallback;
    const auto b = n->value_exact<bool>();
    if (!b) fail(key, fmt::format("expected true or false, got {}", type_name(*n)));
    return *b;
}

std::string Section::string(const std::string& key) {
    const toml::node* n = get(key);
    if (!n) fail(key, "missing required key (a string)");
    const auto s = n->value_exact<std::string>();
    if (!s) fail(key, fmt::format("expected a string, got {}", type_name(*n)));
    return *s;
}

std::string Section::string(const std::string& key, const std::string& fallback) {
    return has(key) ? string(key) : (read_.insert(key), fallback);
}

std::string Section::choice(const std::string& key, const std::vector<std::string>& allowed) {
    if (!has(key)) {
        read_.insert(key);
        fail(key, fmt::format("missing required key; allowed: {}", join(allowed, ", ")));
    }
    const std::string value = string(key);
    for (const std::string& a : allowed)
        if (a == value) return value;
    fail(key, fmt::format("'{}' is not allowed; allowed: {}", value, join(allowed, ", ")));
}

std::string Section::choice(const std::string& key, const std::vector<std::string>& allowed,
                            const std::string& fallback) {
    return has(key) ? choice(key, allowed) : (read_.insert(key), fallback);
}

Vec2 Section::vec2(const std::string& key) {
    const toml::node* n = get(key);
    if (!n) fail(key, "missing required key (an array of two numbers [x, y])");
    const toml::array* a = n->as_array();
    if (!a || a->size() != 2)
        fail(key, fmt::format("expected an array of two numbers [x, y], got {}", type_name(*n)));
    return Vec2(as_number(key, *a->get(0)), as_number(key, *a->get(1)));
}

std::vector<double> Section::numbers(const std::string& key) {
    std::vector<double> out;
    const toml::node* n = get(key);
    if (!n) return out;
    const toml::array* a = n->as_array();
    if (!a) fail(key, fmt::format("expected an array of numbers, got {}", type_name(*n)));
    for (std::size_t i = 0; i < a->size(); ++i)
        out.push_back(as_number(key, *a->get(i)));
    return out;
}

std::vector<std::string> Section::strings(const std::string& key) {
    std::vector<std::string> out;
    const toml::node* n = get(key);
    if (!n) return out;
    const toml::array* a = n->as_array();
    if (!a) fail(key, fmt::format("expected an array of strings, got {}", type_name(*n)));
    for (std::size_t i = 0; i < a->size(); ++i) {
        const auto v = a->get(i)->value_exact<std::string>();
        if (!v)
            fail(key, fmt::format("element {} is {}, expected a string", i, type_name(*a->get(i))));
        out.push_back(*v);
    }
    return out;
}

std::vector<std::pair<double, double>> Section::pairs(const std::string& key) {
    std::vector<std::pair<double, double>> out;
    const toml::node* n = get(key);
    if (!n) return out;
    const toml::array* a = n->as_array();
    if (!a) fail(key, fmt::format("expected an array of [a, b] pairs, got {}", type_name(*n)));
    for (std::size_t i = 0; i < a->size(); ++i) {
        const toml::array* p = a->get(i)->as_array();
        if (!p || p->size() != 2) fail(key, fmt::format("element {} is not a pair [a, b]", i));
        out.emplace_back(as_number(key, *p->get(0)), as_number(key, *p->get(1)));
    }
    return out;
}

std::vector<std::string> Section::keys() const {
    std::vector<std::string> out;
    for (const auto& [k, v] : *table_)
        out.emplace_back(k.str());
    return out;
}

Section Section::table(const std::string& key) {
    auto t = optional_table(key);
    if (!t) fail(key, "missing required table");
    return *t;
}

std::optional<Section> Section::optional_table(const std::string& key) {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    const toml::table* t = n->as_table();
    if (!t) fail(key, fmt::format("expected a table [{}], got {}", key, type_name(*n)));
    return Section(*t, file_, path_.empty() ? key : path_ + "." + key);
}

std::vector<Section> Section::tables(const std::string& key) {
    std::vector<Section> out;
    const toml::node* n = get(key);
    if (!n) return out;
    const toml::array* a = n->as_array();
    if (!a || !a->is_array_of_tables())
        fail(key, fmt::format("expected an array of tables [[{}]], got {}", key, type_name(*n)));
    for (std::size_t i = 0; i < a->size(); ++i)
        out.emplace_back(*a->get(i)->as_table(), file_,
                         fmt::format("{}{}[{}]", path_.empty() ? "" : path_ + ".", key, i));
    return out;
}

std::vector<std::string> Section::unread_keys() const {
    std::vector<std::string> keys;
    for (const auto& [k, v] : *table_)
        if (!read_.count(std::string(k.str()))) keys.emplace_back(k.str());
    return keys;
}

void Section::finish(const std::vector<std::string>& extra_allowed) const {
    for (const auto& [k, v] : *table_) {
        const std::string key(k.str());
        if (read_.count(key)) continue;
        if (std::find(extra_allowed.begin(), extra_allowed.end(), key) != extra_allowed.end())
            continue;
        std::vector<std::string> allowed(read_.begin(), read_.end());
        allowed.insert(allowed.end(), extra_allowed.begin(), extra_allowed.end());
        fail(key, fmt::format("unknown key; allowed here: {}", join(allowed, ", ")));
    }
}

std::string read_toml_bytes(const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        throw InputError(fmt::format("{}: scenario file not found (or not a regular file)", path));
    std::ifstream in(path, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    if (!in) throw InputError(fmt::format("{}: cannot read the scenario file", path));
    return bytes.str();
}

toml::table parse_toml_text(const std::string& text, const std::string& origin) {
    try {
        return toml::parse(text, origin);
    } catch (const toml::parse_error& e) {
        throw InputError(fmt::format("{}:{}:{}: TOML syntax error: {}", origin,
                                     e.source().begin.line, e.source().begin.column,
                                     e.description()));
    }
}

toml::table parse_toml_file(const std::string& path) {
    return parse_toml_text(read_toml_bytes(path), path);
}

} // namespace thermodem::io
