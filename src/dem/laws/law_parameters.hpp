// How a law sees its input and holds its parameters, without dem/ knowing the laws' types.
//
// Each law declares its own `Params` struct. A material keeps one `LawParameters` per kind of
// law (contact, bond) holding the active law's Params; the world keeps the per-pair tables
// (std::vector<Params>, material pair a·n + b) the kernels index, each built by the law's entry
// in laws/law_table.cpp. Only the entry's functions cast back to the law's own type.
#pragma once

#include "common/bounds.hpp"

#include <any>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace thermodem::dem {

/// Where a law reads its parameters: the keys of one [[material]] table (io::Section behind
/// it). Each call marks the key as read; a missing or out-of-bounds value is an InputError
/// naming the file, the table and the key.
class ParameterSource {
  public:
    /// A number that must be given, within `bounds`.
    virtual double number(const std::string& key, const Bounds& bounds) = 0;
    /// A number that may be left out (then `fallback`), within `bounds` when given.
    virtual double number(const std::string& key, double fallback, const Bounds& bounds) = 0;
    /// An InputError for a value the law refuses (e.g. two keys that contradict each other).
    [[noreturn]] virtual void fail(const std::string& key, const std::string& message) const = 0;

  protected:
    ~ParameterSource() = default;
};

/// Parameters read as another law's type.
struct LawParametersError : std::logic_error {
    using std::logic_error::logic_error;
};

/// One law's parameters (its Params struct) or a table of them (std::vector<Params>).
class LawParameters {
  public:
    LawParameters() = default;
    template <class P>
    requires(!std::is_same_v<std::decay_t<P>, LawParameters>) LawParameters(P params)
        : value_(std::move(params)) {}

    bool has_value() const { return value_.has_value(); }

    /// The parameters as the law's own type; LawParametersError when they belong to another law
    /// (a Material made for one law handed to a world running another).
    template <class P> const P& get() const {
        if (const P* p = std::any_cast<P>(&value_)) return *p;
        throw LawParametersError(std::string("law parameters of type ") + value_.type().name() +
                                 " read as " + typeid(P).name());
    }
    template <class P> P& get() {
        return const_cast<P&>(static_cast<const LawParameters&>(*this).get<P>());
    }

  private:
    std::any value_;
};

} // namespace thermodem::dem
