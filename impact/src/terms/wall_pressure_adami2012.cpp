// Wall and solid pressure extrapolated from the fluid, Adami, Hu & Adams, J. Comput. Phys. 231
// (2012) 7057, eq. 27, for boundaries at rest (a_w = 0):
//   p_w = [Σ_f p_f W_wf + g·Σ_f ρ_f (x_w − x_f) W_wf] / Σ_f W_wf,
// the sums over the fluid neighbours f of the wall (or frozen solid) particle w, g the body
// acceleration (downward along the last axis, as the gravity term). ρ_w follows from the
// inverted Tait law ρ_w = ρ0 [1 + (p_w − b)/P0]^(1/γ) (thesis eq. 2.14), so the pressure force
// (thesis eq. 2.16) sees a consistent p_w/ρ_w². A boundary particle without fluid neighbours is
// at rest density. The boundary pushes back as hard as the fluid at it presses and no harder:
// unlike dynamic boundary particles (Crespo et al. 2007), which integrate their own density and
// keep the impact pressure, it leaves no cushion between a splat and the substrate.
//
// Tension (key `tension`; 1 is the better wall, 0 the default so that earlier runs are
// unchanged): the wall follows the fluid below the background pressure b as well (Adami et al.
// clamp nothing). Clamped at b (tension = 0), a wall next to liquid under tension (the
// rarefaction after the water hammer of an impact, a spreading lamella) pulls on it less than
// the liquid above does, so the lowest layer lifts off: under a 2D YSZ splat
// (4 µm, 250 m/s, 20/D) the lowest particle under its thick part sits 0.84 Δx above the surface
// with the clamp and 0.72 Δx without (lattice contact: 0.5 Δx; tests/impact/splat_wall_test.cpp).
//
// The boundary density is a function of the fluid state, not integrated: the term zeroes the
// continuity rate of boundary particles (it is applied after "continuity"), so outside the rate
// evaluation they stay at the density they had (rest density for walls, the freezing density
// for solidified particles).
#include <algorithm>
#include <cmath>

#include "spsim/impact/terms.hpp"

namespace spsim::impact {
namespace {

// lower bound of (ρ_w/ρ0)^γ: a wall under the most tension the Tait law allows keeps a positive
// density
constexpr double kMinRatio = 1e-3;

template <int Dim>
class WallPressureAdami final : public Term<Dim> {
public:
    using Vec = typename Term<Dim>::Vec;
    explicit WallPressureAdami(const TermSettings& s) : tension_(s.get("tension") != 0) {
        g_ = Vec::Zero();
        g_[Dim - 1] = -s.get("g");
    }
    [[nodiscard]] std::string name() const override { return "wall_pressure_adami2012"; }
    // a wall's pressure is the fluid neighbours' (their equation of state, an earlier term)
    [[nodiscard]] bool prepare_reads_others() const override { return true; }
    void prepare_range(const StepContext<Dim>& ctx, std::size_t lo, std::size_t hi) override {
        auto& P = ctx.particles;
        const auto& L = ctx.pairs;
        for (std::size_t i = lo; i < hi; ++i) {
            if (is_fluid(P.kind[i])) continue;
            const SphMaterial& m = ctx.materials[P.material[i]];
            double sw = 0, sp = 0;
            for (std::size_t k = L.offset[i]; k < L.offset[i + 1]; ++k) {
                const auto j = L.j[k];
                if (!is_fluid(P.kind[j])) continue;
                sw += L.w[k];
                sp += L.w[k] * (P.p[j] + P.rho[j] * g_.dot(L.dx[k]));  // dx = x_w − x_f
            }
            const double b = m.background_pressure;
            const double pe = sw > 0 ? sp / sw : b;
            const double pw = tension_ ? pe : std::max(pe, b);
            P.p[i] = pw;
            const double ratio = std::max(1.0 + (pw - b) / m.reference_pressure(), kMinRatio);
            P.rho[i] = m.rest_density * std::pow(ratio, 1.0 / m.gamma);
        }
    }
    void accumulate(const StepContext<Dim>& ctx, std::size_t i, Vec& dv,
                    double& drho) const override {
        if (!is_fluid(ctx.particles.kind[i])) drho = 0;
    }

private:
    Vec g_;
    bool tension_;
};

}  // namespace

TermInfo wall_pressure_adami2012_info() {
    TermInfo info{"wall_pressure_adami2012",
                  "wall and solid pressure extrapolated from the fluid neighbours (Adami, Hu & "
                  "Adams 2012 eq. 27), holding tension unless clamped at the background "
                  "pressure; replaces the dynamic boundary density",
                  {{"g", 0.0, config::Bounds::any(), "m/s^2",
                    "wall_pressure_adami2012: body acceleration of the hydrostatic correction, "
                    "downward along the last axis (the gravity term's g when gravity is on, "
                    "else 0)"},
                   {"tension", 0.0, config::Bounds::range(0, 1), "1",
                    "wall_pressure_adami2012: 1: the wall follows the fluid below the background "
                    "pressure too (it holds a fluid under tension; recommended, see the term's "
                    "file); 0: clamped at the background pressure"}},
                  {}, {}};
    set_factories<WallPressureAdami>(info);
    return info;
}

}  // namespace spsim::impact
