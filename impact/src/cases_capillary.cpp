// Capillary validation cases of the SPH flow solver (thesis §3.1, figures 3.1-3.6): the pressure
// jump of a static drop by the virial route (thesis eq. 3.1), and the contact angle of a drop on
// a wall. The solver is stepped here (make_solver), so the pair forces of the last rate
// evaluation are at hand for the virial.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

#include <Eigen/Cholesky>

#include "scene.hpp"
#include "spsim/core/constants.hpp"
#include "spsim/core/errors.hpp"
#include "spsim/core/materials.hpp"
#include "spsim/core/rng.hpp"
#include "spsim/impact/cases.hpp"

namespace spsim::impact {

namespace {

ImpactConfig load_impact_scene(const std::string& file) {
    auto doc = config::Document::load_file((data_dir() / "impact" / file).string());
    auto root = doc.root();
    ImpactConfig c = ImpactConfig::read(root.table("impact", ""));
    root.finish();
    return c;
}

TermSettings& term_of(ImpactConfig& c, const std::string& name) {
    for (auto& t : c.term_settings)
        if (t.name == name) return t;
    throw ConfigError("", 0, "impact.terms", name, "the validation scene must enable this term");
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

template <int Dim>
Eigen::Matrix<double, Dim, 1> fluid_centroid(const ParticleStore<Dim>& p) {
    Eigen::Matrix<double, Dim, 1> c = Eigen::Matrix<double, Dim, 1>::Zero();
    double m = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        if (is_fluid(p.kind[i])) {
            c += p.mass[i] * p.x[i];
            m += p.mass[i];
        }
    return c / m;
}

}  // namespace

//! Normal pressure on spheres (circles in 2D) of radii r_q = (q + 1/2) dr, q < m, about `c` by the virial route of
//! molecular dynamics (thesis eq. 3.1; Thompson, Gubbins, Walton, Chantry & Rowlinson,
//! J. Chem. Phys. 81 (1984) 530): P_N(r) = S(r)^-1 Σ_k f_k·n, summed over every crossing k of
//! a pair's line of centres with the sphere, f_k the pair force the inner particle exerts on the
//! outer one (positive when repulsive), S = 4πr² (2πr per unit depth in 2D). All pair forces of
//! the active terms count (pressure gradient and cohesion; the viscous ones vanish at rest), so
//! P_N is uniform inside a drop at rest and 0 outside; its interior value is the pressure jump.
template <int Dim>
std::vector<double> virial_pressure(const Solver<Dim>& s, const Eigen::Matrix<double, Dim, 1>& c,
                                    double dr, std::size_t m) {
    using Vec = Eigen::Matrix<double, Dim, 1>;
    const auto& P = s.particles();
    const auto& L = s.pairs();
    const std::size_t n = P.size();
    std::vector<double> sum(m, 0.0);
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t k = L.offset[i]; k < L.offset[i + 1]; ++k) {
            const std::size_t j = L.j[k];
            if (j < i) continue;  // each pair once (the list holds it from both sides)
            const Vec e = P.x[i] - c;
            const Vec d = -L.dx[k];  // x_j − x_i
            const double a = d.squaredNorm(), b = e.dot(d), e2 = e.squaredNorm();
            // the spheres the segment can cross: between its nearest point to c and its far end
            const double tmin = std::clamp(-b / a, 0.0, 1.0);
            const double rmin = (e + tmin * d).norm();
            const double rmax = std::sqrt(std::max(e2, (e + d).squaredNorm()));
            const auto q0 = static_cast<std::size_t>(std::max(0.0, std::ceil(rmin / dr - 0.5)));
            const auto q1 = std::min(m, static_cast<std::size_t>(std::floor(rmax / dr + 0.5)));
            if (q0 >= q1) continue;
            const Vec fi = s.pair_force(i, k);  // force on i from j
            for (std::size_t q = q0; q < q1; ++q) {
                const double r = (q + 0.5) * dr;
                const double disc = b * b - a * (e2 - r * r);
                if (disc <= 0) continue;
                const double root = std::sqrt(disc);
                for (const double t : {(-b - root) / a, (-b + root) / a}) {
                    if (t < 0 || t > 1) continue;
                    const Vec nrm = (e + t * d) / r;
                    // the outer particle is j when the pair line leaves the sphere there
                    sum[q] += (d.dot(nrm) > 0 ? -1.0 : 1.0) * fi.dot(nrm);
                }
            }
        }
    for (std::size_t q = 0; q < m; ++q) {
        const double r = (q + 0.5) * dr;
        sum[q] /= Dim == 3 ? 4 * constants::pi * r * r : 2 * constants::pi * r;
    }
    return sum;
}

template std::vector<double> virial_pressure<2>(const Solver<2>&, const Eigen::Vector2d&, double,
                                                std::size_t);
template std::vector<double> virial_pressure<3>(const Solver<3>&, const Eigen::Vector3d&, double,
                                                std::size_t);

namespace {

//! One static drop: the time-averaged virial pressure profile and its interior mean.
struct StaticDrop {
    double radius = 0;          //!< R [m]
    int per_diameter = 0;       //!< particles across the diameter
    std::size_t particles = 0;
    std::int64_t steps = 0;
    double wall_s = 0;
    double dp_virial = 0;       //!< interior mean of P_N(r) [Pa]
    double p_edge = 0;          //!< P_N at the interior's edge r = interior [Pa] (diagnostic)
    double dp_eos = 0;          //!< interior EOS pressure + cohesion pressure p_cohesion [Pa]
    double p_cohesion = 0;      //!< the pair cohesion's virial pressure in the interior [Pa]
    double interior = 0;        //!< outer radius of the interior (surface layer left out) [m]
    double compression = 0;     //!< mean density of the interior / rest density − 1 [1]
    double max_density_error = 0;
    double roundness = 0;       //!< largest centroid distance (+Δx/2) / equivalent radius [1]
    double final_speed = 0;     //!< largest speed at the end / capillary speed √(σ/(ρR)) [1]
    std::vector<double> r, p;   //!< P_N(r) profile
    std::vector<double> dp_blocks;  //!< dp_virial of each block of the averaging time [Pa]
    //! at the end, per ring of R/10: mean continuity and summation density − 1, EOS pressure,
    //! cohesion virial pressure, all-pair virial pressure of the particles (over (Dim − 1) σ/R)
    std::string radial;
};

// contact angles: within 10 degrees of the thesis' values (its figure 3.6 gives the angles to the
// nearest ten degrees)
constexpr double kContactAngleTolerance = 10.0;
// contact angles: the shape is the fluid's number density averaged over the second half of the
// run (sampled every kAngleSampleEvery steps), its surface where the average falls to half the
// interior value, read along kAngleRays rays from the centre
constexpr double kAngleAveragedFrom = 0.5;
constexpr int kAngleSampleEvery = 20;
constexpr int kAngleRays = 180;
constexpr double kSurfaceDensity = 0.5;
// the angle of a circle fit means something only for a circular cap: the rms distance of the
// surface points from the circle must stay below this fraction of its radius (a drop that keeps
// its square start fits with ~ 8 %)
constexpr double kMaxFitResidual = 0.03;

// calibration of S_ff: secant steps until Δp R/(2σ) is within 1 % of 1, at most 5 runs
constexpr double kCalibrationTolerance = 0.01;
constexpr int kCalibrationRuns = 5;

// The run: 20 capillary times, the virial averaged from the 4th on. The scene's viscosity damps
// the start's shape and sound oscillations in about one, but the pairwise liquid keeps
// rearranging slowly (surface particles move, the shape wobbles): the interior pressure of one
// drop averaged over 1.5 capillary times depends on when (0.68-0.81 of 2σ/R at 12 particles per
// diameter between 2 and 12 capillary times) and on the drop's history (radius, through the
// Ohnesorge number: 0.81 at R = 0.1 mm, 0.75 at 0.3 mm), while over 4-20 both radii give
// 0.766 and 0.767. kBlocks blocks of the averaging time are shown to measure the fluctuation.
constexpr double kCapillaryTimes = 20.0;
constexpr double kAveragedFrom = 4.0;
// In 2D the drop creeps for longer before it comes to rest: over the quarters of capillary
// times 4-20 (mean-field S_ff x 1.32, 20 particles per diameter) Δp R/σ was 1.88, 1.21, 0.81,
// 0.81 at R = 0.1 mm, 1.59, 0.81, 0.81, 0.81 at 0.2 mm and 1.29, 0.84, 0.84, 0.84 at 0.3 mm
// (S_ff x 1, 40 per diameter: 1.65, 0.96, 0.90, 0.90), so the 2D case averages over the second
// half of the run only.
constexpr double kAveragedFrom2d = 10.0;
constexpr int kBlocks = 4;
// Quasi-static start (issue 3): if > 0, the pair cohesion S_ij is ramped from 0 to its value over
// this many capillary times (surface_tension_tartakovsky2005 key ramp_time, smooth step), so
// that it loads the lattice slowly (~140 acoustic crossings R/c at 80 particles per diameter
// over 2) instead of launching a compression wave. Off: measured on the 2D drop (R = 0.2 mm,
// S_ff x 1.1075, 2 capillary times) it removed the start's transient (max density error 11 % ->
// 3.6 % at 40 per diameter) but not the error: dp R/sigma 0.696 -> 0.681 at 20, 0.9998 ->
// 1.0007 at 40, 2.581 -> 3.137 at 80 per diameter. The frozen state is the lattice's own
// equilibrium, not a frozen wave: at 80 per diameter with the ramp the lattice is still 0.4 %
// denser at the centre than at 0.7 R (EOS pressure 139 against 116 sigma/R, cohesion -117
// sigma/R uniform), held by the lattice's shear rigidity.
constexpr double kRampCapillaryTimes = 0.0;
// Disordered start (issue 3): if > 0, every particle is displaced from its lattice point by a
// uniform random offset of up to this fraction of Δx per axis (seed kDisorderSeed), its density
// set to match the displaced neighbourhood (disorder_start). Off: the disordered drop freezes
// too, into a realisation-dependent state. Measured in 2D with 2 capillary times of ramp, S_ff x
// 1.1075, amplitude 0.2, dp R/sigma (plateau) and P_N at the interior's edge (the interior's mean
// pressure): 20/D 8 seeds, plateau 0.52-0.91, edge 0.643 +- 0.086 (R = 0.2 mm; 0.652 and 0.629
// at 0.1 and 0.3 mm); 40/D 3 seeds, plateau 0.55/0.55/0.84, edge 0.643/0.564/0.693; 80/D 2
// seeds, plateau 0.944/0.781, edge 0.650/0.643. The seeds' mean of the edge value is the same
// within ~4 % over radii and resolutions, the plateau is not: a lead for an ensemble of seeds
// with the edge estimator, not yet a validation.
constexpr double kDisorderAmplitude = 0.0;
constexpr std::uint64_t kDisorderSeed = 1;

// Displaces the fluid particles of `scene` from their lattice points x°_i by a uniform random
// offset of up to `amplitude` Δx per axis, and sets ρ_i = ρ0 Σ_j m_j W(|x_i − x_j|) /
// Σ_j m_j W(|x°_i − x°_j|) over the same particles j, so that the equation of state starts from
// the displaced arrangement's local compression (1 for an undisplaced lattice, at the surface too).
template <int Dim>
void disorder_start(Scene<Dim>& scene, double amplitude, double h, KernelType type,
                    std::uint64_t seed) {
    using Vec = Eigen::Matrix<double, Dim, 1>;
    auto& P = scene.particles;
    const Kernel<Dim> kernel(type, h);
    const double reach = kernel.support() + 2 * amplitude * scene.spacing;
    RngStream rng(seed, "static-drop-disorder");
    const std::vector<Vec> x0(P.x.begin(), P.x.end());
    for (std::size_t i = 0; i < P.size(); ++i)
        if (is_fluid(P.kind[i]))
            for (int a = 0; a < Dim; ++a)
                P.x[i][a] += amplitude * scene.spacing * rng.uniform(-1, 1);
    for (std::size_t i = 0; i < P.size(); ++i) {
        if (!is_fluid(P.kind[i])) continue;
        double s = 0, s0 = 0;
        for (std::size_t j = 0; j < P.size(); ++j) {
            if ((x0[i] - x0[j]).norm() > reach) continue;
            s += P.mass[j] * kernel.w((P.x[i] - P.x[j]).norm());
            s0 += P.mass[j] * kernel.w((x0[i] - x0[j]).norm());
        }
        P.rho[i] *= s / s0;
    }
}

// The 3D and 2D drops share run_static_drop: Young-Laplace Δp = (Dim − 1) σ/R, the virial
// and cohesion pressures of the interior are the traces of the stress over Dim, the virial
// circles' length grows as r (the spheres' area as r²).
template <int Dim>
StaticDrop run_static_drop(const ImpactConfig& base, double radius, int per_diameter,
                           double sigma_factor, double sigma) {
    using Vec = Eigen::Matrix<double, Dim, 1>;
    const auto t0 = std::chrono::steady_clock::now();
    ImpactConfig c = base;
    c.side = 2 * radius;
    c.resolution = per_diameter;
    term_of(c, "surface_tension_tartakovsky2005").values["sigma"] = sigma_factor * sigma;
    if (kRampCapillaryTimes > 0)
        term_of(c, "surface_tension_tartakovsky2005").values["ramp_time"] =
            kRampCapillaryTimes * std::sqrt(c.rest_density * radius * radius * radius / sigma);
    // Sound speed from the cohesion, not from the flow: the pair forces hold the bulk under a
    // cohesive (virial) pressure of about 4 σ/h, which the equation of state must carry, so
    // |ρ − ρ0|/ρ0 ≈ 4 σ/(h ρ c²). With c = factor·√(σ/(ρ h)) the compression is the same for
    // every radius and resolution (about 4/factor²). σ here is the one the pair forces carry,
    // sigma_factor × the mean-field σ: with the mean-field σ alone a calibrated factor of 1.75
    // compressed the drops by 15-19 % (max density error) instead of ~3 %.
    const double h = c.smoothing_ratio * 2 * radius / per_diameter;
    c.reference_speed = std::sqrt(sigma_factor * sigma / (c.rest_density * h));
    Scene<Dim> scene = build_scene<Dim>(c);
    if (kDisorderAmplitude > 0) {
        KernelType kt = KernelType::wendland_c2;
        kernel_from_name(c.kernel, kt);
        disorder_start(scene, kDisorderAmplitude, h, kt, kDisorderSeed);
    }
    Solver<Dim> solver = make_solver<Dim>(c, scene);
    solver.initialise();
    const SphMaterial& fluid = solver.materials()[0];
    // capillary time √(ρ R³/σ); the drop settles in a few (the viscosity of the scene damps the
    // shape and sound oscillations), then the virial is averaged over the rest of the run
    const double t_cap = std::sqrt(fluid.rest_density * radius * radius * radius / sigma);
    const double t_end = kCapillaryTimes * t_cap;
    const double t_avg = (Dim == 3 ? kAveragedFrom : kAveragedFrom2d) * t_cap;
    const double dx = scene.spacing;
    StaticDrop out;
    out.radius = radius;
    out.per_diameter = per_diameter;
    out.particles = solver.particles().size();
    // many radii, so that the mean over the interior averages out the particle layers
    const int nr = 300;
    const double dr = 1.5 * radius / nr;
    for (int q = 0; q < nr; ++q) out.r.push_back((q + 0.5) * dr);
    out.p.assign(nr, 0.0);
    // The interior: the spheres that no pair force of the surface layer crosses. The outer
    // particles lie within Δx/2 of R, and their pair forces (cohesion and SPH pressure) reach
    // one support (2h, 2.6 Δx) inward; the surface tension lives in that layer, so its width
    // is fixed in Δx and the interior is r < R − Δx/2 − support (2.9 Δx = 0.48 R at 12
    // particles per diameter, 0.74 R at 24).
    const double interior =
        radius - 0.5 * dx - Kernel<Dim>(solver.setup().kernel, solver.setup().h).support();
    out.interior = interior;
    // The interior pressure by the equation of state: the mean EOS pressure of the interior
    // particles plus the pressure of their cohesion, Σ_i Σ_j x_ij·f_ij / (2 Dim Σ_i V_i) over the
    // pair forces f_ij of the surface-tension term alone (a second instance of it, fed the
    // solver's state; Irving-Kirkwood, each pair split between its particles). The EOS pressure
    // alone carries the cohesion (≈ 4σ/h, 10-30 times 2σ/R) besides the jump; that is why the
    // thesis calls it unreliable for small drops.
    TermSettings cohesion_settings = term_of(c, "surface_tension_tartakovsky2005");
    cohesion_settings.reference_speed = scene.reference_speed;
    const auto cohesion = make_term<Dim>(cohesion_settings);
    const Kernel<Dim> kernel(solver.setup().kernel, solver.setup().h);
    int samples = 0;
    double eos = 0, coh = 0, rho_in = 0;
    std::vector<std::vector<double>> blocks(kBlocks, std::vector<double>(nr + 1, 0.0));
    while (solver.time() < t_end) {
        solver.advance();
        out.max_density_error =
            std::max(out.max_density_error, solver.diagnostics().max_density_error);
        if (solver.time() < t_avg || solver.step() % 10 != 0) continue;
        const auto& P = solver.particles();
        const Vec centre = fluid_centroid(P);
        const auto pr = virial_pressure<Dim>(solver, centre, dr, nr);
        for (int q = 0; q < nr; ++q) out.p[q] += pr[q];
        // the same profile per block of the averaging time, to show how far it fluctuates
        const int blk = std::min(
            kBlocks - 1, static_cast<int>(kBlocks * (solver.time() - t_avg) / (t_end - t_avg)));
        for (int q = 0; q < nr; ++q) blocks[blk][q] += pr[q];
        blocks[blk][nr] += 1;
        StepContext<Dim> ctx{const_cast<ParticleStore<Dim>&>(P), solver.pairs(), kernel,
                           solver.materials(), dx, solver.time(), solver.step()};
        cohesion->prepare(ctx);
        const auto& L = solver.pairs();
        double ps = 0, rs = 0, w = 0, vol = 0;
        int np = 0;
        for (std::size_t i = 0; i < P.size(); ++i)
            if ((P.x[i] - centre).norm() < interior) {
                ps += P.p[i];
                rs += P.rho[i];
                ++np;
                vol += P.mass[i] / P.rho[i];
                for (std::size_t k = L.offset[i]; k < L.offset[i + 1]; ++k)
                    w += L.dx[k].dot(cohesion->pair_force(ctx, i, k));
            }
        eos += ps / std::max(np, 1);
        coh += w / (2 * Dim * std::max(vol, 1e-300));
        rho_in += rs / std::max(np, 1);
        ++samples;
    }
    for (double& v : out.p) v /= samples;
    out.compression = rho_in / samples / fluid.rest_density - 1;
    out.p_cohesion = coh / samples;
    out.dp_eos = eos / samples + out.p_cohesion;
    // Interior plateau of P_N(r), from interior/2 to the interior's edge, weighted by r² (r in
    // 2D): at rest P_N(r) is the mean pressure (trace of the stress / Dim) of the ball (disc) of
    // radius r (the virial theorem of the ball, whose particles are at rest), so the pressure of
    // the interior is P_N at its edge; on smaller spheres fewer pairs cross (their number grows
    // as r², as r on circles; the peak the thesis explains under figure 3.2) and the particle
    // layers scatter it more.
    auto plateau = [&](const std::vector<double>& p, double count) {
        double s = 0, ws = 0;
        for (int q = 0; q < nr; ++q)
            if (out.r[q] >= 0.5 * interior && out.r[q] <= interior) {
                const double w = Dim == 3 ? out.r[q] * out.r[q] : out.r[q];
                s += w * p[q] / count;
                ws += w;
            }
        return s / ws;
    };
    out.dp_virial = plateau(out.p, 1.0);
    // P_N at the interior's edge (linear between the two nearest circles): at rest the mean
    // pressure of the whole interior, which a body that holds shear stress need not have
    // uniform (shown in 2D next to the plateau, not checked)
    {
        const double u = interior / dr - 0.5;
        const int q = std::clamp(static_cast<int>(std::floor(u)), 0, nr - 2);
        out.p_edge = out.p[q] + (u - q) * (out.p[q + 1] - out.p[q]);
    }
    for (const auto& b : blocks) out.dp_blocks.push_back(plateau(b, std::max(b[nr], 1.0)));
    const auto& P = solver.particles();
    const Vec centre = fluid_centroid(P);
    {  // the interior's state by rings (static_drop_row prints it): where the stress is held
        StepContext<Dim> ctx{const_cast<ParticleStore<Dim>&>(P), solver.pairs(), kernel,
                             solver.materials(), dx, solver.time(), solver.step()};
        cohesion->prepare(ctx);
        const auto& L = solver.pairs();
        const int nb = 10;
        std::vector<double> n(nb, 0), rc(nb, 0), rsum(nb, 0), pe(nb, 0), pc(nb, 0), pt(nb, 0);
        const double jump = (Dim - 1) * sigma / radius;
        for (std::size_t i = 0; i < P.size(); ++i) {
            const int b =
                std::min(nb - 1, static_cast<int>((P.x[i] - centre).norm() / radius * nb));
            // summation density Σ_j m_j W_ij (self included), the particle's share of the pair
            // virials Σ_k x_ij·f_ij / (2 Dim V_i): of the cohesion alone and of every term
            double rs = P.mass[i] * kernel.w(0.0), wc = 0, wt = 0;
            for (std::size_t k = L.offset[i]; k < L.offset[i + 1]; ++k) {
                rs += P.mass[L.j[k]] * L.w[k];
                wc += L.dx[k].dot(cohesion->pair_force(ctx, i, k));
                wt += L.dx[k].dot(solver.pair_force(i, k));
            }
            const double V = P.mass[i] / P.rho[i];
            n[b] += 1;
            rc[b] += P.rho[i] / fluid.rest_density - 1;
            rsum[b] += rs / fluid.rest_density - 1;
            pe[b] += P.p[i] / jump;
            pc[b] += wc / (2 * Dim * V) / jump;
            pt[b] += wt / (2 * Dim * V) / jump;
        }
        std::ostringstream d;
        d << "  radial r/R: rho_c-1 rho_sum-1 p_eos p_coh p_pairs(all, /jump)\n";
        for (int b = 0; b < nb; ++b) {
            const double m = std::max(n[b], 1.0);
            d << "   " << (b + 0.5) / nb << " n " << n[b] << " " << rc[b] / m << " "
              << rsum[b] / m << " " << pe[b] / m << " " << pc[b] / m << " " << pt[b] / m << "\n";
        }
        out.radial = d.str();
    }
    double rmax = 0;
    for (std::size_t i = 0; i < P.size(); ++i) rmax = std::max(rmax, (P.x[i] - centre).norm());
    const double req = Dim == 3 ? std::cbrt(3.0 * P.size() * dx * dx * dx / (4 * constants::pi))
                                : std::sqrt(P.size() * dx * dx / constants::pi);
    out.roundness = (rmax + 0.5 * dx) / req;
    out.steps = solver.step();
    out.final_speed =
        solver.diagnostics().max_speed / std::sqrt(sigma / (fluid.rest_density * radius));
    out.wall_s = seconds_since(t0);
    return out;
}

}  // namespace

std::string static_drop_row(double radius, int per_diameter, double sigma_factor,
                            double viscosity, int dimension) {
    ImpactConfig base =
        load_impact_scene(dimension == 2 ? "static_drop_2d.toml" : "static_drop_3d.toml");
    if (viscosity > 0) base.viscosity = viscosity;
    ImpactConfig c = base;
    const double sigma = term_of(c, "surface_tension_tartakovsky2005").get("sigma");
    const StaticDrop s = dimension == 2
                             ? run_static_drop<2>(base, radius, per_diameter, sigma_factor, sigma)
                             : run_static_drop<3>(base, radius, per_diameter, sigma_factor, sigma);
    // Young-Laplace jump: 2σ/R (sphere), σ/R (circle)
    const double jump = (dimension == 2 ? 1 : 2) * sigma / radius;
    std::ostringstream d;
    d << "R " << radius << " ppd " << per_diameter << " factor " << sigma_factor << " particles "
      << s.particles << (dimension == 2 ? " dpR/sigma " : " dpR/2sigma ") << s.dp_virial / jump
      << " eos " << s.dp_eos / jump << " pcoh " << s.p_cohesion << " interior/R "
      << s.interior / radius << " compression " << s.compression << " maxrho "
      << s.max_density_error << " round " << s.roundness << " vend " << s.final_speed
      << " steps " << s.steps << " wall " << s.wall_s << " edge " << s.p_edge / jump
      << " blocks";
    for (double v : s.dp_blocks) d << " " << v / jump;
    d << "\n  profile r/R:P/jump";
    for (std::size_t q = 0; q < s.r.size(); q += 10)
        d << " " << s.r[q] / radius << ":" << s.p[q] / jump;
    d << "\n" << s.radial;
    return d.str();
}

namespace {

//! The static-drop grid of validate_static_drop (Dim = 3) and validate_static_drop_2d: S_ff
//! calibrated once on the middle radius and resolution, then every radius x resolution run;
//! y = Δp R/((Dim − 1) σ) by the virial, largest |y − 1| and spread of y.
template <int Dim>
ValidationResult static_drop_grid(const std::string& scene_file, const std::vector<double>& radii,
                                  const std::vector<int>& ppd, bool full_grid) {
    const ImpactConfig base = load_impact_scene(scene_file);
    const double sigma = term_of(const_cast<ImpactConfig&>(base),
                                 "surface_tension_tartakovsky2005").get("sigma");
    // Young-Laplace: Δp R = 2σ (sphere), σ (circle)
    const double k = Dim - 1;
    const std::string y_name = Dim == 3 ? "dp R / (2 sigma)" : "dp R / sigma";
    const std::size_t mid = ppd.size() / 2;
    // calibration: S_ff from the mean-field estimate of σ, scaled once so that the reference
    // drop (middle radius and resolution) has Δp R = (Dim − 1) σ. The sound speed follows the
    // cohesion (c² ∝ factor), so the drops of two factors differ only in the time scale and the
    // Ohnesorge number, and y(factor) = Δp R/((Dim − 1) σ) is nearly proportional to the factor;
    // secant steps on y from the mean-field value, until y is within kCalibrationTolerance of 1
    // (at most kCalibrationRuns runs)
    auto y_of = [&](double f) {
        const StaticDrop s = run_static_drop<Dim>(base, radii[1], ppd[mid], f, sigma);
        return s.dp_virial * s.radius / (k * sigma);
    };
    std::vector<double> fs{1.0}, ys{y_of(1.0)};
    fs.push_back(1.0 / ys[0]);
    ys.push_back(y_of(fs[1]));
    while (std::abs(ys.back() - 1) > kCalibrationTolerance &&
           static_cast<int>(fs.size()) < kCalibrationRuns) {
        const std::size_t n = fs.size() - 1;
        fs.push_back(fs[n] + (1 - ys[n]) * (fs[n] - fs[n - 1]) / (ys[n] - ys[n - 1]));
        ys.push_back(y_of(fs.back()));
    }
    // the run closest to the target (the time average still scatters by a few per cent between
    // runs, so y need not be monotone in the factor and the last secant step can be the worst)
    std::size_t best = 0;
    for (std::size_t n = 1; n < fs.size(); ++n)
        if (std::abs(ys[n] - 1) < std::abs(ys[best] - 1)) best = n;
    const double factor = fs[best];
    std::ostringstream d;
    d << (Dim == 3 ? "3D" : "2D") << " static water-like drop (sigma = " << sigma
      << " N/m), S_ff calibrated once on R = " << radii[1] << " m, " << ppd[mid]
      << " particles per diameter: mean-field S_ff x " << factor
      << " (calibration runs, factor: " << (Dim == 3 ? "dp R / 2 sigma" : y_name) << " =";
    for (std::size_t n = 0; n < fs.size(); ++n) d << " " << fs[n] << ": " << ys[n];
    d << ")\n"
      << y_name << " by the virial (thesis eq. 3.1"
      << (Dim == 3 ? ", r^2-weighted" : " with circles, r-weighted")
      << " mean of P_N over the "
         "interior r < R - dx/2 - 2h, outer half); by the equation of state (mean EOS pressure "
         "of the interior particles plus the virial pressure p_coh of their cohesion, which is "
         "negative); per block: the virial over each quarter of the averaging time (capillary "
         "times "
      << (Dim == 3 ? kAveragedFrom : kAveragedFrom2d) << "-" << kCapillaryTimes << ")\n"
      << "| R [m] | particles/diameter | particles | dp virial [Pa] | " << y_name << " | "
      << "per block | EOS: (p + p_coh) R / " << (Dim == 3 ? "(2 sigma)" : "sigma")
      << " | p_coh [Pa] | max density error | roundness | "
         "steps | wall [s] |"
      << (Dim == 2 ? " P_N(interior edge) R / sigma |" : "") << "\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|---|" << (Dim == 2 ? "---|" : "")
      << "\n";
    std::vector<StaticDrop> runs;
    for (std::size_t a = 0; a < radii.size(); ++a)
        for (std::size_t b = 0; b < ppd.size(); ++b)
            runs.push_back(run_static_drop<Dim>(base, radii[a], ppd[b], factor, sigma));
    double lo = 1e300, hi = -1e300, worst = 0;
    for (const auto& s : runs) {
        const double y = s.dp_virial * s.radius / (k * sigma);
        lo = std::min(lo, y);
        hi = std::max(hi, y);
        worst = std::max(worst, std::abs(y - 1));
        d << "| " << s.radius << " | " << s.per_diameter << " | " << s.particles << " | "
          << s.dp_virial << " | " << y << " |";
        for (double b : s.dp_blocks) d << " " << b * s.radius / (k * sigma);
        d << " | " << s.dp_eos * s.radius / (k * sigma) << " | " << s.p_cohesion << " | "
          << s.max_density_error << " | " << s.roundness << " | " << s.steps << " | "
          << s.wall_s << " |";
        if (Dim == 2) d << " " << s.p_edge * s.radius / (k * sigma) << " |";
        d << "\n";
    }
    const double spread = (hi - lo) / (0.5 * (hi + lo));
    d << "virial profile P_N(r) of the runs at R = " << radii[1] << " m (r/R: P/("
      << (Dim == 3 ? "2 sigma/R" : "sigma/R") << ")):\n";
    for (const auto& s : runs) {
        if (s.radius != radii[1]) continue;
        d << "  " << s.per_diameter << " ppd:";
        for (std::size_t q = 0; q < s.r.size(); q += 25)
            d << " " << s.r[q] / s.radius << ":" << s.p[q] * s.radius / (k * sigma);
        d << "\n";
    }
    d << "spread of dp R over the runs (max - min)/mean = " << spread << "; largest |"
      << (Dim == 3 ? "dp R/(2 sigma)" : "dp R/sigma") << " - 1| = " << worst << "\n";
    ValidationResult r;
    r.metric = std::string("largest |") + y_name + " - 1| and spread of dp R over " +
               (full_grid ? "3 radii x 3 resolutions" : "3 radii at one resolution") +
               ", dp by the virial (thesis eq. 3.1" + (Dim == 3 ? "" : ", circles") +
               "), S_ff calibrated once";
    r.value = worst;
    r.reference = 0;
    r.error = std::max(worst, spread);
    r.tolerance = 0.05;
    r.passed = r.error <= r.tolerance;
    r.details = d.str();
    return r;
}

}  // namespace

ValidationResult validate_static_drop(bool full_grid) {
    const std::vector<double> radii{1.0e-4, 2.0e-4, 3.0e-4};  // m, the span of thesis fig. 3.3
    // particles per diameter (thesis figs. 3.4-3.5: 8-30 across a cube, 10-80 per diameter).
    // From 16 on the drops have an interior (R − Δx/2 − 2h = 0.61 R at 16, 0.74 R at 24); at 12
    // it is 0.48 R, every particle there feels the surface layer, and Δp R/(2σ) came out 0.766
    // against 0.840, 0.809 and 0.843 at 16, 20 and 24 (R = 0.1 mm, S_ff = 1.75 x the mean field;
    // at 16 0.789 and 0.801 for R = 0.2 and 0.3 mm, at 20 0.814 for 0.3 mm: single runs scatter
    // by about ±3 % over the 16 capillary times averaged, about the size of the tolerance).
    // The radius-only check runs all three radii at the lowest resolution.
    const std::vector<int> ppd = full_grid ? std::vector<int>{16, 20, 24} : std::vector<int>{16};
    return static_drop_grid<3>("static_drop_3d.toml", radii, ppd, full_grid);
}

ValidationResult validate_static_drop_2d(bool full_grid) {
    const std::vector<double> radii{1.0e-4, 2.0e-4, 3.0e-4};  // m, the span of thesis fig. 3.3
    // particles per diameter: thesis fig. 3.5 uses 10, 20, 40 and 80
    const std::vector<int> ppd = full_grid ? std::vector<int>{20, 40, 80} : std::vector<int>{20};
    return static_drop_grid<2>("static_drop_2d.toml", radii, ppd, full_grid);
}


namespace {

//! A drop at rest on a wall, and its contact angle measured from the particle cloud.
struct ContactAngle {
    double ratio = 0;            //!< S_fw / S_ff
    double angle_deg = 0;        //!< contact angle [deg]
    double radius = 0;           //!< fitted circle radius [m]
    double residual = 0;         //!< rms distance of the surface points from the circle / radius
    std::size_t points = 0;      //!< surface points of the fit
    std::size_t particles = 0;
    std::int64_t steps = 0;
    double wall_s = 0;
    double max_density_error = 0;
    double final_speed = 0;      //!< largest fluid speed at the end [m/s]
    double bottom = 0;           //!< lowest fluid particle above the wall surface [m]
    double contact_width = 0;    //!< extent of the lowest cell row with half the interior density [m]
};

//! Circle through points by algebraic least squares (Kåsa, IEEE Trans. Instrum. Meas. IM-25
//! (1976) 8): minimises Σ (x² + y² + D x + E y + F)²; returns centre and radius.
void fit_circle(const std::vector<Eigen::Vector2d>& pts, Eigen::Vector2d& centre, double& radius) {
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (const auto& q : pts) {
        const Eigen::Vector3d row(q[0], q[1], 1.0);
        const double rhs = -q.squaredNorm();
        A += row * row.transpose();
        b += rhs * row;
    }
    const Eigen::Vector3d s = A.ldlt().solve(b);
    centre = Eigen::Vector2d(-0.5 * s[0], -0.5 * s[1]);
    radius = std::sqrt(std::max(0.0, centre.squaredNorm() - s[2]));
}

//! The drop scene with its circle of fluid replaced by a square of the same area resting on the
//! plate (its lowest row on the plate's lattice, half a spacing above the surface): the thesis
//! starts its contact-angle drops as cubes left on the surface (section 3.1, figure 3.6), so the
//! contact line starts at the drop's full width and moves to the equilibrium angle from there,
//! instead of advancing from a single touching point.
Scene<2> square_drop_scene(const ImpactConfig& c) {
    Scene<2> s = build_scene<2>(c);
    const double dx = s.spacing;
    ParticleStore<2> q;
    double m = 0, rho0 = 0;
    for (std::size_t i = 0; i < s.particles.size(); ++i) {
        if (is_fluid(s.particles.kind[i])) {
            m = s.particles.mass[i];
            rho0 = s.particles.rho[i];
            continue;
        }
        q.add(static_cast<ParticleKind>(s.particles.kind[i]), s.particles.material[i],
              s.particles.x[i], s.particles.v[i], s.particles.mass[i], s.particles.rho[i]);
    }
    // side of the square of the circle's area, in spacings: D sqrt(pi)/2
    const int n = static_cast<int>(std::lround(0.5 * std::sqrt(constants::pi) * c.resolution));
    // the plate's lattice columns sit at half-integer multiples of dx when its particle count is
    // even: start the square on one of them
    const int nw = static_cast<int>(std::lround(c.plate_width_ratio * c.diameter / dx));
    const double x0 = -0.5 * nw * dx + dx * std::floor(0.5 * (nw - n));
    for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b)
            q.add(ParticleKind::fluid, 0,
                  Eigen::Vector2d(x0 + (a + 0.5) * dx, s.plate_top + (b + 0.5) * dx),
                  Eigen::Vector2d::Zero(), m, rho0);
    s.particles = std::move(q);
    return s;
}

ContactAngle run_contact_angle(const ImpactConfig& c, bool square,
                               const std::string& dump = "") {
    const auto t0 = std::chrono::steady_clock::now();
    Scene<2> scene = square ? square_drop_scene(c) : build_scene<2>(c);
    Solver<2> solver = make_solver<2>(c, scene);
    solver.initialise();
    const double t_end = c.end_time > 0 ? c.end_time : scene.end_time;
    const double dx = scene.spacing;
    ContactAngle out;
    for (const auto& t : c.term_settings)
        if (t.name == "surface_tension_tartakovsky2005") out.ratio = t.get("wall_ratio");
    // Time-averaged number density of the fluid on a grid of cells Δx wide over the second half
    // of the run: the particles of a pairwise-force liquid keep moving about their mean shape, so
    // the shape is read from the average, not from one instant.
    const double half = 0.5 * c.plate_width_ratio * c.diameter;
    const int gx = static_cast<int>(std::ceil(2 * half / dx));
    const int gy = static_cast<int>(std::ceil(1.5 * c.diameter / dx));
    std::vector<double> count(static_cast<std::size_t>(gx) * gy, 0.0);
    int samples = 0;
    const double t_avg = kAngleAveragedFrom * t_end;
    while (solver.time() < t_end) {
        solver.advance();
        if (solver.step() % kAngleSampleEvery != 0) continue;
        out.max_density_error =
            std::max(out.max_density_error, solver.diagnostics().max_density_error);
        if (solver.time() < t_avg) continue;
        const auto& P = solver.particles();
        for (std::size_t i = 0; i < P.size(); ++i) {
            if (!is_fluid(P.kind[i])) continue;
            const int a = static_cast<int>(std::floor((P.x[i][0] + half) / dx));
            const int b = static_cast<int>(std::floor((P.x[i][1] - scene.plate_top) / dx));
            if (a >= 0 && a < gx && b >= 0 && b < gy) count[static_cast<std::size_t>(b) * gx + a] += 1;
        }
        ++samples;
    }
    const auto& P = solver.particles();
    if (!dump.empty()) {
        std::ofstream f(dump);
        f << "x_m,y_m,kind\n";
        for (std::size_t i = 0; i < P.size(); ++i)
            f << P.x[i][0] << ',' << P.x[i][1] - scene.plate_top << ','
              << static_cast<int>(P.kind[i]) << '\n';
        std::ofstream g(dump + ".density.csv");
        for (int b = gy - 1; b >= 0; --b) {
            for (int a = 0; a < gx; ++a)
                g << (a ? "," : "") << count[static_cast<std::size_t>(b) * gx + a] / std::max(samples, 1);
            g << '\n';
        }
    }
    // particles per cell on average (1 inside the liquid at rest density: cells are Δx wide)
    for (double& v : count) v /= std::max(samples, 1);
    // bilinear interpolation of the cell-centred averages, heights above the wall surface
    auto density = [&](double x, double y) {
        const double u = (x + half) / dx - 0.5, w = y / dx - 0.5;
        const int a = static_cast<int>(std::floor(u)), b = static_cast<int>(std::floor(w));
        const double fu = u - a, fw = w - b;
        auto at = [&](int i, int j) {
            if (i < 0 || i >= gx || j < 0 || j >= gy) return 0.0;
            return count[static_cast<std::size_t>(j) * gx + i];
        };
        return (1 - fu) * (1 - fw) * at(a, b) + fu * (1 - fw) * at(a + 1, b) +
               (1 - fu) * fw * at(a, b + 1) + fu * fw * at(a + 1, b + 1);
    };
    // centre of the averaged liquid
    Eigen::Vector2d g = Eigen::Vector2d::Zero();
    double mass = 0;
    for (int b = 0; b < gy; ++b)
        for (int a = 0; a < gx; ++a) {
            const double v = count[static_cast<std::size_t>(b) * gx + a];
            g += v * Eigen::Vector2d(-half + (a + 0.5) * dx, (b + 0.5) * dx);
            mass += v;
        }
    g /= std::max(mass, 1e-300);
    // contact line region: the liquid in the lowest row of cells
    {
        double lo = 1e300, hi = -1e300;
        for (int a = 0; a < gx; ++a)
            if (count[a] >= 0.5) {
                lo = std::min(lo, -half + a * dx);
                hi = std::max(hi, -half + (a + 1) * dx);
            }
        out.contact_width = hi >= lo ? hi - lo : 0.0;
        out.bottom = 1e300;
        for (std::size_t i = 0; i < P.size(); ++i)
            if (is_fluid(P.kind[i])) out.bottom = std::min(out.bottom, P.x[i][1] - scene.plate_top);
    }
    // surface points: along rays from the centre, the outermost crossing of half the interior
    // density (the surface of particles Δx apart lies Δx/2 beyond the outer centres, where the
    // cell average falls from 1 to 0); points within 2 Δx of the wall are left out (the contact
    // line region, where the wall's own forces bend the surface)
    std::vector<Eigen::Vector2d> pts;
    const double step = 0.1 * dx, reach = 1.5 * c.diameter;
    for (int s = 0; s < kAngleRays; ++s) {
        const double ang = 2 * constants::pi * (s + 0.5) / kAngleRays;
        const Eigen::Vector2d e(std::cos(ang), std::sin(ang));
        double last = -1;
        for (double r = 0; r < reach; r += step) {
            const Eigen::Vector2d q = g + r * e;
            const Eigen::Vector2d q2 = g + (r + step) * e;
            const double d1 = density(q[0], q[1]), d2 = density(q2[0], q2[1]);
            if (d1 >= kSurfaceDensity && d2 < kSurfaceDensity)
                last = r + step * (d1 - kSurfaceDensity) / (d1 - d2);
        }
        if (last < 0) continue;
        const Eigen::Vector2d q = g + last * e;
        if (q[1] > 2 * dx) pts.push_back(q);
    }
    Eigen::Vector2d centre;
    double rc = 0;
    fit_circle(pts, centre, rc);
    double res2 = 0;
    for (const auto& q : pts) res2 += std::pow((q - centre).norm() - rc, 2);
    out.residual = std::sqrt(res2 / std::max<std::size_t>(pts.size(), 1)) / rc;
    out.radius = rc;
    // angle inside the liquid between the wall and the tangent at the contact line, where the
    // circle meets the wall surface (height 0): cos θ = −y_c/ρ
    const double cos_theta = std::clamp(-centre[1] / out.radius, -1.0, 1.0);
    out.angle_deg = std::acos(cos_theta) * 180.0 / constants::pi;
    out.points = pts.size();
    out.particles = P.size();
    out.steps = solver.step();
    out.final_speed = solver.diagnostics().max_speed;
    out.wall_s = seconds_since(t0);
    return out;
}

}  // namespace

std::string contact_angle_row(const std::string& scene_file, double wall_ratio, bool square,
                              const std::string& dump) {
    ImpactConfig c = load_impact_scene(scene_file);
    if (wall_ratio > 0) term_of(c, "surface_tension_tartakovsky2005").values["wall_ratio"] = wall_ratio;
    const ContactAngle a = run_contact_angle(c, square, dump);
    std::ostringstream d;
    d << scene_file << " ratio " << a.ratio << " angle " << a.angle_deg << " deg, radius "
      << a.radius << " residual " << a.residual << " points " << a.points << " particles "
      << a.particles << " steps " << a.steps << " maxrho " << a.max_density_error << " vmax "
      << a.final_speed << " bottom " << a.bottom << " m, contact width " << a.contact_width
      << " wall " << a.wall_s;
    return d.str();
}

ValidationResult validate_contact_angle() {
    // the two fluid-wall settings of thesis figure 3.6 (wall_ratio in each scene file) and the
    // angles the thesis reports for them
    const std::vector<std::pair<std::string, double>> cases{
        {"contact_angle_80_2d.toml", 80.0}, {"contact_angle_160_2d.toml", 160.0}};
    std::ostringstream d;
    d << "| scene | S_fw/S_ff | angle [deg] | thesis [deg] | error [deg] | mean-field Young "
         "[deg] | fit residual / R | points | contact width [m] | particles | steps | max "
         "density error | max |v| end [m/s] | wall [s] |\n"
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    double worst = 0, worst_residual = 0;
    for (const auto& [file, target] : cases) {
        const ContactAngle a = run_contact_angle(load_impact_scene(file), true);
        const double e = std::abs(a.angle_deg - target);
        worst = std::max(worst, e);
        worst_residual = std::max(worst_residual, a.residual);
        // for comparison, not checked: cos θ = 2 S_fw/S_ff − 1 (pair forces alone, equal
        // number densities of liquid and wall)
        const double young =
            std::acos(std::clamp(2 * a.ratio - 1, -1.0, 1.0)) * 180.0 / constants::pi;
        d << "| " << file << " | " << a.ratio << " | " << a.angle_deg << " | " << target << " | "
          << e << " | " << young << " | " << a.residual << " | " << a.points << " | "
          << a.contact_width << " | " << a.particles << " | "
          << a.steps << " | " << a.max_density_error << " | " << a.final_speed << " | "
          << a.wall_s << " |\n";
    }
    ValidationResult r;
    r.metric = "largest |contact angle - thesis figure 3.6 angle| [deg] of a 2D drop left on a "
               "wall as a square, angle from a circle fitted to the surface of the fluid's "
               "time-averaged number density";
    r.value = worst;
    r.reference = 0;
    r.error = worst;
    r.tolerance = kContactAngleTolerance;
    r.passed = r.error <= r.tolerance && worst_residual <= kMaxFitResidual;
    d << "largest fit residual / R " << worst_residual << " (at most " << kMaxFitResidual
      << ": the cap must be circular for its angle to count)\n";
    r.details = d.str();
    return r;
}

}  // namespace spsim::impact
