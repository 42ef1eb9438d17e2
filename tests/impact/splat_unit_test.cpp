// Unit tests of the thermal model inside the SPH step and of the splat run (issue 5).
#include <gtest/gtest.h>
#include <omp.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "spsim/core/config.hpp"
#include "spsim/core/errors.hpp"
#include "spsim/core/materials.hpp"
#include "spsim/core/rng.hpp"
#include "spsim/impact/heat/phase_change.hpp"
#include "spsim/impact/library/library.hpp"
#include "spsim/impact/splat/capillary.hpp"
#include "spsim/impact/splat/cases.hpp"
#include "spsim/impact/splat/config.hpp"
#include "spsim/impact/splat/run.hpp"
#include "spsim/impact/splat/thermal.hpp"
#include "spsim/impact/stage.hpp"

namespace {
using namespace spsim;
using namespace spsim::impact;
using namespace spsim::impact::splat;
using Vec2 = Eigen::Matrix<double, 2, 1>;

// A 2D lattice of n×n particles of spacing dx (material 0 = a droplet material, 1 = substrate).
struct Lattice {
    ParticleStore<2> p;
    std::vector<SphMaterial> sph;
    Domain<2> dom;
    Kernel<2> kernel{KernelType::wendland_c2, 1.3};
    CellList<2> cells;
    PairList<2> pairs;
    double dx = 1;
    Lattice(int n, double spacing, bool split) : dx(spacing) {
        kernel = Kernel<2>(KernelType::wendland_c2, 1.3 * dx);
        sph.resize(2);
        sph[0].rest_density = sph[1].rest_density = 1000;
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const Vec2 x((i + 0.5) * dx, (j + 0.5) * dx);
                const bool sub = split && j < n / 2;
                p.add(sub ? ParticleKind::wall : ParticleKind::fluid, sub ? 1 : 0, x,
                      Vec2::Zero(), 1000 * dx * dx, 1000);
            }
        dom.lo = Vec2(-dx, -dx);
        dom.hi = Vec2((n + 1) * dx, (n + 1) * dx);
    }
    void step(ThermalModel<2>& th, double dt) {
        cells.build(p.x, dom, kernel.support());
        cells.pairs(p.x, kernel, pairs, nullptr);
        StepContext<2> ctx{p, pairs, kernel, sph, dx, 0.0, 0};
        th.end_of_step(ctx, dt);
    }
};

std::vector<ThermalMaterial> two_materials(double k0, double k1) {
    ThermalMaterial a, b;
    a.props = heat::PhaseProperties::constant("a", 1000, 500, k0);
    a.droplet = true;
    b.props = heat::PhaseProperties::constant("b", 4000, 400, k1);
    b.droplet = false;
    b.heat_mass_ratio = 4.0;  // ρ_b / ρ_SPH
    return {a, b};
}

}  // namespace

TEST(SplatThermal, LatticeFactorMakesTheSumExactForAQuadratic) {
    Lattice L(15, 1e-3, false);
    const double dx = L.dx, h = 1.3 * dx;
    const double f = lattice_conduction_factor<2>(L.kernel, dx, 0.01 * h * h);
    EXPECT_GT(f, 0.9);
    EXPECT_LT(f, 1.2);
    ThermalModel<2> th(two_materials(2.0, 2.0), heat::make_latent_method("enthalpy", {}), h, f);
    ThermalModel<2>::add_fields(L.p);
    const double G = 1e6;  // T = 300 + G x²/2 → ∇²T = G
    for (std::size_t i = 0; i < L.p.size(); ++i)
        th.set_temperature(L.p, i, 300 + 0.5 * G * L.p.x[i][0] * L.p.x[i][0]);
    std::vector<double> h0 = L.p.scalar("enthalpy");
    const double dt = 1e-3;  // one explicit step: the rate does not depend on dt
    L.step(th, dt);
    // interior particle (far from the lattice edge): dH/dt = k ∇²T / ρ
    const std::size_t mid = 7 * 15 + 7;
    const double rate = (L.p.scalar("enthalpy")[mid] - h0[mid]) / dt;
    EXPECT_NEAR(rate / (2.0 * G / 1000.0), 1.0, 1e-8);
}

TEST(SplatThermal, PairwiseConservesEnergyAcrossTwoMaterials) {
    Lattice L(12, 1e-4, true);
    const double h = 1.3 * L.dx;
    ThermalModel<2> th(two_materials(2.0, 40.0), heat::make_latent_method("enthalpy", {}), h,
                       1.0);
    ThermalModel<2>::add_fields(L.p);
    for (std::size_t i = 0; i < L.p.size(); ++i)
        th.set_temperature(L.p, i, L.p.material[i] == 0 ? 1000.0 + 13.0 * (i % 7) : 300.0);
    const double e0 = th.total_energy(L.p);
    double moved = 0;
    for (int s = 0; s < 50; ++s) {
        L.step(th, 0.5 * th.max_dt(L.p));
    }
    const double e1 = th.total_energy(L.p);
    for (std::size_t i = 0; i < L.p.size(); ++i)
        if (L.p.material[i] == 1) moved += th.heat_mass(L.p, i) * (L.p.scalar("temperature")[i] - 300.0) * 400.0;
    EXPECT_GT(moved, 0);  // heat went into the substrate
    EXPECT_NEAR((e1 - e0) / moved, 0.0, 1e-10);
}

TEST(SplatThermal, FullySolidFluidParticleFreezes) {
    const int threads = omp_get_max_threads();
    omp_set_num_threads(1);  // 100 particles: threads only add barriers
    Lattice L(10, 1e-4, true);
    const double h = 1.3 * L.dx;
    auto mats = two_materials(2.0, 20.0);
    // droplet material with a melting point and latent heat
    mats[0].props.latent = 1e5;
    mats[0].props.t_melt = mats[0].props.t_solidus = mats[0].props.t_liquidus = 1000;
    ThermalModel<2> th(mats, heat::make_latent_method("enthalpy", {}), h, 1.0);
    ThermalModel<2>::add_fields(L.p);
    for (std::size_t i = 0; i < L.p.size(); ++i) {
        th.set_temperature(L.p, i, L.p.material[i] == 0 ? 1001.0 : 300.0);
        if (L.p.material[i] == 0) L.p.v[i] = Vec2(0.0, -1.0);
    }
    for (std::size_t i = 0; i < L.p.size(); ++i)
        if (L.p.material[i] == 0) {
            EXPECT_DOUBLE_EQ(L.p.scalar("liquid_fraction")[i], 1.0);
        }
    for (int s = 0; s < 2000; ++s) L.step(th, 0.9 * th.max_dt(L.p));
    int frozen = 0;
    for (std::size_t i = 0; i < L.p.size(); ++i) {
        if (L.p.material[i] != 0) continue;
        const bool solid = L.p.scalar("liquid_fraction")[i] <= 0;
        EXPECT_EQ(solid, L.p.kind[i] == static_cast<std::uint8_t>(ParticleKind::solid));
        if (solid) {
            ++frozen;
            EXPECT_EQ(L.p.v[i].norm(), 0.0);
        }
    }
    EXPECT_GT(frozen, 0);
    // the substrate never freezes into the flow: it stays a wall
    for (std::size_t i = 0; i < L.p.size(); ++i)
        if (L.p.material[i] == 1) {
            EXPECT_EQ(L.p.kind[i], static_cast<std::uint8_t>(ParticleKind::wall));
        }
    omp_set_num_threads(threads);
}

TEST(SplatFormula, PasandidehFardLimits) {
    // isothermal: We → ∞ gives ξ → 0.5 Re^¼ (Pasandideh-Fard et al. 1996)
    const double re = 1e4;
    EXPECT_NEAR(pasandideh_fard_spread(1e9, re, 0, 1, 0.5, false), 0.5 * std::pow(re, 0.25),
                1e-3);
    // the solidification term only lowers the spread
    EXPECT_LT(pasandideh_fard_spread(34, 1e4, 0.84, 151, 2.44, true),
              pasandideh_fard_spread(34, 1e4, 0.84, 151, 2.44, false));
}

TEST(SplatConvergence, ObservedOrderOfThreeResolutions) {
    // f = f0 + C h^p sampled at the convergence case's spacings 1/8, 1/12, 1/16
    const std::array<double, 3> h{1.0 / 8, 1.0 / 12, 1.0 / 16};
    for (const double p : {1.0, 2.0, 0.5}) {
        std::array<double, 3> f{};
        for (int k = 0; k < 3; ++k) f[k] = 3.0 - 7.0 * std::pow(h[k], p);
        EXPECT_NEAR(observed_convergence_order(h, f), p, 1e-6) << p;
    }
    // oscillating values have no order
    EXPECT_TRUE(std::isnan(observed_convergence_order(h, {1.0, 2.0, 1.5})));
}

TEST(SplatCapillary, FitRecoversADampedOscillationWithOffsetAndDrift) {
    // the free-drop measurement's fit (splat-tin-free-drop) on a known signal with noise
    std::vector<double> t, q;
    RngStream rng(7, "fit");
    for (int i = 0; i <= 1500; ++i) {
        const double x = 3e-2 * i / 1500;
        t.push_back(x);
        q.push_back(0.3 + 2.0 * x + std::exp(-30 * x) * (0.5 * std::cos(520 * x) + 0.2 * std::sin(520 * x)) +
                    0.01 * (rng.uniform() - 0.5));
    }
    const OscillationFit f = fit_damped_oscillation(t, q, 450);
    EXPECT_NEAR(f.omega, 520, 0.5);
    EXPECT_NEAR(f.damping, 30, 0.5);
    EXPECT_NEAR(f.amplitude, std::hypot(0.5, 0.2), 2e-3);
    EXPECT_NEAR(f.offset_end, 0.3 + 2.0 * 3e-2, 2e-3);
    EXPECT_LT(f.residual, 0.02);
}

TEST(SplatFormula, RoismanAndMadejskiLimits) {
    // Madejski (1976): 1.2941 Re^0.2; Roisman (2009) tends to 0.87 Re^0.2 for We → ∞ and lies
    // below it for finite We
    EXPECT_NEAR(madejski_spread(100.0), 1.2941 * std::pow(100.0, 0.2), 1e-12);
    EXPECT_NEAR(roisman_spread(1e16, 100.0), 0.87 * std::pow(100.0, 0.2), 1e-6);
    EXPECT_LT(roisman_spread(548.0, 65.4), 0.87 * std::pow(65.4, 0.2));
}

namespace {
// A 4 um YSZ drop at 100 m/s, 3000 K, on 304 steel at 300 K, in 2D at 10 particles per
// diameter (the small impact of the unit tests), and quiet run options for it.
splats::SplatConditions small_ysz_impact() {
    splats::SplatConditions c;
    c.material = "ysz";
    c.substrate = "stainless_steel_304";
    c.diameter = 4e-6;
    c.velocity_normal = 100;
    c.droplet_temperature = 3000;
    c.substrate_temperature = 300;
    return c;
}

SplatRunOptions small_2d_options() {
    SplatRunOptions o;
    o.dimension = 2;
    o.resolution = 10;
    o.quiet = true;
    return o;
}
}  // namespace

TEST(SplatRun, TwoDimensionalYszImpactSolidifiesAndConserves) {
    const splats::SplatConditions c = small_ysz_impact();
    SplatRunOptions o = small_2d_options();
    o.threads = 1;  // small run: one thread is fastest
    const auto dir = std::filesystem::temp_directory_path() / "spsim-splat-unit-2d";
    const splats::SplatOutcome s = run_splat(c, o, dir);
    EXPECT_GT(s.solidification_time, 0);
    EXPECT_GT(s.max_spread_factor, 1.2);
    EXPECT_LE(s.final_spread_factor, s.max_spread_factor + 1e-12);
    EXPECT_EQ(s.mass_balance, 0.0);
    EXPECT_LT(s.energy_balance, 1e-8);
    EXPECT_GT(s.peak_heat_flux, 0);
    EXPECT_EQ(s.map.ny, 1);
    EXPECT_EQ(static_cast<int>(s.map.thickness.size()), s.map.nx);
    double vol = 0;
    for (double t : s.map.thickness) vol += t * s.map.cell;
    // the map (thickness includes the under-splat gaps) less the voids holds the droplet's
    // area (π/4 d² in 2D) to within the particle discreteness
    std::printf("map area %.4f, void %.4f, droplet %.4f (/d^2)\n", vol, s.void_volume,
                0.25 * 3.14159265358979);
    EXPECT_NEAR((vol - s.void_volume) / (0.25 * 3.14159265358979), 1.0, 0.25);
    EXPECT_EQ(s.spread_time.size(), s.spread_factor.size());
    for (const char* f : {"spread.csv", "heat_flux.csv", "thickness.csv", "splat.json",
                          "particles.pvd"})
        EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
    std::filesystem::remove_all(dir);
}

TEST(SplatRun, SolidificationQuantilesEndAtTheSolidificationTime) {
    // The splat's solidification curve (issue 5, figs 5.12-5.13): the times by which 50/90/99 %
    // of its mass is solid come in order and before the outcome's solidification time, which is
    // the last particle's freezing time; the particle that froze last lies on or above the
    // substrate inside the splat. A heat-flux probe of radius 1.75 dx given in units of d holds
    // the default probe's particles (1.5 dx; no lattice distance in between): same flux.
    const splats::SplatConditions c = small_ysz_impact();
    SplatRunOptions o = small_2d_options();
    o.threads = 1;
    o.write_particles = false;
    const SplatScene sc = scene_from_conditions(c);
    const auto dir = std::filesystem::temp_directory_path() / "spsim-splat-unit-quantiles";
    const SplatReport a = run_splat_scene(sc, o, dir);
    o.flux_probe_radius = 1.75 / o.resolution;  // between lattice distances (1, 1.5; 2, 2.5 dx)
    const SplatReport b = run_splat_scene(sc, o, dir);
    std::filesystem::remove_all(dir);
    const double ts = a.outcome.solidification_time;
    std::printf("t50 %.4g t90 %.4g t99 %.4g t_solid %.4g s; last particle z %.3f d, r %.3f d, "
                "%d neighbours; peak q %.5g / %.5g W/m2\n",
                a.solid_time_50, a.solid_time_90, a.solid_time_99, ts, a.last_freeze_height,
                a.last_freeze_radius, a.last_freeze_neighbours, a.outcome.peak_heat_flux,
                b.outcome.peak_heat_flux);
    ASSERT_GT(ts, 0);
    EXPECT_GT(a.solid_time_50, 0);
    EXPECT_LE(a.solid_time_50, a.solid_time_90);
    EXPECT_LE(a.solid_time_90, a.solid_time_99);
    EXPECT_LE(a.solid_time_99, ts);
    EXPECT_LT(a.solid_time_50, ts);
    EXPECT_GT(a.last_freeze_height, -0.5 / o.resolution);
    EXPECT_LT(a.last_freeze_radius, 0.5 * a.outcome.max_spread_factor + 1.0 / o.resolution);
    EXPECT_GT(a.last_freeze_neighbours, 0);
    EXPECT_GT(a.outcome.peak_heat_flux, 0);
    EXPECT_DOUBLE_EQ(a.outcome.peak_heat_flux, b.outcome.peak_heat_flux);
    EXPECT_DOUBLE_EQ(ts, b.outcome.solidification_time);
}

TEST(SplatRun, AdaptiveConductionStepKeepsTheSolidificationTime) {
    // The conduction-only stage with the adaptive implicit step against fixed implicit steps
    // of 4 explicit stable steps (the reference): same flow stage, solidification time within
    // 1 % (the tolerance docs/benchmarks.md states for the benchmark's switch) in fewer steps.
    const splats::SplatConditions c = small_ysz_impact();
    SplatRunOptions o = small_2d_options();
    o.threads = 1;
    o.write_particles = false;
    // the relaxed substrate's contact resistance gives the long conduction-only stage the
    // adaptive step is for; on the default extrapolated wall this drop is solid 3.2 us after
    // contact, where 112 fixed steps suffice and the adaptive step takes 175 (+0.07 %)
    o.substrate_pressure = "relaxed";
    const SplatScene sc = scene_from_conditions(c);
    const auto dir = std::filesystem::temp_directory_path() / "spsim-splat-unit-adaptive";
    const SplatReport adaptive = run_splat_scene(sc, o, dir);
    o.adaptive_conduction = false;
    o.implicit_step_factor = 4;
    const SplatReport fixed = run_splat_scene(sc, o, dir);
    std::filesystem::remove_all(dir);
    const double ta = adaptive.outcome.solidification_time;
    const double tf = fixed.outcome.solidification_time;
    std::printf("t_solid adaptive %.5g s (%lld steps), fixed 4 x explicit %.5g s (%lld steps): "
                "%+.4f\n",
                ta, static_cast<long long>(adaptive.conduction_steps), tf,
                static_cast<long long>(fixed.conduction_steps), (ta - tf) / tf);
    ASSERT_GT(tf, 0);
    EXPECT_EQ(adaptive.flow_steps, fixed.flow_steps);
    EXPECT_LT(std::abs(ta - tf) / tf, 0.01);
    EXPECT_LT(adaptive.conduction_steps, fixed.conduction_steps);
    EXPECT_TRUE(balanced(adaptive.outcome));
    EXPECT_NEAR(adaptive.outcome.final_spread_factor, fixed.outcome.final_spread_factor, 1e-12);
}

TEST(SplatRun, DefaultWallKeepsTheSplatsThatBrokeOnTheRelaxedOne) {
    // Issue 5, the library at 20/d: with the relaxed substrate and the Lennard-Jones wall force
    // a 2D YSZ drop of 1 um at 100 m/s on steel at 573 K threw (a particle at 1400 m/s 3.6 ns
    // after contact); the default extrapolated wall runs it to full solidification, balanced.
    SplatScene sc;
    Droplet d;
    d.material = "ysz";
    d.diameter = 1e-6;
    d.velocity = {0, 0, -100};
    d.temperature = 3000;
    sc.droplets.push_back(d);
    sc.substrate_temperature = 573;
    SplatRunOptions o = small_2d_options();
    o.resolution = 20;
    o.threads = 1;
    o.write_particles = false;
    const auto dir = std::filesystem::temp_directory_path() / "spsim-splat-unit-wall";
    const SplatReport a = run_splat_scene(sc, o, dir);
    std::printf("1 um 100 m/s 20/d: t_solid %.4g s, xi_max %.3f, contact gap %.3f dx, pieces %d\n",
                a.outcome.solidification_time, a.outcome.max_spread_factor, a.contact_gap,
                a.pieces);
    EXPECT_GT(a.outcome.solidification_time, 0);
    EXPECT_TRUE(balanced(a.outcome));
    EXPECT_LT(a.contact_gap, 1.3);  // the relaxed wall held such splats 1.5-2 spacings up
    // A 4 um drop at 50 m/s on steel at 300 K, to maximum spread: its liquid comes to rest on
    // particles frozen at the contact (2.5 spacings up, the frozen ones under it up to 1.5);
    // it cools through them and stays part of the splat (it was counted detached: 99 %).
    sc.droplets[0].diameter = 4e-6;
    sc.droplets[0].velocity = {0, 0, -50};
    sc.substrate_temperature = 300;
    o.stop = StopRule::max_spread;
    const SplatReport b = run_splat_scene(sc, o, dir);
    std::filesystem::remove_all(dir);
    std::printf("4 um 50 m/s 20/d: xi_max %.3f, final %.3f, detached %.4f, contact gap %.3f dx\n",
                b.outcome.max_spread_factor, b.outcome.final_spread_factor, b.detached_fraction,
                b.contact_gap);
    EXPECT_LT(b.detached_fraction, 0.1);
    EXPECT_GT(b.outcome.final_spread_factor, 0.8 * b.outcome.max_spread_factor);
    EXPECT_TRUE(balanced(b.outcome));
}

TEST(SplatRun, SteppedAndPatternedSubstratesRun) {
    for (const auto kind : {SubstrateShape::Kind::step, SubstrateShape::Kind::grooves}) {
        SplatScene sc;
        Droplet d;
        d.material = "ysz";
        d.diameter = 4e-6;
        d.velocity = {0, 0, -100};
        d.temperature = 3200;
        sc.droplets.push_back(d);
        sc.shape.kind = kind;
        sc.shape.step_height = 0.8e-6;
        sc.shape.step_distance = 0.8e-6;
        sc.shape.width = 1.2e-6;
        sc.shape.spacing = 2.4e-6;
        sc.shape.depth = 0.8e-6;
        SplatRunOptions o;
        o.resolution = 10;
        o.quiet = true;
        o.threads = 1;
        o.write_particles = false;
        o.stop = StopRule::max_spread;
        const auto dir = std::filesystem::temp_directory_path() / "spsim-splat-unit-shape";
        const SplatReport r = run_splat_scene(sc, o, dir);
        EXPECT_GT(r.outcome.max_spread_factor, 1.0);
        EXPECT_GE(r.outcome.void_volume, 0.0);
        // the surface column of the map follows the shape: two levels
        std::ifstream in(dir / "thickness.csv");
        std::string line;
        std::getline(in, line);
        double lo = 1e9, hi = -1e9;
        while (std::getline(in, line)) {
            std::stringstream ss(line);
            std::string cell;
            for (int k = 0; k < 5; ++k) std::getline(ss, cell, ',');
            lo = std::min(lo, std::stod(cell));
            hi = std::max(hi, std::stod(cell));
        }
        EXPECT_NEAR(hi - lo, 0.2, 1e-9);  // 0.8 µm / 4 µm
        std::filesystem::remove_all(dir);
    }
}

TEST(SplatConfig, SceneSectionIsReadAndChecked) {
    const auto doc = config::Document::parse(R"(
scene = "splat"
dimension = 2
[sph]
resolution = 12
[splat.droplet]
material = "tin"
diameter = 2.7e-3
velocity = 1.0
temperature = 513.15
[[splat.extra_droplet]]
offset = [1e-3, 0]
delay = 1e-4
[splat.substrate]
material = "stainless_steel_304"
temperature = 298.15
shape = "step"
step_height = 1e-4
[splat.stop]
rule = "max_spread"
)",
                                             "test.toml");
    const ImpactConfig c = ImpactConfig::read(doc.root());
    EXPECT_EQ(c.scene, "splat");
    ASSERT_EQ(c.splat.scene.droplets.size(), 2u);
    EXPECT_EQ(c.splat.scene.droplets[1].material, "tin");
    EXPECT_DOUBLE_EQ(c.splat.scene.droplets[1].offset[0], 1e-3);
    EXPECT_DOUBLE_EQ(c.splat.scene.droplets[0].velocity[2], -1.0);
    EXPECT_EQ(c.splat.scene.shape.kind, SubstrateShape::Kind::step);
    EXPECT_EQ(c.splat.options.stop, StopRule::max_spread);
    // the wall of issue 3 is the default; the keys switch it off
    EXPECT_EQ(c.splat.options.substrate_pressure, "extrapolated");
    EXPECT_TRUE(c.splat.options.wall_tension);
    EXPECT_TRUE(c.splat.options.density_diffusion);
    const auto off = config::Document::parse(
        "scene = \"splat\"\n[splat.substrate]\npressure = \"relaxed\"\nwall_tension = false\n"
        "density_diffusion = false\n",
        "off.toml");
    const ImpactConfig c_off = ImpactConfig::read(off.root());
    EXPECT_EQ(c_off.splat.options.substrate_pressure, "relaxed");
    EXPECT_FALSE(c_off.splat.options.wall_tension);
    EXPECT_FALSE(c_off.splat.options.density_diffusion);
    const auto bad = config::Document::parse("scene = \"splat\"\n[splat.substrate]\nshape = "
                                             "\"columns\"\npattern_width = 1e-6\n",
                                             "bad.toml");
    EXPECT_THROW(ImpactConfig::read(bad.root()), ConfigError);
    const auto bad2 = config::Document::parse(
        "scene = \"splat\"\n[splat.thermal]\nlatent_method = \"magic\"\n", "bad2.toml");
    EXPECT_THROW(ImpactConfig::read(bad2.root()), ConfigError);
}

namespace {
// A hook that does nothing: the solver must step exactly as without one.
class NullHook final : public StepHook<2> {
public:
    int calls = 0;
    void end_of_step(StepContext<2>&, double) override { ++calls; }
};
}  // namespace

TEST(SplatHook, NullHookLeavesTheSolverBitIdentical) {
    auto make = [] {
        ParticleStore<2> p;
        const double dx = 1e-3;
        for (int j = -3; j < 12; ++j)
            for (int i = -3; i < 13; ++i) {
                const Vec2 x((i + 0.5) * dx, (j + 0.5) * dx);
                const bool wall = j < 0 || i < 0 || i >= 10;
                if (!wall && j >= 8) continue;
                p.add(wall ? ParticleKind::wall : ParticleKind::fluid, wall ? 1 : 0, x,
                      Vec2(wall ? 0.0 : 0.01, 0.0), 1000 * dx * dx, 1000);
            }
        SolverSetup<2> s;
        s.h = 1.3e-3;
        s.spacing = 1e-3;
        s.domain.lo = Vec2(-0.01, -0.01);
        s.domain.hi = Vec2(0.03, 0.03);
        SphMaterial m;
        m.sound_speed = 1.0;
        std::vector<std::unique_ptr<Term<2>>> terms;
        for (const char* n : {"tait_eos", "continuity", "pressure", "viscosity_morris1997"}) {
            const auto empty = config::Document::empty();
            terms.push_back(make_term<2>(read_term_settings(*find_term(n), empty.root())));
        }
        return Solver<2>(s, {m, m}, p, std::move(terms));
    };
    Solver<2> a = make(), b = make();
    NullHook hook;
    b.set_hook(&hook);
    a.initialise();
    b.initialise();
    for (int s = 0; s < 30; ++s) {
        a.advance();
        b.advance();
    }
    EXPECT_EQ(hook.calls, 30);
    for (std::size_t i = 0; i < a.particles().size(); ++i) {
        EXPECT_EQ(a.particles().x[i], b.particles().x[i]);
        EXPECT_EQ(a.particles().rho[i], b.particles().rho[i]);
    }
}

namespace {
std::string read_text(const std::filesystem::path& f) {
    std::ifstream in(f);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
std::vector<std::string> term_names(const SplatRunOptions& o) {
    std::vector<std::string> n;
    for (const auto& t : splat_flow_terms<2>(o, 1.0, 0.5)) n.push_back(t->name());
    return n;
}
bool contains(const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
}
}  // namespace

TEST(SplatMushy, OptionPutsTheLawsTermInPlaceOfTheViscosityWithTheDataFilesParameters) {
    // thesis 2.7.3: mushy_viscosity = linear (eq. 2.77) / kozeny (eq. 2.78) replaces
    // viscosity_morris1997 by the law's term; its parameters are those of the data file
    SplatRunOptions o;
    o.dimension = 2;
    // the default is the thesis' method, eq. 2.77; "none" stays selectable
    EXPECT_EQ(o.mushy_viscosity, "linear");
    const auto dflt = term_names(o);
    o.mushy_viscosity = "none";
    auto none = term_names(o);
    EXPECT_TRUE(contains(none, "viscosity_morris1997"));
    EXPECT_FALSE(contains(none, "viscosity_mushy_linear"));
    EXPECT_EQ(mushy_viscosity_text(o), "none");
    o.mushy_viscosity = "linear";
    auto lin = term_names(o);
    EXPECT_EQ(lin, dflt);
    EXPECT_TRUE(contains(lin, "viscosity_mushy_linear"));
    EXPECT_FALSE(contains(lin, "viscosity_morris1997"));
    EXPECT_EQ(lin.size(), none.size());
    o.mushy_viscosity = "kozeny";
    auto koz = term_names(o);
    EXPECT_TRUE(contains(koz, "viscosity_mushy_kozeny"));
    EXPECT_FALSE(contains(koz, "viscosity_morris1997"));

    // the data file's values, read here on their own
    const auto doc = config::Document::load_file(
        (data_dir() / "impact" / "splat_mushy_viscosity.toml").string());
    const auto root = doc.root();
    const double ratio = root.table("linear", "").number("mu_solid_ratio", -1,
                                                         config::Bounds::any(), "1", "");
    const double c = root.table("kozeny", "").number("c", -1, config::Bounds::any(), "1", "");
    ASSERT_GT(ratio, 1);
    EXPECT_EQ(mushy_viscosity_settings("linear").get("mu_solid_ratio"), ratio);
    EXPECT_EQ(mushy_viscosity_settings("kozeny").get("c"), c);
    // ... reach the term: before any liquid fraction is known it takes the solid's mu (α = 0),
    // mu_s / mu_l = the file's ratio; with α = 1 the liquid's
    o.mushy_viscosity = "linear";
    Lattice lat(3, 1e-3, false);
    lat.sph[0].viscosity = 2e-3;
    StepContext<2> ctx{lat.p, lat.pairs, lat.kernel, lat.sph, lat.dx, 0.0, 0};
    for (auto& t : splat_flow_terms<2>(o, 1.0, 0.5)) {
        if (t->name() != "viscosity_mushy_linear") continue;
        EXPECT_NEAR(t->kinematic_viscosity(ctx), ratio * 2e-3 / 1000, 1e-15);
        lat.p.add_scalar("liquid_fraction", "1", 1.0);
        t->prepare(ctx);
        t->prepare_range(ctx, 0, lat.p.size());
        EXPECT_NEAR(t->kinematic_viscosity(ctx), 2e-3 / 1000, 1e-18);
    }
    // the resolved model is recorded, so a library entry of another law or other parameters
    // has another input text (hash)
    const std::string text = mushy_viscosity_text(o);
    EXPECT_NE(text.find("linear("), std::string::npos) << text;
    EXPECT_NE(text.find("mu_solid_ratio=" + config::format_number(ratio)), std::string::npos)
        << text;
    SplatRunOptions plain;
    plain.mushy_viscosity = "none";
    const std::string lib_none = library::options_text(plain);
    plain.mushy_viscosity = "linear";
    const std::string lib_lin = library::options_text(plain);
    EXPECT_NE(lib_none, lib_lin);
    EXPECT_NE(lib_lin.find(mushy_viscosity_text(plain)), std::string::npos) << lib_lin;
    SplatRunOptions other = plain;
    TermSettings s = mushy_viscosity_settings("linear");
    s.values["mu_solid_ratio"] = 2 * ratio;
    other.term_settings.push_back(s);
    EXPECT_NE(mushy_viscosity_text(other), mushy_viscosity_text(plain));
    EXPECT_NE(library::options_text(other), lib_lin);
}

TEST(SplatMushy, BadLawIsAConfigErrorNamingKeyAndValue) {
    SplatRunOptions o;
    o.mushy_viscosity = "quadratic";
    o.quiet = true;
    const SplatScene sc = scene_from_conditions(small_ysz_impact());
    try {
        (void)run_splat_scene(sc, o, std::filesystem::temp_directory_path() / "spsim-mushy-bad");
        ADD_FAILURE() << "no ConfigError";
    } catch (const ConfigError& e) {
        EXPECT_EQ(e.key(), "mushy_viscosity");
        EXPECT_EQ(e.found(), "quadratic");
        EXPECT_EQ(e.exit_code(), 2);
        EXPECT_NE(std::string(e.what()).find("quadratic"), std::string::npos) << e.what();
    }
    EXPECT_THROW((void)mushy_viscosity_settings("none"), ConfigError);
    // a term list without the viscosity it replaces
    o.mushy_viscosity = "linear";
    o.terms = {"tait_eos", "continuity", "pressure"};
    EXPECT_THROW((void)splat_flow_terms<2>(o, 1.0, 0.5), ConfigError);
    // the scene key
    const auto good = config::Document::parse(
        "scene = \"splat\"\n[splat.thermal]\nmushy_viscosity = \"linear\"\n", "good.toml");
    EXPECT_EQ(ImpactConfig::read(good.root()).splat.options.mushy_viscosity, "linear");
    const auto bad = config::Document::parse(
        "scene = \"splat\"\n[splat.thermal]\nmushy_viscosity = \"quadratic\"\n", "bad.toml");
    try {
        (void)ImpactConfig::read(bad.root());
        ADD_FAILURE() << "no ConfigError";
    } catch (const ConfigError& e) {
        EXPECT_NE(e.key().find("mushy_viscosity"), std::string::npos) << e.key();
        EXPECT_NE(e.found().find("quadratic"), std::string::npos) << e.found();
        EXPECT_EQ(e.exit_code(), 2);
    }
}

TEST(SplatMushy, IsothermalImpactIsBitIdenticalAndASolidifyingOneIsNot) {
    // At liquid fraction 1 the mushy law is the plain viscosity: a tin drop on steel at its own
    // temperature (240 degC, above tin's melting point) runs bit for bit as without it (every
    // row of spread.csv: spread, kinetic energy, liquid fraction, energy); on steel at 25 degC
    // the particles at the front are mushy and the law changes the flow.
    auto run = [](double t_sub, const std::string& law) {
        SplatScene sc;
        Droplet d;
        d.material = "tin";
        d.diameter = 2.7e-3;
        d.velocity = {0, 0, -1.0};
        d.temperature = 513.15;
        sc.droplets.push_back(d);
        sc.substrate_temperature = t_sub;
        SplatRunOptions o;
        o.dimension = 2;
        o.resolution = 8;
        o.quiet = true;
        o.threads = 1;
        o.write_particles = false;
        o.stop = StopRule::max_spread;
        o.max_steps = 250;
        o.mushy_viscosity = law;
        const auto dir = std::filesystem::temp_directory_path() / ("spsim-mushy-" + law);
        const SplatReport r = run_splat_scene(sc, o, dir);
        const std::string csv = read_text(dir / "spread.csv");
        std::filesystem::remove_all(dir);
        return std::make_pair(r, csv);
    };
    const auto hot_none = run(513.15, "none"), hot_lin = run(513.15, "linear");
    ASSERT_GT(hot_none.second.size(), 200u);
    EXPECT_EQ(hot_none.second, hot_lin.second);
    EXPECT_EQ(hot_none.first.outcome.max_spread_factor, hot_lin.first.outcome.max_spread_factor);
    EXPECT_EQ(hot_none.first.flow_steps, hot_lin.first.flow_steps);
    const auto cold_none = run(298.15, "none"), cold_lin = run(298.15, "linear");
    EXPECT_LT(cold_none.first.solid_fraction, 1.0);
    EXPECT_NE(cold_none.second, cold_lin.second);
    std::printf("2D tin, 8/d, 250 steps: spread on steel at 240 C %.4f / %.4f (none / linear), "
                "at 25 C %.4f / %.4f\n",
                hot_none.first.outcome.max_spread_factor, hot_lin.first.outcome.max_spread_factor,
                cold_none.first.outcome.max_spread_factor,
                cold_lin.first.outcome.max_spread_factor);
}

TEST(SplatMushy, FreeDropIsTheSameWithTheMushyLaw) {
    // the free drop that calibrates the tin cases' surface tension (splat-tin-free-drop) has no
    // thermal model: liquid fraction 1 throughout, the mushy law changes nothing (2D, 8/d)
    FreeDropOptions fo;
    fo.periods = 0.3;
    fo.run.dimension = 2;
    fo.run.resolution = 8;
    fo.run.quiet = true;
    fo.run.threads = 1;
    const FreeDropResult a = free_drop_oscillation(fo);
    fo.run.mushy_viscosity = "linear";
    const FreeDropResult b = free_drop_oscillation(fo);
    ASSERT_GT(a.q.size(), 10u);
    EXPECT_EQ(a.q, b.q);
    EXPECT_EQ(a.steps, b.steps);
}
