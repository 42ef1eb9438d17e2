// Laminar viscosity with a per-particle mushy-zone viscosity μ_i(α_i) (thesis §2.7.3):
// the viscous term of viscosity_morris1997 (thesis eq. 2.16; Morris, Fox & Zhu, J. Comput. Phys.
// 136 (1997) 214) with the material's μ replaced by
//   viscosity_mushy_linear:  μ = α μ_l + (1 − α) μ_s,  μ_s = mu_solid_ratio · μ_l   (eq. 2.77)
//   viscosity_mushy_kozeny:  μ = μ_l (1 + C β³/((1 − β)³ + ε)), β = 1 − α          (eq. 2.78)
// α is the "liquid_fraction" scalar of the thermal model (splat::ThermalModel, a StepHook). Use
// it instead of viscosity_morris1997 (not with it); without it nothing of this is constructed,
// so a run without a mushy zone pays nothing for it. A fully solid particle is frozen by the
// thermal model (kind solid) and is a no-slip wall here, as in viscosity_morris1997.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "spsim/core/errors.hpp"
#include "spsim/impact/heat/mushy.hpp"
#include "spsim/impact/terms.hpp"

namespace spsim::impact {
namespace {

template <int Dim>
class ViscosityMushy final : public Term<Dim> {
public:
    using Vec = typename Term<Dim>::Vec;
    explicit ViscosityMushy(const TermSettings& s)
        : name_(s.name), kozeny_(s.name == "viscosity_mushy_kozeny"),
          eta2_(s.get("eta2_ratio")),
          a_(kozeny_ ? s.get("c") : s.get("mu_solid_ratio")),
          eps_(kozeny_ ? s.get("epsilon") : 0.0) {}
    [[nodiscard]] std::string name() const override { return name_; }
    //! μ/μ_l at liquid fraction α.
    [[nodiscard]] double ratio(double alpha) const {
        return kozeny_ ? heat::mushy_viscosity_kozeny(alpha, 1.0, a_, eps_)
                       : heat::mushy_viscosity_linear(alpha, 1.0, a_);
    }
    void prepare(StepContext<Dim>& ctx) override {
        const auto& P = ctx.particles;
        const std::vector<double>* alpha = nullptr;
        try {
            alpha = &P.scalar("liquid_fraction");
        } catch (const std::out_of_range&) {
            throw ConfigError("", 0, "impact.terms", name_,
                              "needs the liquid fraction of a thermal model (heat coupled into "
                              "the SPH step)");
        }
        alpha_ = alpha;
        mu_.resize(P.size());
    }
    void prepare_range(const StepContext<Dim>& ctx, std::size_t lo, std::size_t hi) override {
        const auto& P = ctx.particles;
        for (std::size_t i = lo; i < hi; ++i)
            mu_[i] = ctx.materials[P.material[i]].viscosity * ratio((*alpha_)[i]);
    }
    void accumulate(const StepContext<Dim>& ctx, std::size_t i, Vec& dv,
                    double& drho) const override {
        const auto& P = ctx.particles;
        if (!is_fluid(P.kind[i])) return;
        const auto& L = ctx.pairs;
        Vec s = Vec::Zero();
        for (std::size_t k = L.offset[i]; k < L.offset[i + 1]; ++k) s += pair(ctx, i, k);
        dv += s;
    }
    [[nodiscard]] Vec pair_force(const StepContext<Dim>& ctx, std::size_t i,
                                 std::size_t k) const override {
        if (!is_fluid(ctx.particles.kind[i])) return Vec::Zero();
        return ctx.particles.mass[i] * pair(ctx, i, k);
    }
    [[nodiscard]] double kinematic_viscosity(const StepContext<Dim>& ctx) const override {
        // the largest μ_i/ρ0 of a fluid particle (before the first prepare: of α = 0)
        const auto& P = ctx.particles;
        double nu = 0;
        for (std::size_t i = 0; i < P.size(); ++i) {
            if (!is_fluid(P.kind[i])) continue;
            const auto& m = ctx.materials[P.material[i]];
            const double mu = i < mu_.size() ? mu_[i] : m.viscosity * ratio(0.0);
            nu = std::max(nu, mu / m.rest_density);
        }
        return nu;
    }

private:
    //! dv_i/dt of pair k (eq. 2.16 with μ_i, μ_j of the particles).
    [[nodiscard]] Vec pair(const StepContext<Dim>& ctx, std::size_t i, std::size_t k) const {
        const auto& P = ctx.particles;
        const auto& L = ctx.pairs;
        const auto j = L.j[k];
        const double h = ctx.kernel.h();
        const double mui = mu_[i];
        Vec vij;
        double muj;
        if (is_fluid(P.kind[j])) {
            vij = P.v[i] - P.v[j];
            muj = mu_[j];
        } else {
            const double zi = std::max(P.zeta[i], std::sqrt(3.0) * h / 4.0);  // eq. 2.24
            const double beta =
                ctx.has_wall_distance ? std::min(P.zeta[j] / zi, ctx.wall_ratio_max) : 0.0;
            vij = (1.0 + beta) * P.v[i];  // v_j = −β v_i (eq. 2.24)
            muj = mui;
        }
        const double rs = P.rho[i] + P.rho[j];
        const double r2 = L.r[k] * L.r[k];
        return (4.0 * P.mass[j] * (mui + muj) / (rs * rs) * r2 * L.f[k] /
                (r2 + eta2_ * h * h)) *
               vij;
    }

    std::string name_;
    bool kozeny_;
    double eta2_, a_, eps_;
    std::vector<double> mu_;
    const std::vector<double>* alpha_ = nullptr;  // the liquid fractions (set by prepare)
};

config::Bounds positive() { return config::Bounds::positive(); }

}  // namespace

TermInfo viscosity_mushy_linear_info() {
    TermInfo info{"viscosity_mushy_linear",
                  "laminar viscosity (thesis eq. 2.16) with the mushy-zone viscosity "
                  "mu = alpha mu_l + (1 - alpha) mu_s of the liquid fraction (eq. 2.77); "
                  "needs the thermal model",
                  {{"eta2_ratio", 0.01, positive(), "1",
                    "viscosity_mushy_linear: eta^2/h^2 regularising 1/r^2 (Morris et al. 1997)"},
                   {"mu_solid_ratio", 100.0, config::Bounds::at_least(1.0), "1",
                    "viscosity_mushy_linear: mu_s/mu_l of eq. 2.77 (\"very large\"; it sets "
                    "the viscous step limit)"}},
                  {}, {}};
    set_factories<ViscosityMushy>(info);
    return info;
}

TermInfo viscosity_mushy_kozeny_info() {
    TermInfo info{"viscosity_mushy_kozeny",
                  "laminar viscosity (thesis eq. 2.16) with the mushy-zone viscosity "
                  "mu = mu_l (1 + C beta^3/((1 - beta)^3 + eps)) of the solid fraction (eq. "
                  "2.78); needs the thermal model",
                  {{"eta2_ratio", 0.01, positive(), "1",
                    "viscosity_mushy_kozeny: eta^2/h^2 regularising 1/r^2 (Morris et al. 1997)"},
                   {"c", 1.0, config::Bounds::nonnegative(), "1",
                    "viscosity_mushy_kozeny: C of eq. 2.78 (problem dependent)"},
                   {"epsilon", 0.01, positive(), "1",
                    "viscosity_mushy_kozeny: eps of eq. 2.78 (avoids the division by zero; "
                    "mu <= mu_l (1 + C/eps))"}},
                  {}, {}};
    set_factories<ViscosityMushy>(info);
    return info;
}

}  // namespace spsim::impact
