// Named flat arrays in and out of a state store, so that a solver saves and restores its complete
// state without knowing the file format (io/checkpoint.cpp stores them in HDF5).
#pragma once

#include "common/vec.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace thermodem {

class StateSink {
  public:
    virtual ~StateSink() = default;
    virtual void put(const std::string& name, const std::vector<double>& values) = 0;
    virtual void put(const std::string& name, const std::vector<std::int64_t>& values) = 0;
};

class StateSource {
  public:
    virtual ~StateSource() = default;
    /// Throws RunError when the name is missing or its length is not `expected` (when ≥ 0).
    virtual std::vector<double> doubles(const std::string& name, long expected = -1) = 0;
    virtual std::vector<std::int64_t> integers(const std::string& name, long expected = -1) = 0;
};

// --- packing helpers -------------------------------------------------------------------
inline std::vector<double> flatten(const std::vector<Vec2>& v) {
    std::vector<double> out;
    out.reserve(2 * v.size());
    for (const Vec2& x : v)
        out.insert(out.end(), {x.x(), x.y()});
    return out;
}
inline std::vector<Vec2> unflatten(const std::vector<double>& v) {
    std::vector<Vec2> out(v.size() / 2);
    for (std::size_t i = 0; i < out.size(); ++i)
        out[i] = Vec2(v[2 * i], v[2 * i + 1]);
    return out;
}
template <class T> std::vector<std::int64_t> widen(const std::vector<T>& v) {
    return std::vector<std::int64_t>(v.begin(), v.end());
}
template <class T> std::vector<T> narrow(const std::vector<std::int64_t>& v) {
    std::vector<T> out(v.size());
    for (std::size_t i = 0; i < v.size(); ++i)
        out[i] = static_cast<T>(v[i]);
    return out;
}

} // namespace thermodem
