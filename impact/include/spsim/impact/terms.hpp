#pragma once
//! Physics terms of the SPH solver: small named classes chosen by the scene.
//!
//! A term may prepare per-particle state once per step (the equation of state sets pressures,
//! the Holmes no-slip term sets the distance estimates) and may add to the rates of particle i
//! by gathering over i's neighbours. Terms not named by the scene are never constructed, so a
//! term that is off costs nothing. The registry (term_registry.cpp) maps scene names to terms;
//! an unknown name is a ConfigError that lists the known ones.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "spsim/core/config.hpp"
#include "spsim/impact/kernels.hpp"
#include "spsim/impact/neighbours.hpp"
#include "spsim/impact/particles.hpp"

namespace spsim::impact {

//! Flow properties of one material as the SPH solver uses them.
struct SphMaterial {
    std::string name;
    double rest_density = 1000.0;     //!< ρ0 [kg/m^3]
    double sound_speed = 10.0;        //!< numerical speed of sound c [m/s]
    double gamma = 7.0;               //!< Tait exponent [1]
    double viscosity = 1e-3;          //!< dynamic viscosity μ [Pa s]
    double background_pressure = 0.0; //!< b of eq. 2.14 [Pa]
    //! P0 = ρ0 c²/γ [Pa] (Monaghan 1994: c from the largest expected speed)
    [[nodiscard]] double reference_pressure() const {
        return rest_density * sound_speed * sound_speed / gamma;
    }
};

//! What a term sees during a step.
template <int Dim>
struct StepContext {
    ParticleStore<Dim>& particles;
    const PairList<Dim>& pairs;
    const Kernel<Dim>& kernel;
    const std::vector<SphMaterial>& materials;
    double spacing = 0;       //!< initial particle spacing Δx [m]
    double time = 0;          //!< [s]
    std::int64_t step = 0;
    bool has_wall_distance = false;  //!< particles.zeta holds Holmes distance estimates
    double wall_ratio_max = 1.5;     //!< cap on ζ_solid/ζ_fluid (Morris et al. 1997)
};

template <int Dim>
class Term {
public:
    using Vec = Eigen::Matrix<double, Dim, 1>;
    virtual ~Term() = default;
    [[nodiscard]] virtual std::string name() const = 0;
    //! Once per step, before the rates are gathered (may write per-particle state): on one
    //! thread, before any term's prepare_range.
    virtual void prepare(StepContext<Dim>& ctx) {}
    //! The per-particle part of the step's preparation, for particles lo .. hi-1: called by
    //! every thread of the solver's rates region for its own range, in term order, after every
    //! prepare(). It may write the state of particles in its range only, and may read that of
    //! others only if prepare_reads_others() (the threads then finish the earlier terms' ranges
    //! first). The rates are gathered after every term's ranges are done.
    virtual void prepare_range(const StepContext<Dim>& ctx, std::size_t lo, std::size_t hi) {}
    //! Whether prepare_range reads what earlier terms' prepare_range wrote for other particles.
    [[nodiscard]] virtual bool prepare_reads_others() const { return false; }
    //! Whether the term reads pairs of two boundary (wall / solid) particles, for boundary
    //! particles that have fluid neighbours; when no term does, the neighbour search leaves those
    //! pairs out, and when one does, a boundary particle with no fluid candidate gets an empty row
    //! (CellList::candidates, `near_fluid_for`). A term must not need more than that: the result
    //! of its sums for such a particle must be what an empty row gives.
    [[nodiscard]] virtual bool needs_boundary_pairs() const { return false; }
    //! Whether accumulate() does anything (prepare-only terms skip the rate loop).
    [[nodiscard]] virtual bool adds_rates() const { return true; }
    //! Adds this term's contribution to dv/dt and dρ/dt of particle i.
    virtual void accumulate(const StepContext<Dim>& ctx, std::size_t i, Vec& dv,
                            double& drho) const {}
    //! The force on particle i from entry k of its neighbour list [N] (per metre depth in 2D):
    //! this term's share of m_i dv_i/dt carried by that pair, so that the sum over k is m_i
    //! times what accumulate() adds. The virial pressure (thesis eq. 3.1) sums it over the pairs
    //! crossing a surface. Terms that are not pair forces (body forces, the density rate)
    //! return zero.
    [[nodiscard]] virtual Vec pair_force(const StepContext<Dim>& ctx, std::size_t i,
                                         std::size_t k) const {
        return Vec::Zero();
    }
    //! Largest kinematic viscosity this term diffuses momentum with [m^2/s] (thesis eq. 2.32).
    [[nodiscard]] virtual double kinematic_viscosity(const StepContext<Dim>& ctx) const {
        return 0.0;
    }
};

//! One numeric parameter of a term, read from [impact.term.<name>].
struct TermKey {
    std::string key;
    double def = 0;
    config::Bounds bounds;
    std::string unit;
    std::string doc;
};

//! The parameters of one chosen term, as read from the scene.
struct TermSettings {
    std::string name;
    std::map<std::string, double> values;
    //! Scale of the flow, set by the scene builder: expected largest speed [m/s].
    double reference_speed = 1.0;
    [[nodiscard]] double get(const std::string& key) const { return values.at(key); }
};

struct TermInfo {
    std::string name;
    std::string description;  //!< one line, with the equation and paper
    std::vector<TermKey> keys;
    std::function<std::unique_ptr<Term<2>>(const TermSettings&)> make2;
    std::function<std::unique_ptr<Term<3>>(const TermSettings&)> make3;
};

//! Every term the solver knows, in the order they are applied.
const std::vector<TermInfo>& term_registry();
//! The term called `name`, or nullptr.
const TermInfo* find_term(const std::string& name);
//! Comma-separated list of the known term names.
std::string known_term_names();
//! Reads the parameters of `info` from its table (missing keys take their defaults).
TermSettings read_term_settings(const TermInfo& info, const config::Table& table);
//! Builds the term for dimension Dim.
template <int Dim>
std::unique_ptr<Term<Dim>> make_term(const TermSettings& s);

// One info function per term (one file each under impact/src/terms/).
TermInfo tait_eos_info();
TermInfo noslip_holmes2011_info();
TermInfo continuity_info();
TermInfo pressure_info();
TermInfo viscosity_morris1997_info();
TermInfo artificial_viscosity_monaghan1992_info();
TermInfo tensile_monaghan2000_info();
TermInfo surface_tension_tartakovsky2005_info();
TermInfo wall_repulsion_lj_info();
TermInfo gravity_info();

//! Helper for the term files: a factory pair for a class template T<Dim>.
template <template <int> class T>
void set_factories(TermInfo& info) {
    info.make2 = [](const TermSettings& s) -> std::unique_ptr<Term<2>> {
        return std::make_unique<T<2>>(s);
    };
    info.make3 = [](const TermSettings& s) -> std::unique_ptr<Term<3>> {
        return std::make_unique<T<3>>(s);
    };
}

}  // namespace spsim::impact
