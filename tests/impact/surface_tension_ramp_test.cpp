// The ramp of the pairwise surface tension (surface_tension_tartakovsky2005, key ramp_time): every
// S_ij scaled by (1 − cos(π t/t_ramp))/2 until t_ramp, 1 after; ramp_time = 0 leaves the term
// as it was (bit for bit).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "spsim/core/config.hpp"
#include "spsim/core/constants.hpp"
#include "spsim/impact/solver.hpp"
#include "spsim/impact/terms.hpp"
#include "sph_test_setup.hpp"

using namespace spsim;
using namespace spsim::impact;

namespace {

std::unique_ptr<Term<2>> tension(const std::string& keys) {
    auto doc = config::Document::parse("[s]\n" + keys, "<ramp>");
    return make_term<2>(read_term_settings(*find_term("surface_tension_tartakovsky2005"),
                                           doc.root().table("s", "")));
}

}  // namespace

TEST(ImpactCapillary, SurfaceTensionRampScalesEveryPairForce) {
    using Vec = Eigen::Vector2d;
    const double dx = 1e-5;
    ParticleStore<2> p;
    test::Uniform11 u(7);
    for (int a = 0; a < 10; ++a)
        for (int b = 0; b < 10; ++b) {
            const auto kind = b < 2 ? ParticleKind::wall : ParticleKind::fluid;
            p.add(kind, 0, Vec((a + 0.3 * u()) * dx, (b + 0.3 * u()) * dx), Vec::Zero(),
                  1000.0 * dx * dx, 1000.0);
        }
    SphMaterial m;
    m.name = "test";
    m.sound_speed = 20;
    std::vector<std::unique_ptr<Term<2>>> terms;
    terms.push_back(tension("s_fluid_fluid = 1e-4\ns_fluid_wall = 5e-5\n"));
    SolverSetup<2> setup;
    setup.spacing = dx;
    setup.h = 1.3 * dx;
    setup.domain.lo = Vec(-5 * dx, -5 * dx);
    setup.domain.hi = Vec(15 * dx, 15 * dx);
    Solver<2> solver(setup, {m}, std::move(p), std::move(terms));
    solver.compute_rates();
    auto& P = const_cast<ParticleStore<2>&>(solver.particles());
    const auto& L = solver.pairs();
    const Kernel<2> kernel(setup.kernel, setup.h);
    const double t_ramp = 2e-4;
    for (const std::string sigma : {"", "sigma = 0.07\n"}) {
        const auto full = tension("s_fluid_fluid = 1e-4\ns_fluid_wall = 5e-5\n" + sigma);
        const auto none = tension("s_fluid_fluid = 1e-4\ns_fluid_wall = 5e-5\nramp_time = 0\n" + sigma);
        const auto ramp = tension("s_fluid_fluid = 1e-4\ns_fluid_wall = 5e-5\nramp_time = 2e-4\n" + sigma);
        double worst = 0, scale = 0, moved = 0;
        for (const double t : {0.0, 0.1 * t_ramp, 0.5 * t_ramp, 0.9 * t_ramp, t_ramp, 3 * t_ramp}) {
            StepContext<2> ctx{P, L, kernel, solver.materials(), dx, t, 0};
            full->prepare(ctx);
            none->prepare(ctx);
            ramp->prepare(ctx);
            const double f = t >= t_ramp ? 1.0 : 0.5 * (1 - std::cos(constants::pi * t / t_ramp));
            for (std::size_t i = 0; i < P.size(); ++i) {
                Vec sum = Vec::Zero(), dv_ramp = Vec::Zero(), dv_none = Vec::Zero(),
                    dv_full = Vec::Zero();
                double drho = 0;
                for (std::size_t k = L.offset[i]; k < L.offset[i + 1]; ++k) {
                    const Vec a = full->pair_force(ctx, i, k), b = ramp->pair_force(ctx, i, k);
                    EXPECT_EQ(none->pair_force(ctx, i, k), a);  // ramp_time 0: the term as it was
                    worst = std::max(worst, (b - f * a).norm());
                    scale = std::max(scale, a.norm());
                    sum += b;
                }
                ramp->accumulate(ctx, i, dv_ramp, drho);
                none->accumulate(ctx, i, dv_none, drho);
                full->accumulate(ctx, i, dv_full, drho);
                EXPECT_EQ(dv_none, dv_full);
                // the rate is the sum of the pair forces over the mass, ramp included
                worst = std::max(worst, (P.mass[i] * dv_ramp - sum).norm());
                moved = std::max(moved, sum.norm());
            }
        }
        std::printf("ramp%s: largest |F_ramp - f(t) F| / max |F| = %.3e\n",
                    sigma.empty() ? "" : " (sigma)", worst / scale);
        EXPECT_GT(scale, 0);
        EXPECT_GT(moved, 0);
        EXPECT_LT(worst / scale, 1e-12);
    }
}
