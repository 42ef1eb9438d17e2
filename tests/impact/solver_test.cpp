#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <cstdio>
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <type_traits>
#include <vector>

#include "spsim/core/config.hpp"
#include "spsim/core/constants.hpp"
#include "spsim/core/errors.hpp"
#include "spsim/core/hdf5.hpp"
#include "spsim/impact/cases.hpp"
#include "spsim/impact/kernels.hpp"
#include "spsim/impact/neighbours.hpp"
#include "spsim/impact/solver.hpp"
#include "spsim/impact/stage.hpp"
#include "../../impact/src/scene.hpp"  // build_scene, make_solver (the library's own scene code)
#include "spsim/impact/terms.hpp"
#include "sph_test_setup.hpp"

using namespace spsim;
using namespace spsim::impact;
namespace fs = std::filesystem;

namespace {
fs::path temp_dir(const std::string& name) {
    const auto d = fs::temp_directory_path() / ("spsim-impact-test-" + name);
    fs::remove_all(d);
    return d;
}

// The suite runs its cases on one thread: ctest runs tests side by side on shared cores, where
// OpenMP barriers stall on descheduled threads. OneAndTwoThreadsGiveIdenticalResults covers the
// parallel path.
class OneThread : public ::testing::Environment {
public:
    void SetUp() override { omp_set_num_threads(1); }
};
const auto* const one_thread = ::testing::AddGlobalTestEnvironment(new OneThread);

ImpactConfig small_dam_break() {
    auto doc = config::Document::parse(
        "[impact]\nscene = \"dam_break\"\nwrite_particles = false\n[impact.sph]\n"
        "resolution = 10\n",
        "<test>");
    return ImpactConfig::read(doc.root().table("impact", ""));
}
}  // namespace

TEST(ImpactNeighbours, CellListFindsExactlyThePairsOfBruteForce) {
    using Vec = Eigen::Vector2d;
    std::vector<Vec> x;
    for (int k = 0; k < 400; ++k)
        x.emplace_back(std::fmod(k * 0.6180339887, 1.0), std::fmod(k * 0.4142135623, 1.0));
    for (bool periodic : {false, true}) {
        Domain<2> dom;
        dom.lo = Vec(0, 0);
        dom.hi = Vec(1, 1);
        dom.periodic = {periodic, false};
        const Kernel<2> k(KernelType::cubic_spline, 0.05);
        CellList<2> cells;
        cells.build(x, dom, k.support());
        PairList<2> pl;
        cells.pairs(x, k, pl);
        std::size_t brute = 0;
        for (std::size_t i = 0; i < x.size(); ++i)
            for (std::size_t j = 0; j < x.size(); ++j) {
                if (i == j) continue;
                Vec d = x[i] - x[j];
                dom.min_image(d);
                if (d.norm() < k.support()) ++brute;
            }
        EXPECT_EQ(pl.pairs(), brute) << "periodic " << periodic;
        // sorted() is a permutation
        std::vector<int> seen(x.size(), 0);
        for (auto i : cells.sorted()) ++seen[i];
        for (int s : seen) EXPECT_EQ(s, 1);
    }
}

TEST(ImpactMomentum, ConservedPairByPair) {
    const auto r = validate_pair_momentum();
    std::printf("%s", r.details.c_str());
    EXPECT_TRUE(r.passed) << r.details;
}

TEST(ImpactSolver, DamBreakShortRunConservesMassAndWritesOutputs) {
    ImpactConfig c = small_dam_break();
    c.max_steps = 60;
    c.write_particles = true;
    const auto dir = temp_dir("short");
    const auto r = run_impact(c, 1, dir);
    EXPECT_EQ(r.steps, 60);
    EXPECT_LT(r.mass_change, 1e-13);  // summation order only
    EXPECT_TRUE(fs::exists(r.pvd));
    EXPECT_TRUE(fs::exists(r.diagnostics_csv));
    EXPECT_TRUE(fs::exists(r.probe_csv));
    EXPECT_LT(r.max_density_error, 0.05);
    fs::remove_all(dir);
}

TEST(ImpactSolver, RestartContinuesBitForBit) {
    const auto d_full = temp_dir("full"), d_half = temp_dir("half"), d_rest = temp_dir("rest");
    ImpactConfig c = small_dam_break();
    c.checkpoint_interval = 40;
    c.max_steps = 40;
    run_impact(c, 1, d_full);  // uninterrupted to step 40 (checkpoint at 40)
    ImpactConfig h = c;
    h.checkpoint_interval = 20;
    h.max_steps = 20;
    run_impact(h, 1, d_half);  // stops at 20 with a checkpoint
    ImpactConfig r = c;
    r.restart_from = (d_half / "checkpoint.h5").string();
    run_impact(r, 1, d_rest);  // continues 20 -> 40
    const auto a = h5::File::open(d_full / "checkpoint.h5");
    const auto b = h5::File::open(d_rest / "checkpoint.h5");
    EXPECT_EQ(a.root().attr_int("step"), 40);
    EXPECT_EQ(b.root().attr_int("step"), 40);
    EXPECT_EQ(a.root().attr_double("time"), b.root().attr_double("time"));
    for (const char* f : {"position", "velocity", "density", "acceleration"}) {
        const auto va = a.root().group("particles").read_doubles(f);
        const auto vb = b.root().group("particles").read_doubles(f);
        ASSERT_EQ(va.size(), vb.size());
        std::size_t diff = 0;
        for (std::size_t i = 0; i < va.size(); ++i) diff += va[i] != vb[i];
        EXPECT_EQ(diff, 0u) << f;
    }
    for (const auto& d : {d_full, d_half, d_rest}) fs::remove_all(d);
}

TEST(ImpactSafety, ExplodingVelocityNamesParticleStepAndLimit) {
    ImpactConfig c = small_dam_break();
    c.max_steps = 5;
    c.max_speed_factor = 1e-6;  // any motion at all breaks this limit
    const auto dir = temp_dir("explode");
    try {
        run_impact(c, 1, dir);
        FAIL() << "expected a NumericalError";
    } catch (const NumericalError& e) {
        const std::string w = e.what();
        std::printf("%s\n", w.c_str());
        EXPECT_NE(w.find("particle"), std::string::npos);
        EXPECT_NE(w.find("exploding velocity"), std::string::npos);
        EXPECT_NE(w.find("at step"), std::string::npos);
        EXPECT_TRUE(fs::exists(dir / "diagnostics.csv"));
    }
    fs::remove_all(dir);
}

TEST(ImpactSafety, NaNAndLeavingTheDomainAreNumericalErrors) {
    using Vec = Eigen::Vector2d;
    auto make = [](Vec x, Vec v) {
        ParticleStore<2> p;
        p.add(ParticleKind::fluid, 0, x, v, 1.0, 1000.0);
        SolverSetup<2> s;
        s.h = 0.013;
        s.spacing = 0.01;
        s.domain.lo = Vec(0, 0);
        s.domain.hi = Vec(1, 1);
        std::vector<std::unique_ptr<Term<2>>> terms;
        SphMaterial m;
        return Solver<2>(s, {m}, std::move(p), std::move(terms));
    };
    {
        auto s = make(Vec(0.5, 0.5), Vec(std::nan(""), 0));
        EXPECT_THROW(s.initialise(), NumericalError);
    }
    {
        auto s = make(Vec(0.999, 0.5), Vec(5, 0));
        s.initialise();
        try {
            for (int k = 0; k < 100; ++k) s.advance();
            FAIL() << "expected a NumericalError";
        } catch (const NumericalError& e) {
            std::printf("%s\n", e.what());
            EXPECT_NE(std::string(e.what()).find("left the domain"), std::string::npos);
        }
    }
}

TEST(ImpactSolver, OneAndTwoThreadsGiveIdenticalResults) {
    // gather form: every particle's rates are summed by one thread in a fixed order, so the
    // result must not depend on the thread count (a data race would show here). 3 and 4
    // threads too: the pair list's third and later threads buffer their rows and move them
    // into place, the first two write theirs in place (CellList::pairs_from).
    ImpactConfig c = small_dam_break();
    c.max_steps = 60;
    c.checkpoint_interval = 60;
    const int saved = omp_get_max_threads();
    const auto d1 = temp_dir("t1");
    omp_set_num_threads(1);
    run_impact(c, 1, d1);
    const auto a = h5::File::open(d1 / "checkpoint.h5");
    for (const int threads : {2, 3, 4}) {
        const auto d2 = temp_dir("t" + std::to_string(threads));
        omp_set_num_threads(threads);
        run_impact(c, 1, d2);
        const auto b = h5::File::open(d2 / "checkpoint.h5");
        for (const char* f : {"position", "velocity", "density"}) {
            const auto va = a.root().group("particles").read_doubles(f);
            const auto vb = b.root().group("particles").read_doubles(f);
            EXPECT_EQ(va, vb) << f << ", " << threads << " threads";
        }
        fs::remove_all(d2);
    }
    omp_set_num_threads(saved);
    fs::remove_all(d1);
}

TEST(ImpactSolver, DropImpact2DStaysInsideWithExactMass) {
    auto doc = config::Document::parse(
        "[impact]\nscene = \"drop\"\ndimension = 2\nwrite_particles = false\nmax_steps = 400\n"
        "[impact.sph]\nresolution = 12\n[impact.fluid]\nmaterial = \"ysz\"\n"
        "[impact.case]\ndiameter = 4e-6\nvelocity = 100.0\nangle = 70\n",
        "<test>");
    const auto c = ImpactConfig::read(doc.root().table("impact", ""));
    const auto dir = temp_dir("drop2d");
    const auto r = run_impact(c, 1, dir);
    std::printf("drop 2D: %lld steps, t = %g s, spread %g m, max density error %g\n",
                static_cast<long long>(r.steps), r.time, r.probe.back().a, r.max_density_error);
    EXPECT_EQ(r.steps, 400);
    EXPECT_LT(r.mass_change, 1e-13);
    EXPECT_GT(r.probe.back().a, 4e-6);  // spreading has begun
    // no fluid particle below the plate surface (through the wall)
    EXPECT_GT(r.probe.back().b, 0.0);
    fs::remove_all(dir);
}

TEST(ImpactSolver, CubeRelaxesTowardsACircle) {
    auto doc = config::Document::parse(
        "[impact]\nscene = \"cube_relax\"\ndimension = 2\nwrite_particles = false\n"
        "max_steps = 600\n[impact.sph]\nresolution = 16\n[impact.fluid]\nviscosity = 0.01\n"
        "[impact.case]\nside = 1e-3\n[impact.term.surface_tension_tartakovsky2005]\n"
        "s_fluid_fluid = 1e-3\n",
        "<test>");
    const auto c = ImpactConfig::read(doc.root().table("impact", ""));
    const auto dir = temp_dir("cube");
    const auto r = run_impact(c, 1, dir);
    const double start = r.probe.front().a / r.probe.front().b;
    const double end = r.probe.back().a / r.probe.back().b;
    std::printf("square -> circle: max radius / equivalent radius %.4f -> %.4f after %lld steps\n",
                start, end, static_cast<long long>(r.steps));
    EXPECT_LT(end, start - 0.05);
    EXPECT_LT(r.mass_change, 1e-13);
    fs::remove_all(dir);
}

TEST(ImpactSolver, DropImpact3DRuns) {
    auto doc = config::Document::parse(
        "[impact]\nscene = \"drop\"\ndimension = 3\nwrite_particles = false\nmax_steps = 40\n"
        "[impact.sph]\nresolution = 8\n[impact.fluid]\nmaterial = \"ysz\"\n"
        "[impact.case]\ndiameter = 4e-6\nvelocity = 250.0\nangle = 80\nplate_width_ratio = 2\n",
        "<test>");
    const auto c = ImpactConfig::read(doc.root().table("impact", ""));
    const auto dir = temp_dir("drop3d");
    const auto r = run_impact(c, 1, dir);
    std::printf("drop 3D: %zu fluid of %zu particles, %g neighbours each, %lld steps\n",
                r.fluid_particles, r.particles, r.pair_count / r.particles,
                static_cast<long long>(r.steps));
    EXPECT_EQ(r.steps, 40);
    EXPECT_LT(r.mass_change, 1e-13);
    fs::remove_all(dir);
}

TEST(ImpactParticles, ExtraScalarsFollowReorderingAndCheckpoints) {
    using Vec = Eigen::Vector2d;
    ParticleStore<2> p;
    for (int k = 0; k < 5; ++k) p.add(ParticleKind::fluid, 0, Vec(k, 0), Vec::Zero(), 1, 1000);
    p.add_scalar("temperature", "K", 300.0);
    for (int k = 0; k < 5; ++k) p.scalar("temperature")[k] = 300.0 + k;
    p.permute({4, 3, 2, 1, 0});
    EXPECT_EQ(p.scalar("temperature")[0], 304.0);
    EXPECT_EQ(p.id[0], 4);
    const auto cloud = p.to_point_cloud();
    EXPECT_EQ(cloud.field("temperature").values[1], 303.0);
    const auto path = fs::temp_directory_path() / "spsim-impact-extra.h5";
    {
        auto f = h5::File::create(path);
        p.write_h5(f.root().create_group("particles"));
        f.commit();
    }
    ParticleStore<2> q;
    q.read_h5(h5::File::open(path).root().group("particles"));
    EXPECT_EQ(q.scalar("temperature"), p.scalar("temperature"));
    EXPECT_EQ(q.x, p.x);
    fs::remove(path);
}

TEST(ImpactSafety, ParticleThroughAWallIsANumericalError) {
    using Vec = Eigen::Vector2d;
    ParticleStore<2> p;
    p.add(ParticleKind::fluid, 0, Vec(0.5, 0.02), Vec(0, -5), 1.0, 1000.0);
    SolverSetup<2> s;
    s.h = 0.013;
    s.spacing = 0.01;
    s.domain.lo = Vec(0, -0.1);
    s.domain.hi = Vec(1, 1);
    s.wall_regions = {{Vec(0, -0.1), Vec(1, -0.005)}};
    SphMaterial m;
    Solver<2> solver(s, {m}, std::move(p), {});
    solver.initialise();
    try {
        for (int k = 0; k < 1000; ++k) solver.advance();
        FAIL() << "expected a NumericalError";
    } catch (const NumericalError& e) {
        std::printf("%s\n", e.what());
        EXPECT_NE(std::string(e.what()).find("passed through a wall"), std::string::npos);
    }
}

// The pair forces the virial pressure sums (Term::pair_force) are the terms' accelerations
// split by pair: Σ_k F_ik = m_i a_i for every fluid particle, with every pairwise momentum term
// on, on a disordered 2D cloud with random velocities and densities.
TEST(ImpactTerms, PairForcesSumToTheAccelerations) {
    using Vec = Eigen::Vector2d;
    const double dx = 1e-3;
    ParticleStore<2> p;
    test::Uniform11 u(12345);
    for (int a = 0; a < 14; ++a)
        for (int b = 0; b < 14; ++b) {
            const Vec x((a + 0.5 + 0.3 * u()) * dx, (b + 0.5 + 0.3 * u()) * dx);
            const auto kind = b < 3 ? ParticleKind::wall : ParticleKind::fluid;
            const std::size_t i = p.add(kind, 0, x, kind == ParticleKind::fluid ? Vec(u(), u()) : Vec::Zero(),
                                        1000.0 * dx * dx, 1000.0);
            p.rho[i] = 1000.0 * (1 + 0.02 * u());
        }
    SphMaterial m;
    m.name = "test";
    m.sound_speed = 20;
    m.viscosity = 0.05;
    auto doc = config::Document::parse(
        "[s]\ns_fluid_fluid = 1e-4\ns_fluid_wall = 5e-5\nalpha = 0.5\nbeta = 1.0\n", "<pairs>");
    std::vector<std::unique_ptr<Term<2>>> terms;
    for (const char* name : {"tait_eos", "noslip_holmes2011", "pressure", "viscosity_morris1997",
                             "artificial_viscosity_monaghan1992", "tensile_monaghan2000",
                             "surface_tension_tartakovsky2005"})
        terms.push_back(make_term<2>(read_term_settings(*find_term(name), doc.root().table("s", ""))));
    SolverSetup<2> setup;
    setup.spacing = dx;
    setup.h = 1.3 * dx;
    setup.domain.lo = Vec(-5 * dx, -5 * dx);
    setup.domain.hi = Vec(20 * dx, 20 * dx);
    Solver<2> solver(setup, {m}, std::move(p), std::move(terms));
    solver.compute_rates();
    const auto& q = solver.particles();
    const auto& L = solver.pairs();
    double worst = 0, scale = 0;
    for (std::size_t i = 0; i < q.size(); ++i) {
        if (!is_fluid(q.kind[i])) continue;
        Vec f = Vec::Zero();
        for (std::size_t k = L.offset[i]; k < L.offset[i + 1]; ++k) f += solver.pair_force(i, k);
        worst = std::max(worst, (f - q.mass[i] * q.a[i]).norm());
        scale = std::max(scale, (q.mass[i] * q.a[i]).norm());
    }
    std::printf("largest |sum_k F_ik - m_i a_i| / max |m_i a_i| = %.3e\n", worst / scale);
    EXPECT_GT(scale, 0);
    EXPECT_LT(worst / scale, 1e-12);
}

// The virial pressure of the static-drop case (virial_pressure, thesis eq. 3.1) against an
// independent sum: for any pair forces f_ij (on i from j), 4π r³ P_N(r) = B(r) − A(r), where
// A = Σ_{|x_i − c| < r} (x_i − c)·F_i (F_i the net pair force on i) and B = Σ_pairs λ_ij x_ij·f_ij
// with λ_ij the fraction of the segment x_i x_j inside the ball (write x_i − c at a crossing
// point y as (y − c) − (y − x_i), y − x_i along the segment). At rest F_i = 0 and P_N is the
// ball's mean pressure B/(4π r³); here the cloud is disordered and moving, so A ≠ 0 and every
// crossing (one or two per pair, either direction) is checked, on a 3D ball of 8 per diameter.
namespace {
// The virial identity of the two tests below on a disordered, moving ball (3D) or disc (2D) of
// `per_diameter` particles across: |S_D r^D P_N(r) - (B(r) - A(r))| / max |B| over nr spheres
// (S_3 = 4 pi, S_2 = 2 pi), and the largest |P_N| beyond every pair line (`outside_from` dx).
template <int Dim>
std::pair<double, double> virial_identity_error(int per_diameter, double s_ff, std::uint64_t seed,
                                                std::size_t nr, double outside_from) {
    using Vec = Eigen::Matrix<double, Dim, 1>;
    const double dx = 1e-5, half = 0.5 * per_diameter;
    ParticleStore<Dim> p;
    test::Uniform11 u(seed);
    const int cells = per_diameter;
    int idx[3] = {0, 0, 0};
    for (int flat = 0; flat < (Dim == 3 ? cells * cells * cells : cells * cells); ++flat) {
        idx[0] = flat % cells;
        idx[1] = (flat / cells) % cells;
        idx[2] = Dim == 3 ? flat / (cells * cells) : 0;
        Vec x;
        for (int k = 0; k < Dim; ++k) x[k] = (idx[k] - (half - 0.5) + 0.3 * u()) * dx;
        if (x.norm() > half * dx) continue;
        Vec v;
        for (int k = 0; k < Dim; ++k) v[k] = u();
        const std::size_t i = p.add(ParticleKind::fluid, 0, x, v, 1000.0 * std::pow(dx, Dim), 1000.0);
        p.rho[i] = 1000.0 * (1 + 0.02 * u());
    }
    SphMaterial m;
    m.name = "test";
    m.sound_speed = 20;
    m.viscosity = 0.05;
    char text[64];
    std::snprintf(text, sizeof text, "[s]\ns_fluid_fluid = %.17g\n", s_ff);
    auto doc = config::Document::parse(text, "<virial>");
    std::vector<std::unique_ptr<Term<Dim>>> terms;
    for (const char* name :
         {"tait_eos", "pressure", "viscosity_morris1997", "surface_tension_tartakovsky2005"})
        terms.push_back(make_term<Dim>(read_term_settings(*find_term(name), doc.root().table("s", ""))));
    SolverSetup<Dim> setup;
    setup.spacing = dx;
    setup.h = 1.3 * dx;
    setup.domain.lo = Vec::Constant(-(per_diameter + 4) * dx);
    setup.domain.hi = Vec::Constant((per_diameter + 4) * dx);
    Solver<Dim> solver(setup, {m}, std::move(p), std::move(terms));
    solver.compute_rates();
    const auto& q = solver.particles();
    const auto& L = solver.pairs();
    Vec c;
    c[0] = 0.2 * dx;
    c[1] = -0.1 * dx;
    if constexpr (Dim == 3) c[2] = 0.3 * dx;
    const double dr = 0.1 * dx;
    const auto pn = virial_pressure<Dim>(solver, c, dr, nr);
    std::vector<Vec> force(q.size(), Vec::Zero());
    for (std::size_t i = 0; i < q.size(); ++i)
        for (std::size_t k = L.offset[i]; k < L.offset[i + 1]; ++k) force[i] += solver.pair_force(i, k);
    double worst = 0, scale = 0, outside = 0;
    for (std::size_t s = 0; s < nr; ++s) {
        const double r = (s + 0.5) * dr;
        double a = 0, b = 0;
        for (std::size_t i = 0; i < q.size(); ++i) {
            const Vec e = q.x[i] - c;
            if (e.norm() < r) a += e.dot(force[i]);
            for (std::size_t k = L.offset[i]; k < L.offset[i + 1]; ++k) {
                const std::size_t j = L.j[k];
                if (j < i) continue;
                // the part t in [t0, t1] of x_i + t (x_j − x_i), 0 ≤ t ≤ 1, inside the ball
                const Vec d = q.x[j] - q.x[i];
                const double dd = d.squaredNorm(), bb = e.dot(d),
                             disc = bb * bb - dd * (e.squaredNorm() - r * r);
                if (disc <= 0) continue;
                const double t0 = std::max(0.0, (-bb - std::sqrt(disc)) / dd);
                const double t1 = std::min(1.0, (-bb + std::sqrt(disc)) / dd);
                if (t1 > t0) b += (t1 - t0) * (-d).dot(solver.pair_force(i, k));
            }
        }
        const double lhs = (Dim == 3 ? 4 : 2) * constants::pi * std::pow(r, Dim) * pn[s];
        worst = std::max(worst, std::abs(lhs - (b - a)));
        scale = std::max(scale, std::abs(b));
        // beyond every particle and pair line nothing crosses: P_N = 0 there
        if (r > outside_from * dx) outside = std::max(outside, std::abs(pn[s]));
    }
    std::printf("%dD: largest |S r^D P_N - (B - A)| / max |B| = %.3e over %zu radii, %zu particles\n",
                Dim, worst / scale, nr, q.size());
    EXPECT_GT(scale, 0);
    return {worst / scale, outside};
}
}  // namespace

TEST(ImpactCapillary, VirialPressureMatchesTheBallSumOfPairForces) {
    EXPECT_LT(virial_identity_error<3>(8, 1e-7, 2024, 60, 1e9).first, 1e-10);
}

// The virial pressure on circles (virial_pressure<2>, the 2D static drop): thesis eq. 3.1 with
// the circle's length for the sphere's area, P_N(r) = (2π r)^-1 Σ_k f_k·n_k (forces per unit
// depth). At a crossing y_k = c + r n_k of the pair segment x_i x_j, r f·n_k = f·(y_k − c) =
// f·(y_k − x_i) + f·(x_i − c); summing over the crossings of every pair, the first terms add up
// to B = Σ_pairs λ_ij x_ij·f_ij (λ_ij the fraction of the segment inside the disc) and the second
// to −A, A = Σ_{|x_i − c| < r} (x_i − c)·F_i, so 2π r² P_N(r) = B(r) − A(r), the 3D identity
// with 2π r² for 4π r³. At rest (F_i = 0) P_N is B/(2π r²), the disc's mean pressure
// (trace of the stress / 2), which Young-Laplace makes σ/R inside a drop. Checked on a
// disordered, moving disc of 16 per diameter against the direct sums.
TEST(ImpactCapillary, VirialPressureOnCirclesMatchesTheDiscSumOfPairForces) {
    const auto [err, outside] = virial_identity_error<2>(16, 1e-2, 2026, 110, 10);
    EXPECT_LT(err, 1e-10);
    EXPECT_EQ(outside, 0.0);
}

// The Verlet candidates (SolverSetup::neighbour_skin) are a speed setting only: a periodic box
// of fluid with random velocities, stepped with the cells searched every step (skin 0) and with
// a skin, ends in the same bits, and the skin run searched the cells in fewer steps. Periodic
// axes check the minimum-image displacement test.
TEST(ImpactNeighbours, VerletSkinDoesNotChangeTheResults) {
    using Vec = Eigen::Vector2d;
    const double dx = 1e-3;
    const int n = 16;
    auto run = [&](double skin, std::int64_t& searches) {
        ParticleStore<2> p;
        test::Uniform11 u(99);
        for (int a = 0; a < n; ++a)
            for (int b = 0; b < n; ++b)
                p.add(ParticleKind::fluid, 0, Vec((a + 0.5 + 0.2 * u()) * dx, (b + 0.5 + 0.2 * u()) * dx),
                      Vec(0.5 * u(), 0.5 * u()), 1000.0 * dx * dx, 1000.0);
        SphMaterial m;
        m.name = "test";
        m.sound_speed = 20;
        m.viscosity = 1e-3;
        auto doc = config::Document::parse("[s]\n", "<skin>");
        std::vector<std::unique_ptr<Term<2>>> terms;
        for (const char* name : {"tait_eos", "continuity", "pressure", "viscosity_morris1997",
                                 "artificial_viscosity_monaghan1992"})
            terms.push_back(make_term<2>(read_term_settings(*find_term(name), doc.root().table("s", ""))));
        SolverSetup<2> setup;
        setup.spacing = dx;
        setup.h = 1.3 * dx;
        setup.domain.hi = Vec(n * dx, n * dx);
        setup.domain.periodic = {true, true};
        setup.neighbour_skin = skin;
        setup.reorder_interval = 40;
        Solver<2> solver(setup, {m}, std::move(p), std::move(terms));
        solver.initialise();
        for (int s = 0; s < 120; ++s) solver.advance();
        searches = solver.candidate_searches();
        return solver.particles();
    };
    std::int64_t every = 0, verlet = 0;
    const ParticleStore<2> a = run(0.0, every);
    const ParticleStore<2> b = run(0.3, verlet);
    std::printf("cell searches in 120 steps: %lld without skin, %lld with skin 0.3\n",
                static_cast<long long>(every), static_cast<long long>(verlet));
    EXPECT_EQ(every, 121);  // initialise + every step
    EXPECT_LT(verlet, every / 3);
    ASSERT_EQ(a.size(), b.size());
    std::size_t diff = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        diff += (a.x[i] != b.x[i]) + (a.v[i] != b.v[i]) + (a.rho[i] != b.rho[i]);
    EXPECT_EQ(diff, 0u);
}

// The pair search evaluates the kernel a row at a time (two pairs per instruction for the
// Wendland C2 kernel); every value must have the bits of the scalar w_and_f, for every kernel,
// including r = 0, the support edge and distances just inside it.
TEST(ImpactKernels, RowEvaluationHasTheBitsOfTheScalarOne) {
    auto check = [](auto dim) {
        constexpr int Dim = decltype(dim)::value;
        for (KernelType type : {KernelType::cubic_spline, KernelType::wendland_c2,
                                KernelType::johnson_quadratic, KernelType::quintic_spline}) {
            const Kernel<Dim> k(type, 1.3e-6);
            const double s = k.support();
            std::vector<double> r2;
            for (int n = 0; n <= 1000; ++n) r2.push_back(s * s * n / 1000.0);
            r2.push_back(std::nextafter(s * s, 0.0));
            r2.push_back(0.0);
            r2.push_back(1e-30);
            std::vector<double> r = r2, w(r.size()), f(r.size());
            k.dispatch([&](auto t) {
                k.template w_and_f_row<decltype(t)::value>(r.data(), w.data(), f.data(), r.size());
                return 0;
            });
            std::size_t diff = 0;
            for (std::size_t n = 0; n < r.size(); ++n) {
                double ws = 0, fs = 0;
                const double rs = std::sqrt(r2[n]);
                k.w_and_f(rs, ws, fs);
                diff += std::memcmp(&rs, &r[n], sizeof(double)) != 0;
                diff += std::memcmp(&ws, &w[n], sizeof(double)) != 0;
                diff += std::memcmp(&fs, &f[n], sizeof(double)) != 0;
            }
            EXPECT_EQ(diff, 0u) << Dim << "D kernel " << static_cast<int>(type);
        }
    };
    check(std::integral_constant<int, 2>{});
    check(std::integral_constant<int, 3>{});
}

namespace {
// Asks for every wall-wall pair (as the substrate's heat conduction does) and does nothing else.
class AllWallPairsHook final : public StepHook<2> {
public:
    [[nodiscard]] bool needs_boundary_pairs() const override { return true; }
    void end_of_step(StepContext<2>&, double) override {}
};
}  // namespace

TEST(ImpactSolver, WallRowsAwayFromFluidChangeNothing) {
    // With the Holmes no-slip walls, a wall particle with no fluid candidate gets an empty row
    // (CellList::candidates, near_fluid_for); its state ratio is 1 and its sums are zero either
    // way. A hook that asks for every wall-wall pair brings those rows back: the drop must step
    // bit for bit alike, with fewer pairs without the hook.
    const ImpactConfig c = drop_bench_config(2);
    Scene<2> sa = build_scene<2>(c), sb = build_scene<2>(c);
    Solver<2> a = make_solver<2>(c, sa), b = make_solver<2>(c, sb);
    AllWallPairsHook hook;
    b.set_hook(&hook);
    a.initialise();
    b.initialise();
    for (int s = 0; s < 120; ++s) {
        a.advance();
        b.advance();
    }
    EXPECT_LT(a.pairs().pairs(), b.pairs().pairs());
    // the drop is on the plate: walls with fluid neighbours (and so whole rows) exist
    std::size_t wall_rows = 0;
    for (std::size_t i = 0; i < a.particles().size(); ++i)
        wall_rows += !is_fluid(a.particles().kind[i]) &&
                     a.pairs().offset[i + 1] > a.pairs().offset[i];
    EXPECT_GT(wall_rows, 0u);
    std::printf("pairs with walls next to fluid only %zu (%zu wall rows), with every wall pair %zu\n",
                a.pairs().pairs(), wall_rows, b.pairs().pairs());
    ASSERT_EQ(a.particles().size(), b.particles().size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < a.particles().size(); ++i)
        differ += a.particles().x[i] != b.particles().x[i] ||
                  a.particles().v[i] != b.particles().v[i] ||
                  a.particles().rho[i] != b.particles().rho[i];
    EXPECT_EQ(differ, 0u);
}
