// Tait equation of state, thesis eq. 2.14 (Monaghan, J. Comput. Phys. 110 (1994) 399, eq. 3.4;
// Batchelor 1967): p = P0 [(ρ/ρ0)^γ − 1] + b with P0 = ρ0 c²/γ. This is eq. 2.14 written with its
// background constant shifted by P0 so that b = 0 means zero pressure at rest density. Wall and
// solid particles (dynamic boundary particles, Crespo et al., CMC 5 (2007) 173) take the same
// law but never pull on the fluid: their pressure is clipped at b.
#include <cmath>

#include "spsim/impact/terms.hpp"

namespace spsim::impact {
namespace {

template <int Dim>
class TaitEos final : public Term<Dim> {
public:
    explicit TaitEos(const TermSettings&) {}
    [[nodiscard]] std::string name() const override { return "tait_eos"; }
    [[nodiscard]] bool adds_rates() const override { return false; }
    void prepare_range(const StepContext<Dim>& ctx, std::size_t lo, std::size_t hi) override {
        auto& P = ctx.particles;
        for (std::size_t i = lo; i < hi; ++i) {
            const SphMaterial& m = ctx.materials[P.material[i]];
            const double ratio = P.rho[i] / m.rest_density;
            // γ = 7 in the usual case: integer power by multiplication (std::pow is slow)
            double rg;
            if (m.gamma == 7.0) {
                const double r2 = ratio * ratio;
                rg = r2 * r2 * r2 * ratio;
            } else {
                rg = std::pow(ratio, m.gamma);
            }
            double p = m.reference_pressure() * (rg - 1.0) + m.background_pressure;
            if (!is_fluid(P.kind[i]) && p < m.background_pressure) p = m.background_pressure;
            P.p[i] = p;
        }
    }
};

}  // namespace

TermInfo tait_eos_info() {
    TermInfo info{"tait_eos",
                  "Tait equation of state p = P0[(rho/rho0)^gamma - 1] + b (thesis eq. 2.14; "
                  "Monaghan 1994); material data from [impact.fluid]",
                  {}, {}, {}};
    set_factories<TaitEos>(info);
    return info;
}

}  // namespace spsim::impact
