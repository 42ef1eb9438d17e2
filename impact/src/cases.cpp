#include "spsim/impact/cases.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <random>
#include <sstream>

#include "spsim/core/constants.hpp"
#include "spsim/core/errors.hpp"
#include "spsim/core/files.hpp"
#include "spsim/core/log.hpp"
#include "spsim/core/materials.hpp"
#include "spsim/core/plot.hpp"
#include "spsim/impact/kernels.hpp"
#include "spsim/impact/solver.hpp"
#include "spsim/impact/stage.hpp"
#include "scene.hpp"

namespace spsim::impact {

namespace {

// ---- kernels -----------------------------------------------------------------------------

struct KernelFigures {
    double integral_error = 0;   // |Σ W ΔV − 1|
    double gradient_sum = 0;     // |Σ ∇W ΔV| · h (dimensionless)
    double derivative_error = 0; // max |dW/dr − FD| / max|dW/dr|
};

template <int Dim>
KernelFigures kernel_figures(KernelType type) {
    const double h = 1.0;
    const Kernel<Dim> k(type, h);
    // lattice points per h; the Johnson kernel's gradient jumps at r = 0, so its shifted-lattice
    // gradient sum converges only at first order in the lattice spacing
    const int per_h = Dim == 1 ? 400 : Dim == 2 ? 40 : 10;
    const double d = h / per_h;
    const int half = static_cast<int>(std::ceil(k.support() / d)) + 1;
    // a lattice shifted off the kernel centre, so the gradient sum is not zero by symmetry
    const double shift[3] = {0.31, 0.17, 0.43};
    double integral = 0;
    Eigen::Matrix<double, Dim, 1> grad = Eigen::Matrix<double, Dim, 1>::Zero();
    std::array<int, Dim> idx{};
    idx.fill(-half);
    while (true) {
        Eigen::Matrix<double, Dim, 1> x;
        for (int a = 0; a < Dim; ++a) x[a] = (idx[a] + shift[a]) * d;
        const double r = x.norm();
        integral += k.w(r);
        if (r > 0) grad += k.dw(r) / r * x;
        int a = 0;
        while (a < Dim && ++idx[a] > half) idx[a++] = -half;
        if (a == Dim) break;
    }
    const double dv = std::pow(d, Dim);
    KernelFigures f;
    f.integral_error = std::abs(integral * dv - 1.0);
    f.gradient_sum = grad.norm() * dv * h;
    double dmax = 0, emax = 0;
    for (int s = 1; s < 300; ++s) {
        const double r = k.support() * s / 300.0;
        const double e = 1e-6 * h;
        const double fd = (k.w(r + e) - k.w(r - e)) / (2 * e);
        dmax = std::max(dmax, std::abs(k.dw(r)));
        emax = std::max(emax, std::abs(k.dw(r) - fd));
    }
    f.derivative_error = emax / dmax;
    return f;
}

// ---- dam break ---------------------------------------------------------------------------

struct Curve {
    std::vector<double> t, y;
};

Curve read_reference(const std::string& file) {
    const auto path = data_dir() / "impact" / file;
    std::istringstream in(read_text(path));
    Curve c;
    std::string line;
    bool header = false;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        if (!header) {
            header = true;
            continue;
        }
        const auto comma = line.find(',');
        if (comma == std::string::npos)
            throw IoError(path.string(), "two comma-separated numbers per row", line);
        c.t.push_back(std::stod(line.substr(0, comma)));
        c.y.push_back(std::stod(line.substr(comma + 1)));
    }
    return c;
}

double interpolate(const std::vector<ProbeSample>& s, double t, bool front) {
    for (std::size_t k = 1; k < s.size(); ++k)
        if (s[k].time >= t) {
            const double w = (t - s[k - 1].time) / (s[k].time - s[k - 1].time);
            const double a = front ? s[k - 1].a : s[k - 1].b;
            const double b = front ? s[k].a : s[k].b;
            return a + w * (b - a);
        }
    return front ? s.back().a : s.back().b;
}

//! Largest relative error of the SPH surge front against Martin & Moyce's (T <= 3), with the
//! experiment's time origin shifted by `shift` (nondimensional); rows of a markdown table into
//! `table` if given.
double front_error(const Curve& front, const std::vector<ProbeSample>& probe, double a,
                   double shift, std::ostringstream* table) {
    const double g = constants::standard_gravity;
    double worst = 0;
    for (std::size_t k = 0; k < front.t.size(); ++k) {
        if (front.t[k] > 3.0) continue;
        const double t = (front.t[k] - shift) / std::sqrt(2 * g / a);
        const double z = interpolate(probe, std::max(t, 0.0), true) / a;
        const double e = std::abs(z - front.y[k]) / front.y[k];
        worst = std::max(worst, e);
        if (table)
            *table << "| " << front.t[k] << " | " << front.y[k] << " | " << z << " | " << e
                   << " |\n";
    }
    return worst;
}

//! The time origin shift dT in [0, 0.3] (steps of 0.005) that fits the front best, and that
//! error.
std::pair<double, double> best_front_shift(const Curve& front,
                                           const std::vector<ProbeSample>& probe, double a) {
    double best_shift = 0, best = front_error(front, probe, a, 0, nullptr);
    for (int k = 1; k <= 60; ++k) {
        const double e = front_error(front, probe, a, 0.005 * k, nullptr);
        if (e < best) {
            best = e;
            best_shift = 0.005 * k;
        }
    }
    return {best_shift, best};
}

//! The validation scene data/impact/dam_break_2d.toml at `resolution` particles across.
ImpactConfig dam_break_config(int resolution) {
    auto doc = config::Document::load_file((data_dir() / "impact" / "dam_break_2d.toml").string());
    auto root = doc.root();
    ImpactConfig c = ImpactConfig::read(root.table("impact", ""));
    root.finish();
    c.resolution = resolution;
    return c;
}

// What the SPH benchmarks time: the stepping loop alone, advance() from step 0 to the last step,
// as run_impact steps it (the bench cases write no particles, diagnostics or checkpoints inside
// the loop). Not timed: building the scene and the solver, the initial rates (initialise()) and
// writing output, which are done once per run whatever its length.
struct LoopTiming {
    double wall_s = 0;  // [s]
    double cpu_s = 0;   // process CPU time, all threads [s]
    std::int64_t steps = 0;
    std::size_t particles = 0, fluid_particles = 0;
    double pair_entries = 0;  // pair-list entries summed over the steps (each pair twice)
    std::int64_t searches = 0;  // cell searches for neighbour candidates in the loop
    PhaseTimes phases;          // wall time of the loop by phase [s]
};

template <int Dim>
LoopTiming time_stepping_loop(const ImpactConfig& c) {
    Scene<Dim> scene = build_scene<Dim>(c);
    Solver<Dim> solver = make_solver<Dim>(c, scene);
    solver.initialise();
    const double end_time = c.end_time > 0 ? c.end_time : scene.end_time;
    LoopTiming t;
    const std::int64_t searches0 = solver.candidate_searches();
    const PhaseTimes phases0 = solver.phase_times();
    const std::clock_t cpu0 = std::clock();
    const auto wall0 = std::chrono::steady_clock::now();
    while (solver.time() < end_time * (1 - 1e-12) &&
           (c.max_steps == 0 || solver.step() < c.max_steps)) {
        solver.advance();
        t.pair_entries += static_cast<double>(solver.pairs().pairs());
    }
    t.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    t.cpu_s = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
    t.steps = solver.step();
    t.searches = solver.candidate_searches() - searches0;
    const PhaseTimes& p1 = solver.phase_times();
    t.phases = {p1.reorder - phases0.reorder, p1.drift - phases0.drift,
                p1.search - phases0.search,   p1.pairs - phases0.pairs,
                p1.prepare - phases0.prepare, p1.rates - phases0.rates};
    t.particles = solver.particles().size();
    for (std::size_t i = 0; i < t.particles; ++i)
        if (is_fluid(solver.particles().kind[i])) ++t.fluid_particles;
    return t;
}

// Times the stepping loop of one configuration `repeats` times and reports the median cost per
// particle-step, with the cost per pair-list entry in the variant text.
std::vector<BenchResult> timed_sph_run(const std::string& name, const ImpactConfig& c, int threads,
                                       int repeats) {
    auto one_run = [&c] {
        return c.dimension == 2 ? time_stepping_loop<2>(c) : time_stepping_loop<3>(c);
    };
    std::vector<LoopTiming> runs;
    // With several threads, each run is paired with a one-thread run just before it: the
    // speed-up of a pair is measured under the same machine load, so the median of the pairs'
    // ratios is steadier on a shared machine than the ratio of two medians taken minutes apart.
    std::vector<double> speedups;
    for (int k = 0; k < std::max(1, repeats); ++k) {
        double one = 0;
        if (threads > 1) {
            omp_set_num_threads(1);
            one = one_run().wall_s;
            omp_set_num_threads(threads);
        }
        runs.push_back(one_run());
        if (threads > 1) speedups.push_back(one / runs.back().wall_s);
    }
    std::sort(runs.begin(), runs.end(),
              [](const LoopTiming& a, const LoopTiming& b) { return a.wall_s < b.wall_s; });
    const std::size_t m = runs.size();
    auto median = [m](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return m % 2 ? v[m / 2] : 0.5 * (v[m / 2 - 1] + v[m / 2]);
    };
    std::vector<double> wall_s, cpu_s;
    for (const LoopTiming& t : runs) {
        wall_s.push_back(t.wall_s);
        cpu_s.push_back(t.cpu_s);
    }
    const LoopTiming& r = runs[m / 2];
    BenchResult b;
    b.bench = name;
    b.threads = threads;
    b.repeats = static_cast<int>(m);
    b.wall_s = median(wall_s);
    b.item = "particle-step";
    b.items = static_cast<double>(r.particles) * static_cast<double>(r.steps);
    b.us_per_item = 1e6 * b.wall_s / b.items;
    std::ostringstream v;
    v.precision(4);
    v << r.fluid_particles << " fluid + " << (r.particles - r.fluid_particles)
      << " wall particles, " << r.steps << " steps, "
      << r.pair_entries / (static_cast<double>(r.steps) * r.particles)
      << " neighbours/particle; " << 1e9 * b.wall_s / r.pair_entries
      << " ns per pair-list entry (each pair counted from both sides)";
    if (!speedups.empty()) {
        std::sort(speedups.begin(), speedups.end());
        v << "; speed-up over 1 thread in back-to-back pairs: median " << median(speedups)
          << " (" << speedups.front() << " - " << speedups.back() << ")";
    }
    b.variant = v.str();
    // CPU time too: on a loaded machine the wall time says little (the least CPU time of the
    // runs is the steadiest figure there)
    const double cpu_min = *std::min_element(cpu_s.begin(), cpu_s.end());
    std::ostringstream cpu;
    cpu.precision(4);
    cpu << name << ", " << threads << " thread(s): stepping loop " << b.wall_s
        << " s wall (median), CPU time (all threads) " << median(cpu_s)
        << " s median, " << cpu_min << " s least = " << 1e6 * cpu_min / b.items
        << " us CPU per particle-step; " << r.searches << " candidate searches in "
        << r.steps << " steps; phases of the median run, wall s: reorder " << r.phases.reorder
        << ", drift " << r.phases.drift << ", search " << r.phases.search << ", pairs "
        << r.phases.pairs << ", prepare " << r.phases.prepare << ", rates " << r.phases.rates;
    log_info(cpu.str());
    return {b};
}

std::vector<BenchResult> bench_dam_break(int threads, int repeats) {
    omp_set_num_threads(threads);
    // the PySPH dam_break_2d case: 1 m x 2 m water column in a 4 m tank, Δx = 0.03 m,
    // h = 1.3 Δx, c = 10 sqrt(2 g H)
    ImpactConfig c = dam_break_config(33);
    c.column_width = 1.0;
    c.column_height = 2.0;
    c.tank_length = 4.0;
    // 2000 steps (0.3 s of flow, ~1 s of wall time on one thread): a 0.2 s loop was short
    // enough for the host's scheduling noise to move the two-thread figure by up to 1.8x
    c.max_steps = 2000;
    c.end_time = 10.0;
    c.diagnostics_interval = 1000;
    return timed_sph_run("sph-dambreak-2d", c, threads, repeats);
}

std::vector<BenchResult> bench_drop_3d(int threads, int repeats) {
    omp_set_num_threads(threads);
    ImpactConfig c = drop_bench_config(3);
    c.max_steps = 200;  // ~1 s of wall time on one thread (see bench_dam_break)
    c.diagnostics_interval = 1000;
    return timed_sph_run("sph-drop-3d", c, threads, repeats);
}

// Folder for the benchmark plots: $SPSIM_BENCH_PLOTS, else docs/ when run from the repository
// root (where the benchmarks are run for docs/benchmarks.md), else the current folder.
std::filesystem::path bench_plot_dir() {
    if (const char* d = std::getenv("SPSIM_BENCH_PLOTS"); d && *d) return d;
    if (std::filesystem::exists("docs/benchmarks.md")) return "docs";
    return ".";
}

std::vector<BenchResult> bench_dam_break_convergence(int threads, int repeats) {
    // Run time against error: the validation dam break (data/impact/dam_break_2d.toml, Martin &
    // Moyce 1952, n^2 = 2) at four spacings a/N; error = the validation's front error (T <= 3,
    // experiment's time origin fitted). One run per spacing whatever `repeats` says: the finest
    // takes half a minute. Also drawn as sph-dambreak-convergence-<threads>t.png.
    (void)repeats;
    omp_set_num_threads(threads);
    const Curve front = read_reference("martin_moyce_1952_front.csv");
    std::vector<BenchResult> rows;
    plot::Series fitted{"FRONT ERROR, TIME ORIGIN FITTED", {}, {}, plot::palette(0)};
    plot::Series published{"FRONT ERROR, AS PUBLISHED", {}, {}, plot::palette(1)};
    for (const int n : {10, 20, 30, 40}) {
        const ImpactConfig c = dam_break_config(n);
        const auto dir = std::filesystem::temp_directory_path() /
                         ("spsim-bench-dambreak-" + std::to_string(n));
        ImpactResult r;
        BenchResult b;
        b.wall_s = median_wall_time(1, [&] { r = run_impact(c, 1, dir); });
        std::filesystem::remove_all(dir);
        const double a = c.column_width;
        const double raw = front_error(front, r.probe, a, 0, nullptr);
        const auto [shift, err] = best_front_shift(front, r.probe, a);
        b.bench = "sph-dambreak-convergence";
        b.threads = threads;
        b.repeats = 1;
        b.item = "particle-step";
        b.items = static_cast<double>(r.particles) * static_cast<double>(r.steps);
        b.us_per_item = 1e6 * b.wall_s / b.items;
        b.error = err;
        std::ostringstream v;
        v << "dx = a/" << n << " = " << a / n << " m: " << r.fluid_particles << " fluid + "
          << (r.particles - r.fluid_particles) << " wall particles, " << r.steps
          << " steps; front error " << err << " (dT = " << shift << "), as published " << raw;
        b.variant = v.str();
        rows.push_back(b);
        fitted.x.push_back(b.wall_s);
        fitted.y.push_back(err);
        published.x.push_back(b.wall_s);
        published.y.push_back(raw);
    }
    plot::ChartOptions o;
    o.log_x = true;
    const auto png =
        bench_plot_dir() / ("sph-dambreak-convergence-" + std::to_string(threads) + "t.png");
    plot::chart(png,
                "DAM BREAK, DX = A/10 ... A/40 (" + std::to_string(threads) + " THREADS)",
                "WALL TIME [S]", "LARGEST RELATIVE FRONT ERROR, T <= 3", {fitted, published}, o);
    log_info("sph-dambreak-convergence: wrote " + png.string());
    return rows;
}

}  // namespace

ValidationResult validate_kernels() {
    ValidationResult r;
    r.metric = "largest kernel error (integral - 1, gradient sum, dW/dr vs finite differences)";
    std::ostringstream d;
    d << "| kernel | dim | |sum W dV - 1| | |sum grad W dV| h | dW/dr FD error |\n"
         "|---|---|---|---|---|\n";
    double worst = 0;
    for (std::size_t k = 0; k < kernel_names().size(); ++k) {
        const auto type = static_cast<KernelType>(k);
        const KernelFigures f[3] = {kernel_figures<1>(type), kernel_figures<2>(type),
                                    kernel_figures<3>(type)};
        for (int dim = 0; dim < 3; ++dim) {
            d << "| " << kernel_names()[k] << " | " << dim + 1 << " | " << f[dim].integral_error
              << " | " << f[dim].gradient_sum << " | " << f[dim].derivative_error << " |\n";
            worst = std::max({worst, f[dim].integral_error, f[dim].gradient_sum,
                              f[dim].derivative_error});
        }
    }
    r.value = worst;
    r.reference = 0;
    r.error = worst;
    r.tolerance = 2e-3;
    r.passed = r.error <= r.tolerance;
    r.details = d.str();
    return r;
}

namespace {
template <int Dim>
double pair_momentum_residual(double& scale) {
    using Vec = Eigen::Matrix<double, Dim, 1>;
    const double dx = 1e-3;
    const int n = Dim == 2 ? 20 : 9;
    ParticleStore<Dim> p;
    std::mt19937_64 gen(7);
    std::uniform_real_distribution<double> u(-1, 1);
    Domain<Dim> dom;
    dom.lo = Vec::Zero();
    dom.hi = Vec::Constant(n * dx);
    dom.periodic.fill(true);
    std::array<int, Dim> idx{};
    while (true) {
        Vec x, v;
        for (int a = 0; a < Dim; ++a) {
            x[a] = (idx[a] + 0.5 + 0.3 * u(gen)) * dx;
            v[a] = u(gen);
        }
        const std::size_t i = p.add(ParticleKind::fluid, 0, x, v,
                                    1000.0 * std::pow(dx, Dim) * (1 + 0.2 * u(gen)), 1000.0);
        p.rho[i] = 1000.0 * (1 + 0.02 * u(gen));
        int a = 0;
        while (a < Dim && ++idx[a] >= n) idx[a++] = 0;
        if (a == Dim) break;
    }
    SphMaterial m;
    m.name = "test";
    m.sound_speed = 20;
    m.viscosity = 0.05;
    std::vector<std::unique_ptr<Term<Dim>>> terms;
    auto doc = config::Document::parse(
        "[s]\ns_fluid_fluid = 1e-4\nalpha = 0.5\nbeta = 1.0\n", "<pair-momentum>");
    for (const char* name : {"tait_eos", "continuity", "pressure", "viscosity_morris1997",
                             "artificial_viscosity_monaghan1992", "tensile_monaghan2000",
                             "surface_tension_tartakovsky2005"}) {
        TermSettings s = read_term_settings(*find_term(name), doc.root().table("s", ""));
        terms.push_back(make_term<Dim>(s));
    }
    SolverSetup<Dim> setup;
    setup.kernel = KernelType::wendland_c2;
    setup.spacing = dx;
    setup.h = 1.3 * dx;
    setup.domain = dom;
    Solver<Dim> solver(setup, {m}, std::move(p), std::move(terms));
    solver.compute_rates();
    const auto& q = solver.particles();
    Vec sum = Vec::Zero();
    scale = 0;
    for (std::size_t i = 0; i < q.size(); ++i) {
        sum += q.mass[i] * q.a[i];
        scale += q.mass[i] * q.a[i].norm();
    }
    return sum.norm();
}
}  // namespace

ValidationResult validate_pair_momentum() {
    double s2 = 0, s3 = 0;
    const double r2 = pair_momentum_residual<2>(s2);
    const double r3 = pair_momentum_residual<3>(s3);
    ValidationResult r;
    r.metric = "|sum_i m_i a_i| / sum_i |m_i a_i| (pressure, viscosity, artificial viscosity, "
               "tensile correction, surface tension)";
    r.value = std::max(r2 / s2, r3 / s3);
    r.reference = 0;
    r.error = r.value;
    r.tolerance = 1e-12;
    r.passed = r.error <= r.tolerance;
    std::ostringstream d;
    d << "2D: " << r2 / s2 << "\n3D: " << r3 / s3 << "\n";
    r.details = d.str();
    return r;
}

ValidationResult validate_dam_break(int resolution) {
    const ImpactConfig c = dam_break_config(resolution);
    const auto dir = std::filesystem::temp_directory_path() /
                     ("spsim-dambreak-" + std::to_string(resolution));
    const ImpactResult res = run_impact(c, 1, dir);
    const double a = c.column_width, g = constants::standard_gravity;
    const Curve front = read_reference("martin_moyce_1952_front.csv");
    const Curve height = read_reference("martin_moyce_1952_height.csv");
    std::ostringstream d;
    d << "resolution " << resolution << " (" << res.fluid_particles << " fluid particles), "
      << res.steps << " steps, " << res.wall_s << " s wall, max density error "
      << res.max_density_error << ", mass change " << res.mass_change << "\n";
    // Front. SPH fronts of dam breaks generally run ahead of the measured ones (e.g. Jonsson et
    // al., Engineering 7 (2015) 248, doi:10.4236/eng.2015.75022); here the computed front has
    // the measured speed from T ≈ 2 on but leads by a nearly constant time, as a late start of
    // the experiment (the partition is lifted in a finite time) would give. The front is
    // therefore compared twice: as published (reported) and with the experiment's time origin
    // shifted by the ΔT in [0, 0.3] that fits best (reported with ΔT, and asserted).
    auto front_error = [&](double shift, std::ostringstream* table) {
        return impact::front_error(front, res.probe, a, shift, table);
    };
    const double raw_front = front_error(0, nullptr);
    const auto [best_shift, best] = best_front_shift(front, res.probe, a);
    d << "front as published (T = t sqrt(2g/a)):\n| T | Z (M&M) | Z (SPH) | rel. error |\n"
         "|---|---|---|---|\n";
    front_error(0, &d);
    d << "front with the experiment's time origin shifted by dT = " << best_shift << ":\n"
      << "| T | Z (M&M) | Z (SPH at T - dT) | rel. error |\n|---|---|---|---|\n";
    front_error(best_shift, &d);
    double worst_height = 0;
    d << "| tau | H (M&M) | H (SPH) | rel. error |\n|---|---|---|---|\n";
    for (std::size_t k = 0; k < height.t.size(); ++k) {
        if (height.t[k] > 3.0) continue;
        const double t = height.t[k] / std::sqrt(g / a);
        const double hh = interpolate(res.probe, t, false) / (2 * a);
        const double e = std::abs(hh - height.y[k]) / height.y[k];
        worst_height = std::max(worst_height, e);
        d << "| " << height.t[k] << " | " << height.y[k] << " | " << hh << " | " << e << " |\n";
    }
    d << "largest front error as published " << raw_front << "; with dT = " << best_shift
      << ": " << best << "; largest column-height error " << worst_height << "\n";
    const double worst_front = best;
    ValidationResult r;
    // The picture: the front as published, the SPH front and the SPH front at T - dT.
    plot::Series measured{"Martin & Moyce 1952", front.t, front.y, plot::palette(1), false, true};
    plot::Series sph{"SPH", {}, {}, plot::palette(0), true, false};
    plot::Series shifted{"SPH, experiment's origin shifted by dT", {}, {}, plot::palette(2), true,
                         false};
    for (int k = 0; k <= 60; ++k) {
        const double big_t = 3.0 * k / 60;
        sph.x.push_back(big_t);
        sph.y.push_back(interpolate(res.probe, big_t / std::sqrt(2 * g / a), true) / a);
        shifted.x.push_back(big_t);
        shifted.y.push_back(
            interpolate(res.probe, std::max(big_t - best_shift, 0.0) / std::sqrt(2 * g / a), true) /
            a);
    }
    r.plot = {"dam break: surge front", "T = t sqrt(2g/a)", "Z = front position / a",
              {measured, sph, shifted}, {}};
    r.metric = "largest relative error of front position (T <= 3, experiment's time origin "
               "fitted, dT in [0, 0.3]) and column height (tau <= 3, as published)";
    r.value = std::max(worst_front, worst_height);
    r.reference = 0;
    r.error = r.value;
    r.tolerance = 0.10;
    r.passed = r.error <= r.tolerance && res.mass_change < 1e-12;
    r.details = d.str();
    std::filesystem::remove_all(dir);
    return r;
}

ValidationResult validate_poiseuille() {
    auto doc = config::Document::load_file((data_dir() / "impact" / "poiseuille_2d.toml").string());
    auto root = doc.root();
    const ImpactConfig c = ImpactConfig::read(root.table("impact", ""));
    root.finish();
    const auto dir = std::filesystem::temp_directory_path() / "spsim-poiseuille";
    const ImpactResult res = run_impact(c, 1, dir);
    std::filesystem::remove_all(dir);
    ValidationResult r;
    r.metric = "largest |u_x - F y (W - y)/(2 nu)| / u_max over the fluid particles";
    r.value = res.profile_error;
    r.reference = 0;
    r.error = res.profile_error;
    r.tolerance = 0.03;
    r.passed = r.error <= r.tolerance;
    std::ostringstream d;
    d << res.fluid_particles << " fluid particles, " << res.steps << " steps to t = " << res.time
      << " s; max |v| " << res.last.max_speed << " m/s against u_max = 2.5e-05 m/s\n";
    r.details = d.str();
    return r;
}

ImpactConfig drop_bench_config(int dimension) {
    ImpactConfig c;
    c.scene = "drop";
    c.dimension = dimension;
    c.resolution = 16;
    c.diameter = 4e-6;
    c.velocity = 50.0;
    c.material = "water";
    c.plate_width_ratio = 2.5;
    c.write_particles = false;
    c.terms = {"tait_eos", "noslip_holmes2011", "continuity", "pressure", "viscosity_morris1997",
               "artificial_viscosity_monaghan1992", "tensile_monaghan2000", "wall_repulsion_lj"};
    auto doc = config::Document::empty();
    for (const auto& info : term_registry())
        if (std::find(c.terms.begin(), c.terms.end(), info.name) != c.terms.end())
            c.term_settings.push_back(read_term_settings(info, doc.root().table("t", "")));
    return c;
}

void register_cases(CaseRegistry& registry) {
    registry.add(ValidationCase{
        "sph-kernels", "impact",
        "SPH kernels (cubic, Wendland C2, Johnson quadratic, quintic) in 1D/2D/3D: unit "
        "integral, zero gradient sum, analytic derivative",
        "analytic: normalisation of each kernel; thesis table 3.1", validate_kernels});
    registry.add(ValidationCase{
        "sph-pair-momentum", "impact",
        "momentum conserved pair by pair with all pairwise terms on (2D and 3D)",
        "analytic: antisymmetric pair forces sum to zero", validate_pair_momentum});
    registry.add(ValidationCase{
        "sph-dambreak-2d", "impact",
        "2D dam break (n^2 = 2), 30 particles across the column: front and column height",
        "J.C. Martin & W.J. Moyce, Phil. Trans. R. Soc. A 244 (1952) 312, tables 2 and 6 "
        "(data/impact/martin_moyce_1952_*.csv)",
        [] { return validate_dam_break(30); }});
    registry.add(ValidationCase{
        "sph-poiseuille-2d", "impact",
        "plane Poiseuille flow between Holmes no-slip walls (thesis eqs. 2.22-2.24)",
        "analytic profile u = F y (W - y)/(2 nu); set-up of Morris, Fox & Zhu, J. Comput. Phys. "
        "136 (1997) 214, section 4.1",
        validate_poiseuille});
    registry.add(ValidationCase{
        "sph-static-drop-3d", "impact",
        "static 3D drop, 3 radii x 3 resolutions (16-24 per diameter): pressure jump by the virial (thesis eq. 3.1) "
        "after calibrating S_ff once, dp R = 2 sigma within 5 %",
        "Young-Laplace dp = 2 sigma/R; virial pressure of Thompson et al., J. Chem. Phys. 81 "
        "(1984) 530 (thesis eq. 3.1, figures 3.2-3.5)",
        [] { return validate_static_drop(true); },
        true});
    registry.add(ValidationCase{
        "sph-static-drop-2d", "impact",
        "static 2D drop, 3 radii x 3 resolutions (20, 40, 80 per diameter): pressure jump by the "
        "virial (thesis eq. 3.1 on circles) after calibrating S_ff once, dp R = sigma within 5 %",
        "Young-Laplace dp = sigma/R (2D); virial pressure of Thompson et al., J. Chem. Phys. 81 "
        "(1984) 530 (thesis eq. 3.1, figures 3.2-3.5)",
        [] { return validate_static_drop_2d(true); },
        true});
    registry.add(ValidationCase{
        "sph-contact-angle-2d", "impact",
        "2D water drops left on a wall as squares, two fluid-wall S_ij: contact angles near 80 "
        "and 160 degrees (circle fitted to the time-averaged surface)",
        "thesis section 3.1, figure 3.6 (80 and 160 degrees); Tartakovsky & Meakin, Phys. Rev. E "
        "72 (2005) 026301",
        validate_contact_angle,
        true});
    registry.add(BenchCase{"sph-dambreak-2d",
                           "2D dam break as PySPH dam_break_2d (1 m x 2 m column, 4 m tank, "
                           "dx = 1/33 m, PySPH 0.03 m), 2000 steps. Timed: the stepping loop "
                           "only (scene set-up, initial rates and output not timed); the variant "
                           "gives the cost per pair-list entry too",
                           bench_dam_break});
    registry.add(BenchCase{"sph-dambreak-convergence",
                           "run time against error: the validation dam break at dx = a/10, "
                           "a/20, a/30, a/40, front error against Martin & Moyce (1952)",
                           bench_dam_break_convergence});
    registry.add(BenchCase{"sph-drop-3d",
                           "3D water drop, 16 particles across, 50 m/s onto a plate, 200 steps. "
                           "Timed: the stepping loop only (scene set-up, initial rates and "
                           "output not timed); the variant gives the cost per pair-list entry "
                           "too",
                           bench_drop_3d});
}

}  // namespace spsim::impact
