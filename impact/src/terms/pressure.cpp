// Pressure gradient of the momentum equation, thesis eq. 2.16 (symmetric form 2.10; Monaghan
// 1992 eq. 3.3): dv_i/dt = −Σ_j m_j (p_i/ρ_i² + p_j/ρ_j²) ∇_i W_ij. Symmetric in i and j, so
// the pair forces cancel exactly (momentum is conserved pair by pair).
#include "spsim/impact/terms.hpp"

namespace spsim::impact {
namespace {

template <int Dim>
class Pressure final : public Term<Dim> {
public:
    using Vec = typename Term<Dim>::Vec;
    explicit Pressure(const TermSettings&) {}
    [[nodiscard]] std::string name() const override { return "pressure"; }
    //! p/ρ² of every particle, once per step (the pressures are final: the equation of state
    //! and the wall pressure terms prepare before this one)
    void prepare(StepContext<Dim>& ctx) override { q_.resize(ctx.particles.size()); }
    void prepare_range(const StepContext<Dim>& ctx, std::size_t lo, std::size_t hi) override {
        const auto& P = ctx.particles;
        for (std::size_t i = lo; i < hi; ++i) q_[i] = P.p[i] / (P.rho[i] * P.rho[i]);
    }
    void accumulate(const StepContext<Dim>& ctx, std::size_t i, Vec& dv,
                    double& drho) const override {
        const auto& P = ctx.particles;
        if (!is_fluid(P.kind[i])) return;
        const auto& L = ctx.pairs;
        const double* q = q_.data();
        const double pi = q[i];
        Vec s = Vec::Zero();
        for (std::size_t k = L.offset[i]; k < L.offset[i + 1]; ++k) {
            const auto j = L.j[k];
            s -= (P.mass[j] * (pi + q[j]) * L.f[k]) * L.dx[k];
        }
        dv += s;
    }
    [[nodiscard]] Vec pair_force(const StepContext<Dim>& ctx, std::size_t i,
                                 std::size_t k) const override {
        const auto& P = ctx.particles;
        if (!is_fluid(P.kind[i])) return Vec::Zero();
        const auto& L = ctx.pairs;
        const auto j = L.j[k];
        const double q = P.p[i] / (P.rho[i] * P.rho[i]) + P.p[j] / (P.rho[j] * P.rho[j]);
        return (-P.mass[i] * P.mass[j] * q * L.f[k]) * L.dx[k];
    }

private:
    std::vector<double> q_;  // p_i/ρ_i² of the last prepare
};

}  // namespace

TermInfo pressure_info() {
    TermInfo info{"pressure",
                  "pressure force -sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) grad W_ij (thesis eq. "
                  "2.16)",
                  {}, {}, {}};
    set_factories<Pressure>(info);
    return info;
}

}  // namespace spsim::impact
