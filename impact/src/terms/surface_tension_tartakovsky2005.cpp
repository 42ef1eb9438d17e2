// Pairwise ("microscopic") surface tension, Tartakovsky & Meakin, Phys. Rev. E 72 (2005) 026301
// (thesis eq. 2.17): F_ij = S_ij cos(1.5π r/R) x_ij/r for r ≤ R, 0 beyond; repulsive below R/3,
// cohesive between R/3 and R. S_ij [N] per pair of phases sets cohesion (fluid-fluid) and the
// wetting of walls and frozen solid (fluid-wall, fluid-solid), hence the contact angle. Each
// pair force is applied to both particles with opposite signs (gather form), so momentum is
// conserved pair by pair.
//
// Instead of S_ff the scene may give the surface tension σ [N/m]; S_ff then follows from the
// mean-field (Kirkwood & Buff, J. Chem. Phys. 17 (1949) 338, pair distribution g = 1) surface
// tension of particles of number density n = Δx^−d interacting by F(r) = S cos(1.5π r/R):
//   3D: σ = −(π n²/8) ∫_0^R r⁴ F(r) dr,   2D: σ = −(n²/3) ∫_0^R r³ F(r) dr
// (the work per area to cleave a uniform half-space, halved). Discreteness and the pressure
// response shift the real value, so this is a starting point for the calibration against the
// Young-Laplace jump (thesis eq. 3.1), not a replacement for it.
//
// Optional ramp (key ramp_time > 0): every S_ij is scaled by the smooth step
// (1 − cos(π t/t_ramp))/2 until t_ramp, 1 after, so that the cohesion loads a drop at rest
// quasi-statically instead of launching a compression wave (the static-drop validation's option
// kRampCapillaryTimes, impact/src/cases_capillary.cpp, off at present: it did not change the
// frozen state). With ramp_time = 0 (the default) the factor is 1 and the term is as before.
#include <algorithm>
#include <cmath>

#include "spsim/core/constants.hpp"
#include "spsim/impact/terms.hpp"

namespace spsim::impact {
namespace {

template <int Dim>
class SurfaceTensionTM final : public Term<Dim> {
public:
    using Vec = typename Term<Dim>::Vec;
    explicit SurfaceTensionTM(const TermSettings& s)
        : s_ff_(s.get("s_fluid_fluid")), s_fw_(s.get("s_fluid_wall")),
          s_fs_(s.get("s_fluid_solid")), range_(s.get("range_ratio")), sigma_(s.get("sigma")),
          wall_ratio_(s.get("wall_ratio")), ramp_(s.get("ramp_time")) {
        if (wall_ratio_ > 0) s_fw_ = wall_ratio_ * s_ff_;
        set_scale(1.0);
    }
    void prepare(StepContext<Dim>& ctx) override {
        if (sigma_ > 0) mean_field(ctx);
        if (ramp_ > 0) {
            const double u = std::clamp(ctx.time / ramp_, 0.0, 1.0);
            set_scale(0.5 * (1 - std::cos(constants::pi * u)));
        } else if (sigma_ > 0) {
            set_scale(1.0);
        }
    }
    [[nodiscard]] std::string name() const override { return "surface_tension_tartakovsky2005"; }
    void accumulate(const StepContext<Dim>& ctx, std::size_t i, Vec& dv,
                    double& drho) const override {
        const auto& P = ctx.particles;
        if (!is_fluid(P.kind[i])) return;
        const auto& L = ctx.pairs;
        const double R = std::min(range_ * ctx.kernel.h(), ctx.kernel.support());
        const double k15 = 1.5 * constants::pi / R;
        Vec s = Vec::Zero();
        for (std::size_t k = L.offset[i]; k < L.offset[i + 1]; ++k) {
            const double r = L.r[k];
            if (r > R || r == 0) continue;
            const auto kj = static_cast<ParticleKind>(P.kind[L.j[k]]);
            const double sij = kj == ParticleKind::fluid  ? ff_
                               : kj == ParticleKind::wall ? fw_
                                                          : fs_;
            s += (sij * std::cos(k15 * r) / r) * L.dx[k];
        }
        dv += s / P.mass[i];
    }
    [[nodiscard]] Vec pair_force(const StepContext<Dim>& ctx, std::size_t i,
                                 std::size_t k) const override {
        const auto& P = ctx.particles;
        const auto& L = ctx.pairs;
        const double R = std::min(range_ * ctx.kernel.h(), ctx.kernel.support());
        const double r = L.r[k];
        if (!is_fluid(P.kind[i]) || r > R || r == 0) return Vec::Zero();
        const auto kj = static_cast<ParticleKind>(P.kind[L.j[k]]);
        const double sij = kj == ParticleKind::fluid  ? ff_
                           : kj == ParticleKind::wall ? fw_
                                                      : fs_;
        return (sij * std::cos(1.5 * constants::pi / R * r) / r) * L.dx[k];
    }

private:
    // the coefficients in use: S_ij times the ramp's factor
    void set_scale(double f) {
        ff_ = f * s_ff_;
        fw_ = f * s_fw_;
        fs_ = f * s_fs_;
    }
    // S_ff from σ by the mean-field estimate (see the head of the file)
    void mean_field(const StepContext<Dim>& ctx) {
        const double R = std::min(range_ * ctx.kernel.h(), ctx.kernel.support());
        const double n = 1.0 / std::pow(ctx.spacing, Dim);
        // ∫_0^1 s^p cos(1.5π s) ds by the midpoint rule (smooth integrand, 2000 points)
        const int p = Dim == 3 ? 4 : 3;
        double moment = 0;
        const int m = 2000;
        for (int k = 0; k < m; ++k) {
            const double u = (k + 0.5) / m;
            moment += std::pow(u, p) * std::cos(1.5 * constants::pi * u) / m;
        }
        moment *= std::pow(R, p + 1);  // ∫_0^R r^p cos(1.5π r/R) dr
        const double per_s = Dim == 3 ? -constants::pi * n * n / 8.0 * moment
                                      : -n * n / 3.0 * moment;
        s_ff_ = sigma_ / per_s;
        if (wall_ratio_ > 0) s_fw_ = wall_ratio_ * s_ff_;
    }
    double s_ff_, s_fw_, s_fs_, range_, sigma_, wall_ratio_, ramp_;
    double ff_ = 0, fw_ = 0, fs_ = 0;
};

}  // namespace

TermInfo surface_tension_tartakovsky2005_info() {
    TermInfo info{"surface_tension_tartakovsky2005",
                  "pairwise surface tension S_ij cos(1.5 pi r/R) x_ij/r (thesis eq. 2.17; "
                  "Tartakovsky & Meakin 2005)",
                  {{"s_fluid_fluid", 0.0, config::Bounds::any(), "N",
                    "surface_tension_tartakovsky2005: S_ij between fluid particles, per unit depth "
                    "(N/m) in 2D (calibrate against the Young-Laplace jump, thesis eq. 3.1)"},
                   {"s_fluid_wall", 0.0, config::Bounds::any(), "N",
                    "surface_tension_tartakovsky2005: S_ij fluid-wall (sets the contact angle)"},
                   {"s_fluid_solid", 0.0, config::Bounds::any(), "N",
                    "surface_tension_tartakovsky2005: S_ij fluid-frozen solid"},
                   {"sigma", 0.0, config::Bounds::nonnegative(), "N/m",
                    "surface_tension_tartakovsky2005: if > 0, s_fluid_fluid follows from this "
                    "surface tension by the mean-field (Kirkwood-Buff) estimate; 0: use "
                    "s_fluid_fluid as given"},
                   {"wall_ratio", 0.0, config::Bounds::nonnegative(), "1",
                    "surface_tension_tartakovsky2005: if > 0, s_fluid_wall = wall_ratio x "
                    "s_fluid_fluid (the contact angle depends on the ratio, Tartakovsky & Meakin "
                    "2005; data/impact/contact_angle_*_2d.toml hold the values tried); 0: "
                    "s_fluid_wall as given"},
                   {"range_ratio", 2.0, config::Bounds::positive(), "1",
                    "surface_tension_tartakovsky2005: interaction range R/h (at most the kernel "
                    "support)"},
                   {"ramp_time", 0.0, config::Bounds::nonnegative(), "s",
                    "surface_tension_tartakovsky2005: if > 0, every S_ij grows from 0 to its "
                    "value by the smooth step (1 - cos(pi t/ramp_time))/2 until ramp_time (a "
                    "quasi-static load of a drop at rest, used by the static-drop validation); "
                    "0: full from the start"}},
                  {}, {}};
    set_factories<SurfaceTensionTM>(info);
    return info;
}

}  // namespace spsim::impact
