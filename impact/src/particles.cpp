#include "spsim/impact/particles.hpp"

#include <stdexcept>
#include <tuple>

#include "spsim/core/errors.hpp"

namespace spsim::impact {

template <int Dim>
std::size_t ParticleStore<Dim>::add(ParticleKind k, std::uint16_t mat, const Vec& pos,
                                    const Vec& vel, double m, double rho0) {
    const std::size_t n = size();
    x.push_back(pos);
    v.push_back(vel);
    a.push_back(Vec::Zero());
    rho.push_back(rho0);
    drho.push_back(0.0);
    p.push_back(0.0);
    mass.push_back(m);
    kind.push_back(static_cast<std::uint8_t>(k));
    material.push_back(mat);
    id.push_back(static_cast<std::int64_t>(n));
    chi.push_back(1.0);
    zeta.push_back(0.0);
    for (auto& e : extra) e.values.push_back(0.0);
    return n;
}

template <int Dim>
std::size_t ParticleStore<Dim>::add_scalar(const std::string& name, const std::string& unit,
                                           double initial) {
    for (std::size_t k = 0; k < extra.size(); ++k)
        if (extra[k].name == name) return k;
    for (const Field& f : fields())
        if (f.name == name) throw std::invalid_argument("particle field exists: " + name);
    extra.push_back({name, unit, std::vector<double>(size(), initial)});
    return extra.size() - 1;
}

template <int Dim>
std::vector<double>& ParticleStore<Dim>::scalar(const std::string& name) {
    for (auto& e : extra)
        if (e.name == name) return e.values;
    throw std::out_of_range("no particle field " + name);
}

template <int Dim>
const std::vector<double>& ParticleStore<Dim>::scalar(const std::string& name) const {
    for (const auto& e : extra)
        if (e.name == name) return e.values;
    throw std::out_of_range("no particle field " + name);
}

namespace {

//! arrays[k] = arrays[order[k]] for every array, and for every vector `more` points to, in one
//! parallel pass over k (one barrier), the gathered copies then swapped in.
template <class... T>
void gather_all(const std::vector<std::uint32_t>& order, const std::vector<std::vector<double>*>& more,
                std::vector<T>&... arrays) {
    const std::size_t n = order.size();
    std::tuple<std::vector<T>...> out{std::vector<T>(n)...};
    std::vector<std::vector<double>> more_out(more.size(), std::vector<double>(n));
    const auto count = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t q = 0; q < count; ++q) {
        const auto k = static_cast<std::size_t>(q);
        const std::size_t o = order[k];
        std::apply([&](auto&... dst) { ((dst[k] = arrays[o]), ...); }, out);
        for (std::size_t e = 0; e < more.size(); ++e) more_out[e][k] = (*more[e])[o];
    }
    std::apply([&](auto&... dst) { (arrays.swap(dst), ...); }, out);
    for (std::size_t e = 0; e < more.size(); ++e) more[e]->swap(more_out[e]);
}

}  // namespace

template <int Dim>
void ParticleStore<Dim>::permute(const std::vector<std::uint32_t>& order) {
    std::vector<std::vector<double>*> more;
    for (auto& e : extra) more.push_back(&e.values);
    gather_all(order, more, x, v, a, rho, drho, p, mass, kind, material, id, chi, zeta);
}

template <int Dim>
const std::vector<typename ParticleStore<Dim>::Field>& ParticleStore<Dim>::fields() {
    using S = ParticleStore<Dim>;
    auto vec_field = [](std::string name, std::string unit, std::vector<Vec> S::*member,
                        bool checkpoint) {
        Field f;
        f.name = std::move(name);
        f.components = Dim;
        f.unit = std::move(unit);
        f.checkpoint = checkpoint;
        f.get = [member](const S& s, std::size_t i, double* out) {
            for (int d = 0; d < Dim; ++d) out[d] = (s.*member)[i][d];
        };
        f.set = [member](S& s, std::size_t i, const double* in) {
            for (int d = 0; d < Dim; ++d) (s.*member)[i][d] = in[d];
        };
        return f;
    };
    auto scalar_field = [](std::string name, std::string unit, std::vector<double> S::*member,
                           bool checkpoint) {
        Field f;
        f.name = std::move(name);
        f.unit = std::move(unit);
        f.checkpoint = checkpoint;
        f.get = [member](const S& s, std::size_t i, double* out) { out[0] = (s.*member)[i]; };
        f.set = [member](S& s, std::size_t i, const double* in) { (s.*member)[i] = in[0]; };
        return f;
    };
    auto int_field = [](std::string name, auto member) {
        Field f;
        f.name = std::move(name);
        f.unit = "1";
        f.integer = true;
        f.get = [member](const S& s, std::size_t i, double* out) {
            out[0] = static_cast<double>((s.*member)[i]);
        };
        f.set = [member](S& s, std::size_t i, const double* in) {
            using T = typename std::remove_reference_t<decltype(s.*member)>::value_type;
            (s.*member)[i] = static_cast<T>(in[0]);
        };
        return f;
    };
    static const std::vector<Field> table = [&] {
        std::vector<Field> t;
        t.push_back(vec_field("position", "m", &S::x, true));
        t.push_back(vec_field("velocity", "m/s", &S::v, true));
        t.push_back(vec_field("acceleration", "m/s^2", &S::a, true));
        t.push_back(scalar_field("density", "kg/m^3", &S::rho, true));
        t.push_back(scalar_field("density_rate", "kg/(m^3 s)", &S::drho, true));
        t.push_back(scalar_field("pressure", "Pa", &S::p, true));
        t.push_back(scalar_field("mass", "kg", &S::mass, true));
        t.push_back(int_field("kind", &S::kind));
        t.push_back(int_field("material", &S::material));
        t.push_back(int_field("id", &S::id));
        t.push_back(scalar_field("chi", "1", &S::chi, true));
        t.push_back(scalar_field("zeta", "m", &S::zeta, true));
        return t;
    }();
    return table;
}

template <int Dim>
vtk::PointCloud ParticleStore<Dim>::to_point_cloud() const {
    vtk::PointCloud cloud;
    const std::size_t n = size();
    cloud.xyz.assign(3 * n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
        for (int d = 0; d < Dim; ++d) cloud.xyz[3 * i + d] = x[i][d];
    for (const Field& f : fields()) {
        if (f.name == "position") continue;
        // VTK shows vectors with 3 components; pad 2D vectors with z = 0
        const int comps = f.components == Dim && Dim == 2 ? 3 : f.components;
        vtk::Field out{f.name, comps, std::vector<double>(comps * n, 0.0)};
        for (std::size_t i = 0; i < n; ++i) f.get(*this, i, &out.values[comps * i]);
        cloud.fields.push_back(std::move(out));
    }
    for (const auto& e : extra) cloud.fields.push_back({e.name, 1, e.values});
    return cloud;
}

template <int Dim>
void ParticleStore<Dim>::write_h5(const h5::Group& g) const {
    const std::size_t n = size();
    for (const Field& f : fields()) {
        if (!f.checkpoint) continue;
        std::vector<double> buf(n * f.components);
        for (std::size_t i = 0; i < n; ++i) f.get(*this, i, &buf[f.components * i]);
        std::vector<std::size_t> dims{n};
        if (f.components > 1) dims.push_back(static_cast<std::size_t>(f.components));
        if (f.integer) {
            std::vector<std::int64_t> ib(buf.begin(), buf.end());
            g.write(f.name, ib, dims, f.unit);
        } else {
            g.write(f.name, buf, dims, f.unit);
        }
    }
    if (!extra.empty()) {
        const h5::Group eg = g.create_group("extra");
        for (const auto& e : extra) eg.write(e.name, e.values, {n}, e.unit);
    }
}

template <int Dim>
void ParticleStore<Dim>::read_h5(const h5::Group& g) {
    std::vector<std::size_t> dims;
    (void)g.read_doubles("mass", &dims);
    const std::size_t n = dims.at(0);
    *this = ParticleStore<Dim>{};
    for (std::size_t i = 0; i < n; ++i)
        add(ParticleKind::fluid, 0, Vec::Zero(), Vec::Zero(), 0.0, 0.0);
    for (const Field& f : fields()) {
        if (!f.checkpoint) continue;
        std::vector<double> buf;
        if (f.integer) {
            auto ib = g.read_ints(f.name);
            buf.assign(ib.begin(), ib.end());
        } else {
            buf = g.read_doubles(f.name);
        }
        if (buf.size() != n * f.components)
            throw IoError(f.name, std::to_string(n * f.components) + " values",
                          std::to_string(buf.size()));
        for (std::size_t i = 0; i < n; ++i) f.set(*this, i, &buf[f.components * i]);
    }
    if (g.has("extra")) {
        const h5::Group eg = g.group("extra");
        for (const auto& name : eg.members()) {
            auto values = eg.read_doubles(name);
            if (values.size() != n)
                throw IoError(name, std::to_string(n) + " values", std::to_string(values.size()));
            extra.push_back({name, eg.unit_of(name), std::move(values)});
        }
    }
}

template class ParticleStore<2>;
template class ParticleStore<3>;

}  // namespace spsim::impact
