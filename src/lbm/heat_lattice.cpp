#include "lbm/heat_lattice.hpp"

#include "common/errors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

namespace thermodem::lbm {

template <class Desc>
HeatLattice<Desc>::HeatLattice(std::array<int, 3> cells, double spacing,
                               std::array<double, 3> origin, double time_step,
                               double initial_temperature)
    : n_(cells), dx_(spacing), dt_(time_step), origin_(origin),
      initial_temperature_(initial_temperature) {
    if (D == 2) n_[2] = 1;
    for (int d = 0; d < 3; ++d)
        pn_[d] = (d < D) ? n_[d] + 2 : 1;
    const std::size_t total = static_cast<std::size_t>(pn_[0]) * pn_[1] * pn_[2];
    for (int q = 0; q < Q; ++q) {
        f_[q].assign(total, Desc::w[q] * initial_temperature);
        f_next_[q].assign(total, Desc::w[q] * initial_temperature);
        offset_[q] = Desc::c[q][0] + static_cast<std::int64_t>(Desc::c[q][1]) * pn_[0] +
                     static_cast<std::int64_t>(Desc::c[q][2]) * pn_[0] * pn_[1];
    }
    omega_.assign(total, 0.0);
    ratio_.assign(total, 1.0);
    conductivity_.assign(cell_count(), 0.0);
    capacity_.assign(cell_count(), 0.0);
    initial_.assign(cell_count(), initial_temperature);
    void_.assign(cell_count(), 0);
    void_condition_.assign(cell_count(), -1);
    conditions_.push_back({BoundaryKind::insulated, TimeFunction::constant(0.0), "insulated"});
    side_condition_.assign(6, 0);
}

template <class Desc> std::int64_t HeatLattice<Desc>::padded(int cell) const {
    const int i = cell % n_[0];
    const int j = (cell / n_[0]) % n_[1];
    const int k = cell / (n_[0] * n_[1]);
    const int pk = D == 3 ? k + 1 : 0;
    return (static_cast<std::int64_t>(pk) * pn_[1] + (j + 1)) * pn_[0] + (i + 1);
}

template <class Desc> std::array<double, 3> HeatLattice<Desc>::centre(int cell) const {
    const int idx[3] = {cell % n_[0], (cell / n_[0]) % n_[1], cell / (n_[0] * n_[1])};
    std::array<double, 3> x{};
    for (int d = 0; d < 3; ++d)
        x[d] = d < D ? origin_[d] + (idx[d] + 0.5) * dx_ : 0.0;
    return x;
}

template <class Desc>
void HeatLattice<Desc>::set_uniform_material(double diffusivity, double rho_cp) {
    for (int c = 0; c < cell_count(); ++c)
        set_cell_material(c, diffusivity, rho_cp);
}

template <class Desc>
void HeatLattice<Desc>::set_cell_material(int cell, double diffusivity, double rho_cp) {
    conductivity_[cell] = diffusivity * rho_cp;
    capacity_[cell] = rho_cp;
    void_[cell] = 0;
    void_condition_[cell] = -1;
}

template <class Desc> int HeatLattice<Desc>::add_condition(BoundaryCondition bc) {
    conditions_.push_back(std::move(bc));
    return static_cast<int>(conditions_.size()) - 1;
}

template <class Desc> void HeatLattice<Desc>::set_side(Side side, int condition) {
    side_condition_[static_cast<int>(side)] = condition;
}

template <class Desc> void HeatLattice<Desc>::set_void(int cell, int condition) {
    void_[cell] = 1;
    void_condition_[cell] = condition;
}

template <class Desc> void HeatLattice<Desc>::set_fixed(int cell, int condition) {
    fixed_.emplace_back(padded(cell), condition);
    set_temperature(cell, conditions_[condition].value(time_));
}

template <class Desc> void HeatLattice<Desc>::write_equilibrium(std::int64_t p, double t) {
    for (int q = 1; q < Q; ++q)
        f_[q][p] = Desc::w[q] * t;
    f_[0][p] = t / ratio_[p] - (1.0 - Desc::w[0]) * t;
}

template <class Desc> void HeatLattice<Desc>::set_temperature(int cell, double temperature) {
    if (finalized_)
        write_equilibrium(padded(cell), temperature);
    else
        initial_[cell] = temperature;
}

template <class Desc> void HeatLattice<Desc>::finalize() {
    links_.clear();
    c0_ = 1e300;
    for (int c = 0; c < cell_count(); ++c)
        if (!void_[c]) {
            if (!(capacity_[c] > 0.0 && conductivity_[c] > 0.0))
                throw InputError("a material cell of the thermal lattice has no material (k and "
                                 "rho c_p must be > 0)");
            c0_ = std::min(c0_, capacity_[c]);
        }
    for (int c = 0; c < cell_count(); ++c) {
        const std::int64_t p = padded(c);
        omega_[p] = void_[c] ? 0.0 : 1.0 / relaxation_time<Desc>(conductivity_[c] / c0_, dt_, dx_);
        ratio_[p] = void_[c] ? 1.0 : c0_ / capacity_[c];
    }
    index_materials();
    uniform_ = true;
    uniform_omega_ = omega_[padded(0)];
    for (int c = 0; c < cell_count(); ++c)
        uniform_ = uniform_ && !void_[c] && omega_[padded(c)] == uniform_omega_ &&
                   ratio_[padded(c)] == 1.0;
    finalized_ = true;
    for (int c = 0; c < cell_count(); ++c)
        write_equilibrium(padded(c), initial_[c]);
    for (auto& [p, condition] : fixed_)
        write_equilibrium(p, conditions_[condition].value(time_));
    int material = 0;
    for (int c = 0; c < cell_count(); ++c) {
        if (void_[c]) continue;
        ++material;
        const int idx[3] = {c % n_[0], (c / n_[0]) % n_[1], c / (n_[0] * n_[1])};
        for (int q = 1; q < Q; ++q) {
            int condition = -1;
            int nb[3];
            for (int d = 0; d < 3; ++d)
                nb[d] = idx[d] + Desc::c[q][d];
            for (int d = 0; d < D; ++d) {
                if (nb[d] < 0) condition = side_condition_[2 * d];
                if (nb[d] >= n_[d]) condition = side_condition_[2 * d + 1];
            }
            if (condition < 0) {
                const int other = cell(nb[0], nb[1], nb[2]);
                if (void_[other]) condition = void_condition_[other];
            }
            if (condition >= 0) links_.push_back({padded(c), padded(c) + offset_[q], q, condition});
        }
    }
    if (material == 0)
        throw InputError("the thermal lattice has no material cell (every cell is void)");
    flux_sum_.assign(conditions_.size(), 0.0);
    flux_links_.assign(conditions_.size(), 0);
    for (const Link& l : links_)
        ++flux_links_[l.condition];
}

template <class Desc> void HeatLattice<Desc>::step() {
    if (!finalized_) finalize();
    collide_and_stream();
    time_ += dt_;
    ++steps_;
    apply_interfaces();
    apply_boundaries();
    for (int q = 0; q < Q; ++q)
        std::swap(f_[q], f_next_[q]);
}

template <class Desc> void HeatLattice<Desc>::index_materials() {
    std::map<std::pair<double, double>, int> index;
    omega_table_ = {0.0}; // 0: ghost and void cells (ω = 0 keeps their populations)
    ratio_table_ = {1.0};
    material_of_cell_.assign(omega_.size(), 0);
    indexed_ = true;
    for (int c = 0; c < cell_count() && indexed_; ++c) {
        if (void_[c]) continue;
        const std::int64_t p = padded(c);
        const auto [it, added] =
            index.try_emplace({omega_[p], ratio_[p]}, static_cast<int>(omega_table_.size()));
        if (added) {
            omega_table_.push_back(omega_[p]);
            ratio_table_.push_back(ratio_[p]);
        }
        indexed_ = omega_table_.size() <= 256;
        material_of_cell_[p] = static_cast<std::uint8_t>(it->second);
    }
    if (!indexed_) material_of_cell_.clear();
}

template <class Desc> void HeatLattice<Desc>::collide_and_stream() {
    if (uniform_)
        stream_rows<CellData::uniform>();
    else if (indexed_)
        stream_rows<CellData::indexed>();
    else
        stream_rows<CellData::per_cell>();
}

/// The fused collide-and-push kernel. Uniform: one ω for every cell and C = C0 (no per-cell
/// reads beyond the populations: 2·Q·8 bytes per cell); indexed: one byte per cell selects ω
/// and C0/C from small tables; otherwise ω and C0/C per cell (16 bytes).
template <class Desc>
template <typename HeatLattice<Desc>::CellData Mode>
void HeatLattice<Desc>::stream_rows() {
    const int rows = n_[1] * n_[2];
    const int nx = n_[0];
    const double* omega = omega_.data();
    const double* ratio = ratio_.data();
    const std::uint8_t* material = material_of_cell_.data();
    const double* omega_table = omega_table_.data();
    const double* ratio_table = ratio_table_.data();
    const double w_uniform = uniform_omega_;
#pragma omp parallel for schedule(static)
    for (int row = 0; row < rows; ++row) {
        const std::int64_t start = padded(row * nx);
        std::array<const double*, Q> in;
        std::array<double*, Q> out;
        for (int q = 0; q < Q; ++q) {
            in[q] = f_[q].data() + start;
            out[q] = f_next_[q].data() + start + offset_[q];
        }
        const double* w = omega + start;
        const double* r = ratio + start;
        const std::uint8_t* m = material + start;
#pragma omp simd
        for (int i = 0; i < nx; ++i) {
            double sum = 0.0;
            for (int q = 0; q < Q; ++q)
                sum += in[q][i];
            double om = w_uniform, t = sum;
            if constexpr (Mode == CellData::indexed) {
                om = omega_table[m[i]];
                t = sum * ratio_table[m[i]];
            } else if constexpr (Mode == CellData::per_cell) {
                om = w[i];
                t = sum * r[i];
            }
            out[0][i] = in[0][i] + om * (sum - (1.0 - Desc::w[0]) * t - in[0][i]);
            for (int q = 1; q < Q; ++q)
                out[q][i] = in[q][i] + om * (Desc::w[q] * t - in[q][i]);
        }
    }
}

template <class Desc>
void HeatLattice<Desc>::set_interfaces(const std::vector<InterfaceLink>& links) {
    if (!finalized_) finalize();
    std::vector<Interface> faces;
    faces.reserve(links.size());
    for (const InterfaceLink& link : links) {
        if (link.q < 1 || link.q >= Q || link.cell < 0 || link.cell >= cell_count())
            throw std::invalid_argument("interface: no such cell or direction");
        const int idx[3] = {link.cell % n_[0], (link.cell / n_[0]) % n_[1],
                            link.cell / (n_[0] * n_[1])};
        int nb[3];
        for (int d = 0; d < 3; ++d) {
            nb[d] = idx[d] + Desc::c[link.q][d];
            if (nb[d] < 0 || nb[d] >= n_[d])
                throw std::invalid_argument("interface: the face is on the lattice's boundary");
        }
        const int other = cell(nb[0], nb[1], nb[2]);
        if (void_[link.cell] || void_[other])
            throw std::invalid_argument("interface: a void cell is on one side of the face");
        if (!(link.conductance >= 0.0))
            throw std::invalid_argument("interface: the conductance must be >= 0");
        // t = 1/(1 + β), β = w_q C0 δx/(h δt); the reflected fraction 1 − t = β/(1 + β)
        const double reflected =
            link.conductance > 0.0
                ? 1.0 / (1.0 + link.conductance * dt_ / (Desc::w[link.q] * c0_ * dx_))
                : 1.0;
        // each face once: stored from the side whose direction is positive (q odd)
        const bool positive = link.q % 2 == 1;
        const std::int64_t pa = padded(link.cell), pb = padded(other);
        faces.push_back(positive ? Interface{pa, pb, link.q, reflected}
                                 : Interface{pb, pa, Desc::opposite[link.q], reflected});
    }
    std::sort(faces.begin(), faces.end(), [](const Interface& x, const Interface& y) {
        return x.a != y.a ? x.a < y.a : x.q < y.q;
    });
    for (std::size_t i = 1; i < faces.size(); ++i)
        if (faces[i].a == faces[i - 1].a && faces[i].q == faces[i - 1].q)
            throw std::invalid_argument("interface: a face is listed twice");
    // t = 1 in floating point (h infinite, or a crack closed to rounding): an intact face
    std::erase_if(faces, [](const Interface& f) { return 1.0 - f.reflected == 1.0; });
    interfaces_ = std::move(faces);
}

/// The partial bounce-back of the interfaces (see the header): of the two populations that
/// crossed a face in this step, the fraction 1 − t of each goes back where it came from.
template <class Desc> void HeatLattice<Desc>::apply_interfaces() {
    for (const Interface& face : interfaces_) {
        double& forward = f_next_[face.q][face.b];                  // g_q*(a), now at b
        double& backward = f_next_[Desc::opposite[face.q]][face.a]; // g_q̄*(b), now at a
        const double exchange = face.reflected * (forward - backward);
        forward -= exchange;
        backward += exchange;
    }
}

template <class Desc> void HeatLattice<Desc>::apply_boundaries() {
    std::fill(flux_sum_.begin(), flux_sum_.end(), 0.0);
    std::vector<double> value(conditions_.size());
    for (std::size_t c = 0; c < conditions_.size(); ++c)
        value[c] = conditions_[c].value(time_);
    for (const Link& l : links_) {
        const double out = f_next_[l.q][l.neighbour];
        const int back = Desc::opposite[l.q];
        double in = out;
        switch (conditions_[l.condition].kind) {
        case BoundaryKind::insulated:
            break;
        case BoundaryKind::fixed_temperature:
            in = -out + 2.0 * Desc::w[l.q] * value[l.condition];
            break;
        case BoundaryKind::fixed_flux:
            in = out + value[l.condition] * dt_ / (c0_ * dx_);
            break;
        }
        f_next_[back][l.cell] = in;
        flux_sum_[l.condition] += c0_ * dx_ * (in - out) / dt_;
    }
    for (const auto& [p, condition] : fixed_) {
        const double t = value[condition];
        for (int q = 1; q < Q; ++q)
            f_next_[q][p] = Desc::w[q] * t;
        f_next_[0][p] = t / ratio_[p] - (1.0 - Desc::w[0]) * t;
    }
}

template <class Desc> double HeatLattice<Desc>::temperature(int cell) const {
    if (void_[cell]) return std::numeric_limits<double>::quiet_NaN();
    const std::int64_t p = padded(cell);
    if (!finalized_) return initial_[cell];
    double sum = 0.0;
    for (int q = 0; q < Q; ++q)
        sum += f_[q][p];
    return sum * ratio_[p];
}

template <class Desc> std::vector<double> HeatLattice<Desc>::temperatures() const {
    std::vector<double> t(cell_count());
    for (int c = 0; c < cell_count(); ++c)
        t[c] = temperature(c);
    return t;
}

template <class Desc> double HeatLattice<Desc>::heat_content() const {
    double e = 0.0;
    for (int c = 0; c < cell_count(); ++c)
        if (!void_[c]) e += capacity_[c] * temperature(c);
    return e * std::pow(dx_, D);
}

template <class Desc> double HeatLattice<Desc>::mean_flux(int condition) const {
    return flux_links_[condition] ? flux_sum_[condition] / flux_links_[condition] : 0.0;
}

template <class Desc>
double HeatLattice<Desc>::temperature_at(const std::array<double, 3>& x) const {
    int lo[3] = {0, 0, 0};
    double frac[3] = {0, 0, 0};
    for (int d = 0; d < D; ++d) {
        const double s = std::clamp((x[d] - origin_[d]) / dx_ - 0.5, 0.0, n_[d] - 1.0);
        lo[d] = std::min(static_cast<int>(s), std::max(0, n_[d] - 2));
        frac[d] = n_[d] > 1 ? s - lo[d] : 0.0;
    }
    double sum = 0.0, weight = 0.0;
    for (int corner = 0; corner < (1 << D); ++corner) {
        int idx[3] = {lo[0], lo[1], lo[2]};
        double wgt = 1.0;
        for (int d = 0; d < D; ++d) {
            const int bit = (corner >> d) & 1;
            idx[d] = std::min(idx[d] + bit, n_[d] - 1);
            wgt *= bit ? frac[d] : 1.0 - frac[d];
        }
        const double t = temperature(cell(idx[0], idx[1], idx[2]));
        if (std::isnan(t) || wgt == 0.0) continue;
        sum += wgt * t;
        weight += wgt;
    }
    return weight > 0.0 ? sum / weight : std::numeric_limits<double>::quiet_NaN();
}

template <class Desc>
void HeatLattice<Desc>::save(StateSink& sink, const std::string& prefix) const {
    for (int q = 0; q < Q; ++q)
        sink.put(prefix + "/f" + std::to_string(q), f_[q]);
    sink.put(prefix + "/time", std::vector<double>{time_});
    sink.put(prefix + "/steps", std::vector<std::int64_t>{steps_});
}

template <class Desc>
void HeatLattice<Desc>::restore(StateSource& source, const std::string& prefix) {
    if (!finalized_) finalize();
    for (int q = 0; q < Q; ++q)
        f_[q] = source.doubles(prefix + "/f" + std::to_string(q), static_cast<long>(f_[q].size()));
    time_ = source.doubles(prefix + "/time", 1)[0];
    steps_ = source.integers(prefix + "/steps", 1)[0];
}

template <class Desc> double HeatLattice<Desc>::min_tau() const {
    double t = 1e300;
    for (int c = 0; c < cell_count(); ++c)
        if (!void_[c]) t = std::min(t, tau(c));
    return t;
}

template <class Desc> double HeatLattice<Desc>::max_tau() const {
    double t = 0.0;
    for (int c = 0; c < cell_count(); ++c)
        if (!void_[c]) t = std::max(t, tau(c));
    return t;
}

template class HeatLattice<D2Q5>;
template class HeatLattice<D3Q7>;

} // namespace thermodem::lbm
