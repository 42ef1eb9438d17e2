// No-slip walls after Holmes, Williams & Tilke, Int. J. Numer. Anal. Meth. Geomech. 35 (2011)
// 419 (thesis eqs. 2.22-2.24). Every particle gets the state ratio χ = n̄/n, n̄ summing W over
// neighbours of its own state (fluid / not fluid), n over all; χ is 1 in the bulk and about 0.5
// on an interface, and ζ = (k h / 0.5)(χ − 0.5) estimates the distance to it. The viscous terms
// then give a wall (or frozen solid) neighbour j of fluid particle i the artificial velocity
// v_j = −ζ_j / max(ζ_i, √3 h/4) · v_i (eq. 2.24), the ratio capped at beta_max as Morris, Fox &
// Zhu, J. Comput. Phys. 136 (1997) 214 do. No wall geometry is needed, so curved walls and a
// moving solidification front work the same way.
#include <algorithm>

#include "spsim/impact/terms.hpp"

namespace spsim::impact {
namespace {

template <int Dim>
class NoSlipHolmes final : public Term<Dim> {
public:
    explicit NoSlipHolmes(const TermSettings& s)
        : k_(s.get("k")), beta_max_(s.get("beta_max")) {}
    [[nodiscard]] std::string name() const override { return "noslip_holmes2011"; }
    [[nodiscard]] bool adds_rates() const override { return false; }
    // χ of a wall particle counts its wall neighbours (eq. 2.22)
    [[nodiscard]] bool needs_boundary_pairs() const override { return true; }
    void prepare(StepContext<Dim>& ctx) override {
        ctx.has_wall_distance = true;
        ctx.wall_ratio_max = beta_max_;
    }
    void prepare_range(const StepContext<Dim>& ctx, std::size_t lo, std::size_t hi) override {
        auto& P = ctx.particles;
        const auto& L = ctx.pairs;
        const double w0 = ctx.kernel.w(0.0);
        const double h = ctx.kernel.h();
        for (std::size_t i = lo; i < hi; ++i) {
            const bool fi = is_fluid(P.kind[i]);
            double same = w0, all = w0;  // eq. 2.22, 2.23 (self included)
            for (std::size_t k = L.offset[i]; k < L.offset[i + 1]; ++k) {
                all += L.w[k];
                if (is_fluid(P.kind[L.j[k]]) == fi) same += L.w[k];
            }
            const double chi = same / all;
            P.chi[i] = chi;
            P.zeta[i] = std::max(0.0, k_ * h / 0.5 * (chi - 0.5));  // eq. 2.24
        }
    }

private:
    double k_, beta_max_;
};

}  // namespace

TermInfo noslip_holmes2011_info() {
    TermInfo info{"noslip_holmes2011",
                  "no-slip walls by the state ratio chi = n_same/n_all and artificial wall "
                  "velocities (thesis eqs. 2.22-2.24; Holmes et al. 2011)",
                  {{"k", 2.0, config::Bounds::positive(), "1",
                    "noslip_holmes2011: factor k of zeta = (k h/0.5)(chi - 0.5); the kernel "
                    "support in units of h (Holmes et al. 2011)"},
                   {"beta_max", 1.5, config::Bounds::nonnegative(), "1",
                    "noslip_holmes2011: cap on zeta_wall/zeta_fluid (Morris et al. 1997 use "
                    "1.5)"}},
                  {}, {}};
    set_factories<NoSlipHolmes>(info);
    return info;
}

}  // namespace spsim::impact
