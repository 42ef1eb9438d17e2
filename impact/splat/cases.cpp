// Validation cases and the benchmark of the splat runs (issue 5).
#include "spsim/impact/splat/cases.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "spsim/core/constants.hpp"
#include "spsim/core/materials.hpp"
#include "spsim/impact/heat/plot.hpp"
#include "spsim/impact/splat/capillary.hpp"

namespace spsim::impact::splat {

namespace {

std::string fmt(const char* f, double a, double b = 0, double c = 0, double d = 0,
                double e = 0, double g = 0) {
    char buf[512];
    std::snprintf(buf, sizeof buf, f, a, b, c, d, e, g);
    return buf;
}

std::filesystem::path scratch(const std::string& name) {
    return std::filesystem::temp_directory_path() / ("spsim-splat-" + name);
}

//! Nondimensional groups of a droplet (liquid properties of the materials database).
struct Groups {
    double we = 0, re = 0, ste = 0, pe = 0;
};
Groups groups(const std::string& mat, double d, double v, double t_sub) {
    const Material& m = MaterialDatabase::builtin().condensed(mat);
    const double rho = m.liquid("density"), mu = m.liquid("viscosity");
    const double sg = m.liquid("surface_tension"), cp = m.liquid("heat_capacity");
    const double k = m.liquid("conductivity");
    Groups g;
    g.we = rho * v * v * d / sg;
    g.re = rho * v * d / mu;
    g.ste = std::max(0.0, cp * (m.phase_change("melting_point") - t_sub) /
                              m.phase_change("latent_heat_fusion"));
    g.pe = v * d / (k / (rho * cp));
    return g;
}

SplatRunOptions quick(int dim, int resolution, StopRule stop) {
    SplatRunOptions o;
    o.dimension = dim;
    o.resolution = resolution;
    o.stop = stop;
    o.write_particles = false;
    o.quiet = true;
    return o;
}

SplatScene single(const std::string& mat, double d, double v, double t_drop,
                  const std::string& sub, double t_sub) {
    SplatScene sc;
    Droplet dr;
    dr.material = mat;
    dr.diameter = d;
    dr.velocity = {0, 0, -v};
    dr.temperature = t_drop;
    sc.droplets.push_back(dr);
    sc.substrate = sub;
    sc.substrate_temperature = t_sub;
    return sc;
}

//! Runs a scene into a scratch folder; `keep` reads files of the run before it is removed.
SplatReport run_scratch(const SplatScene& sc, const SplatRunOptions& o, const std::string& name,
                        const std::function<void(const std::filesystem::path&)>& keep = {}) {
    const auto dir = scratch(name);
    SplatReport r = run_splat_scene(sc, o, dir);
    if (keep) keep(dir);
    std::filesystem::remove_all(dir);
    return r;
}

SplatReport one_drop(const std::string& mat, double d, double v, double t_drop,
                     const std::string& sub, double t_sub, int dim, int resolution,
                     StopRule stop, const std::string& name) {
    return run_scratch(single(mat, d, v, t_drop, sub, t_sub), quick(dim, resolution, stop), name);
}

// The contact angle Pasandideh-Fard et al. (1998) measured for tin on stainless steel and used
// in their formula (also the deposit stage's default, deposit/splat_model.hpp).
constexpr double kTinContactAngleDeg = 140.0;
// For YSZ no measured advancing angle was found; the same 140° is used (the term is small next
// to the viscous one at thermal-spray Weber numbers).
constexpr double kYszContactAngleDeg = 140.0;

// Tin drop of Aziz & Chandra, Int. J. Heat Mass Transfer 43 (2000) 2841 and Pasandideh-Fard et
// al. (1998): d = 2.7 mm, v = 1 m/s, 240 °C, stainless steel at 25 °C.
constexpr double kTinD = 2.7e-3, kTinV = 1.0;
constexpr double kTinT = 240.0 + 273.15, kRoomT = 25.0 + 273.15;
// particles per diameter of the registered tin cases (at 12 the lamella at maximum spread is
// about two particles thick)
constexpr int kTinResolution = 20;
// mushy-zone viscosity of the tin cases: the thesis' method (section 2.7.3, eq. 2.77, the law
// it found more stable), parameters in data/impact/splat_mushy_viscosity.toml
const char* const kTinMushyViscosity = "linear";

//! The calibration of the pairwise surface tension for a material at a dimension and resolution
//! (data/impact/splat_surface_tension.toml; measured by splat-tin-free-drop): its factor on σ
//! and what the file says of its measurement; factor 1 and an empty text where no entry matches.
struct TensionCalibration {
    double factor = 1.0;
    std::string measured;
};
TensionCalibration tension_calibration(const std::string& mat, int dim, int resolution) {
    const auto path = data_dir() / "impact" / "splat_surface_tension.toml";
    auto doc = config::Document::load_file(path.string());
    auto root = doc.root();
    TensionCalibration c;
    for (const auto& t :
         root.tables("calibration", "calibrations of the pairwise surface tension")) {
        const std::string m = t.string("material", "", "droplet material");
        const auto d = t.integer("dimension", 3, config::Bounds::range(2, 3), "2 or 3");
        const auto res = t.integer("resolution", 20, config::Bounds::positive(),
                                   "particles per diameter");
        t.number("diameter", 0.0, config::Bounds::nonnegative(), "m", "droplet diameter");
        const double f = t.number("factor", 1.0, config::Bounds::positive(), "1",
                                  "factor on sigma given to the pairwise term");
        const std::string how = t.string("measured", "", "how it was measured");
        if (m == mat && d == dim && res == resolution) {
            c.factor = f;
            c.measured = how;
        }
    }
    root.finish();
    return c;
}

//! Value of a sampled series at time x (linear interpolation; the last value beyond it).
double sample_heat(const std::vector<double>& t, const std::vector<double>& q, double x) {
    for (std::size_t i = 1; i < t.size(); ++i)
        if (t[i - 1] <= x && x <= t[i])
            return t[i] > t[i - 1]
                       ? q[i - 1] + (x - t[i - 1]) / (t[i] - t[i - 1]) * (q[i] - q[i - 1])
                       : q[i];
    return q.empty() ? 0.0 : q.back();
}

//! Writes a log-log picture of spread factor against time with the formulas' maxima as lines,
//! into docs/images when run from the repository root (as the heat benchmarks' pictures).
void write_spread_plot(const std::string& name, const std::string& title,
                       const std::vector<double>& t, const std::vector<double>& xi,
                       const std::vector<std::pair<std::string, double>> lines) {
    const std::filesystem::path dir = "docs/images";
    if (!std::filesystem::is_directory(dir) || t.empty()) return;
    std::vector<heat::PlotSeries> series(1);
    series[0].label = "SPH";
    for (std::size_t i = 0; i < t.size(); ++i)
        if (t[i] > 0 && xi[i] > 0) {
            series[0].x.push_back(1e3 * t[i]);
            series[0].y.push_back(xi[i]);
        }
    if (series[0].x.empty()) return;
    for (const auto& [label, value] : lines)
        series.push_back({label, {series[0].x.front(), series[0].x.back()}, {value, value}});
    heat::plot_loglog(dir / (name + ".png"), title, "time after contact [ms]",
                      "spread factor D/D0", series);
}

ValidationResult spread_case(bool solidifying, int resolution) {
    ValidationResult r;
    const double t_sub = solidifying ? kRoomT : kTinT;
    const std::string sub = "stainless_steel_304";
    SplatRunOptions o = quick(3, resolution, StopRule::max_spread);
    const TensionCalibration cal = tension_calibration("tin", 3, resolution);
    o.surface_tension_factor = cal.factor;
    o.mushy_viscosity = kTinMushyViscosity;
    // the substrate only needs the depth heat reaches before the maximum spread: 2 sqrt(a t),
    // t = 4 d/v (the run ends near 3 d/v), a = k/(rho c) of the solid substrate; the run keeps
    // at least the kernel support of layers (3 here)
    const Material& ms = MaterialDatabase::builtin().condensed(sub);
    const double a_sub = ms.solid("conductivity") / (ms.solid("density") * ms.solid("heat_capacity"));
    o.substrate_depth = 2 * std::sqrt(a_sub * 4 * kTinD / kTinV) / kTinD;
    // 1.6 times the isothermal spread estimate: room for a splat 60 % wider than the estimate
    o.substrate_width = 1.6;
    // substrate heat (heat_flux.csv) and contact-sheet history (spread.csv) for the contact
    // conduction check below
    std::vector<double> hq_t, hq_q, sp_t, sp_xi, sp_liq;
    const SplatReport rep =
        run_scratch(single("tin", kTinD, kTinV, kTinT, sub, t_sub), o,
                    solidifying ? "tin-cold" : "tin-hot", [&](const std::filesystem::path& dir) {
                        auto rows = [](const std::filesystem::path& f) {
                            std::vector<std::vector<std::string>> out;
                            std::ifstream in(f);
                            std::string line;
                            std::getline(in, line);
                            while (std::getline(in, line)) {
                                std::stringstream ls(line);
                                std::vector<std::string> c;
                                for (std::string x; std::getline(ls, x, ',');) c.push_back(x);
                                out.push_back(c);
                            }
                            return out;
                        };
                        // time_since_contact_s,stage,heat_flux_W_per_m2,substrate_heat_J
                        for (const auto& c : rows(dir / "heat_flux.csv"))
                            if (c.size() == 4 && std::stod(c[0]) >= 0) {
                                hq_t.push_back(std::stod(c[0]));
                                hq_q.push_back(std::stod(c[3]));
                            }
                        // time, stage, spread factor, KE, liquid fraction, ...
                        for (const auto& c : rows(dir / "spread.csv"))
                            if (c.size() >= 5 && std::stod(c[0]) >= 0) {
                                sp_t.push_back(std::stod(c[0]));
                                sp_xi.push_back(std::stod(c[2]));
                                sp_liq.push_back(std::stod(c[4]));
                            }
                    });
    const Groups g = groups("tin", kTinD, kTinV, t_sub);
    // Contact conduction check (solidifying case): the heat a semi-infinite substrate takes from
    // a semi-infinite liquid in perfect contact, q = e_s (T_c − T_s)/√(π t), T_c = (e_s T_s +
    // e_l T_0)/(e_s + e_l), e = √(k ρ c) (Carslaw & Jaeger, Conduction of Heat in Solids, 2nd ed.
    // 1959, §2.15), summed over the SPH's own contact area: each ring of the sheet from the
    // time it was first wetted. Freezing raises the flux (the solid's e is higher), so this is a
    // lower estimate of what the resolved problem would take.
    double q_sph = 0, q_an = 0, liquid_at_max = 1;
    if (solidifying && !hq_t.empty() && !sp_t.empty()) {
        const Material& mt = MaterialDatabase::builtin().condensed("tin");
        const double es = std::sqrt(ms.solid("conductivity") * ms.solid("density") *
                                    ms.solid("heat_capacity"));
        const double el = std::sqrt(mt.liquid("conductivity") * mt.liquid("density") *
                                    mt.liquid("heat_capacity"));
        const double tcon = (es * t_sub + el * kTinT) / (es + el);
        const double tm = rep.max_spread_time;
        std::vector<double> r_env(sp_t.size());  // radius first reached, monotone
        double rm = 0;
        for (std::size_t i = 0; i < sp_t.size(); ++i)
            r_env[i] = rm = std::max(rm, 0.5 * sp_xi[i] * kTinD);
        double r_now = 0;
        for (std::size_t i = 0; i < sp_t.size() && sp_t[i] <= tm; ++i) {
            r_now = r_env[i];
            liquid_at_max = sp_liq[i];
        }
        const int rings = 400;
        for (int k = 0; k < rings; ++k) {
            const double r = (k + 0.5) / rings * r_now;
            std::size_t i = 0;
            while (i < sp_t.size() && r_env[i] < r) ++i;
            if (i == sp_t.size() || sp_t[i] > tm) continue;
            q_an += 2 * constants::pi * r * (r_now / rings) * 2 * es * (tcon - t_sub) *
                    std::sqrt((tm - sp_t[i]) / constants::pi);
        }
        q_sph = sample_heat(hq_t, hq_q, tm);
    }
    const double th = kTinContactAngleDeg * constants::pi / 180.0;
    const double pf98 = pasandideh_fard_spread(g.we, g.re, g.ste, g.pe, th, true);
    const double pf96 = pasandideh_fard_spread(g.we, g.re, g.ste, g.pe, th, false);
    r.reference = solidifying ? pf98 : pf96;
    r.value = rep.outcome.max_spread_factor;
    r.error = std::abs(r.value - r.reference) / r.reference;
    r.tolerance = 0.10;
    // issue 5: every impact run within 1 % in mass and energy
    r.passed = r.error <= r.tolerance && !rep.edge_reached && balanced(rep.outcome);
    r.metric = solidifying ? "max spread factor vs Pasandideh-Fard 1998 (with solidification)"
                           : "max spread factor vs Pasandideh-Fard 1996 (isothermal)";
    std::ostringstream det;
    det << "3D, " << resolution << " particles per diameter, tin 2.7 mm, 1 m/s, 240 degC on "
        << "stainless steel 304 at " << (solidifying ? "25" : "240") << " degC, substrate "
        << fmt("%.3f d deep (2 sqrt(a t), t = 4 d/v), %.1f x the spread estimate wide, ",
               o.substrate_depth, o.substrate_width)
        << "substrate pressure " << o.substrate_pressure
        << (o.substrate_pressure == "extrapolated"
                ? (std::string(" (Adami et al. 2012") + (o.wall_tension ? ", holding tension" : "") +
                   (o.density_diffusion ? ", density diffusion" : "") + ")")
                : std::string())
        << "\n"
        << fmt("pairwise surface tension given %.4g x sigma of tin ", cal.factor)
        << (cal.measured.empty() ? std::string("(no calibration for this resolution in "
                                               "data/impact/splat_surface_tension.toml)")
                                 : "(data/impact/splat_surface_tension.toml: " + cal.measured + ")")
        << "\nmushy-zone viscosity " << mushy_viscosity_text(o)
        << " (thesis 2.7.3; data/impact/splat_mushy_viscosity.toml)\n"
        << fmt("We %.4g  Re %.4g  Ste %.4g  Pe %.4g  theta_a %.0f deg (measured, Pasandideh-Fard "
               "et al. 1998)\n",
               g.we, g.re, g.ste, g.pe, kTinContactAngleDeg)
        << fmt("xi_max SPH %.4f  PF 1998 (solidification) %.4f  PF 1996 (isothermal) %.4f\n",
               r.value, pf98, pf96)
        << fmt("relative difference from the reference %.3f (tolerance %.2f)\n", r.error,
               r.tolerance)
        << fmt("xi_max is the contact sheet's area-equivalent diameter (the largest connected "
               "piece of wetted cells, holes filled); its outer diameter %.4f (%+.3f), the "
               "outermost of all droplet particles at the wall %.4f (%+.3f)\n",
               rep.max_sheet_outer_spread_factor,
               (rep.max_sheet_outer_spread_factor - r.reference) / r.reference,
               rep.max_outer_spread_factor,
               (rep.max_outer_spread_factor - r.reference) / r.reference)
        << fmt("mass balance %.2e, energy balance %.2e (each within 1 %% asserted)\n",
               rep.outcome.mass_balance, rep.outcome.energy_balance)
        << fmt("time of max spread %.4g s after contact; particles %.0f (droplet %.0f); solid "
               "fraction of the drop at the end %.3f; contact gap %.2f dx; substrate edge "
               "reached %.0f\n",
               rep.max_spread_time, double(rep.particles), double(rep.droplet_particles),
               rep.solid_fraction, rep.contact_gap, rep.edge_reached ? 1.0 : 0.0)
        << (solidifying
                ? fmt("contact conduction at the time of max spread: substrate heat SPH %.4g J, "
                      "perfect-contact semi-infinite estimate over the same contact history %.4g "
                      "J (ratio %.3f); droplet liquid fraction %.3f\n",
                      q_sph, q_an, q_an > 0 ? q_sph / q_an : 0.0, liquid_at_max)
                : std::string())
        << "spread factor against time (t after contact [ms], xi):\n";
    const auto& t = rep.outcome.spread_time;
    const auto& x = rep.outcome.spread_factor;
    const std::size_t every = std::max<std::size_t>(1, t.size() / 16);
    for (std::size_t i = 0; i < t.size(); i += every) det << fmt("  %.3f  %.3f\n", 1e3 * t[i], x[i]);
    det << "properties: data/materials/tin.toml and stainless_steel_304.toml (each value with "
           "its source). The SPH model has no contact-angle model (s_fluid_wall = 0). No "
           "measured spread-against-time points were found through the search tools; the "
           "experiment is Aziz & Chandra (2000), photographs in Pasandideh-Fard et al. (1998).\n";
    r.details = det.str();
    write_spread_plot(solidifying ? "splat-tin-solidifying" : "splat-tin-isothermal",
                      solidifying ? "tin 2.7 mm 1 m/s on steel at 25 C"
                                  : "tin 2.7 mm 1 m/s on steel at 240 C",
                      t, x, {{"PF 1998 (solid.)", pf98}, {"PF 1996 (isoth.)", pf96}});
    return r;
}

// Free-drop check of the tin runs' surface tension: start amplitude (pole speed / (ω_L R),
// a linear mode: (a² − b²)/R² = 0.24 at the first maximum) and length (Lamb periods)
constexpr double kFreeDropAmplitude = 0.08;
constexpr double kFreeDropPeriods = 2.0;

ValidationResult free_drop_case(int resolution) {
    ValidationResult r;
    r.metric = "effective surface tension of the splat model (l = 2 free-drop frequency, Lamb "
               "1932) / sigma of tin, and the deformation the drop keeps";
    r.tolerance = 0.10;
    FreeDropOptions fo;
    fo.material = "tin";
    fo.diameter = kTinD;
    fo.impact_speed = kTinV;
    fo.amplitude = kFreeDropAmplitude;
    fo.periods = kFreeDropPeriods;
    // the tin cases' flow model: their options but for the substrate (none here)
    fo.run = quick(3, resolution, StopRule::max_spread);
    const TensionCalibration cal = tension_calibration("tin", 3, resolution);
    fo.run.surface_tension_factor = cal.factor;
    fo.run.mushy_viscosity = kTinMushyViscosity;  // liquid throughout: the plain viscosity
    const FreeDropResult f = free_drop_oscillation(fo);
    r.value = f.sigma_effective;
    r.reference = f.sigma;
    r.error = std::abs(f.sigma_effective - f.sigma) / f.sigma;
    // a liquid returns to the sphere: the kept deformation within 10 % of the linear first peak
    const double peak_lamb = 3.0 * kFreeDropAmplitude;
    const double quarter = 0.5 * constants::pi / f.omega_lamb;
    r.passed = r.error <= r.tolerance && std::abs(f.offset_end) <= r.tolerance * peak_lamb;
    std::ostringstream det;
    det << "3D free tin drop, d = 2.7 mm, " << resolution << " particles per diameter ("
        << f.particles << "), the flow terms, sound speed (" << fo.run.sound_speed_factor
        << " x 1 m/s) and settings of splat-tin-*; no substrate, no gravity; started with the "
           "l = 2 potential flow u = e w_L (-x, -y, 2z), pole speed "
        << kFreeDropAmplitude << " w_L R; " << f.steps << " steps, " << fmt("%.1f", f.cpu_s)
        << " s CPU\n"
        << fmt("pairwise surface tension given %.4g x sigma ", cal.factor)
        << (cal.measured.empty() ? std::string("(no calibration for this resolution)")
                                 : std::string("(data/impact/splat_surface_tension.toml)"))
        << "; mushy-zone viscosity " << mushy_viscosity_text(fo.run)
        << " (liquid fraction 1 throughout: the plain viscosity)\n"
        << fmt("sigma (data/materials/tin.toml) %.4g N/m, rho %.5g kg/m^3, R %.4g m: Lamb "
               "w_L = sqrt(8 sigma/(rho R^3)) = %.5g rad/s, quarter period %.4g s, viscous "
               "damping 5 nu/R^2 = %.3g 1/s\n",
               f.sigma, f.density, f.radius, f.omega_lamb, quarter, f.damping_viscous)
        << fmt("fit Q = c0 + c1 t + exp(-g t)(A cos w t + B sin w t): w %.5g rad/s, g %.4g 1/s, "
               "rms residual %.3f of the amplitude -> sigma_eff = rho R^3 (w^2 + g^2)/8 = %.4g "
               "N/m (%.3f sigma)\n",
               f.omega, f.damping, f.fit_residual, f.sigma_effective, f.sigma_effective / f.sigma)
        << fmt("(a^2 - b^2)/R^2: first maximum %.3f at %.4g s (linear inviscid: %.3f at %.4g s); "
               "kept at the end (fitted offset) %.3f (a liquid: 0, asserted within %.3f)\n",
               f.first_peak, f.first_peak_time, peak_lamb, quarter, f.offset_end,
               r.tolerance * peak_lamb)
        << "Q(t) = sum m (z^2 - (x^2 + y^2)/2) / sum m about the centre of mass, in R^2/5:\n";
    const std::size_t every = std::max<std::size_t>(1, f.t.size() / 16);
    for (std::size_t i = 0; i < f.t.size(); i += every)
        det << fmt("  %.4f ms  %.4f\n", 1e3 * f.t[i], f.q[i] * 5 / (f.radius * f.radius));
    r.details = det.str();
    return r;
}

std::vector<BenchResult> bench_ysz_3d(int threads, int repeats) {
    std::vector<BenchResult> out;
    BenchResult b;
    b.bench = "impact-ysz-3d";
    b.threads = threads;
    b.repeats = repeats;
    b.item = "particle-step";
    b.variant = "3D YSZ 4 um 150 m/s 3000 K on steel 300 K, 20 particles/d, to full solid";
    SplatReport rep;
    const int before = omp_get_max_threads();
    omp_set_num_threads(threads);
    b.wall_s = median_wall_time(repeats, [&] {
        rep = one_drop("ysz", 4e-6, 150, 3000, "stainless_steel_304", 300, 3, 20,
                       StopRule::solidified, "bench-ysz-3d");
    });
    omp_set_num_threads(before);
    b.items = static_cast<double>(rep.particles) *
              static_cast<double>(rep.flow_steps + rep.conduction_steps);
    b.us_per_item = b.items > 0 ? 1e6 * b.wall_s / b.items : 0;
    std::printf("impact-ysz-3d: %zu particles (%zu droplet), %lld flow steps (%.1f s) + %lld "
                "conduction steps (%.1f s), solidification time %.4g s, xi_max %.3f (outermost "
                "%.3f), final %.3f, mass/energy balance %.2e/%.2e, wall %.1f s\n",
                rep.particles, rep.droplet_particles, static_cast<long long>(rep.flow_steps),
                rep.flow_wall_s, static_cast<long long>(rep.conduction_steps),
                rep.conduction_wall_s, rep.outcome.solidification_time,
                rep.outcome.max_spread_factor, rep.max_outer_spread_factor,
                rep.outcome.final_spread_factor, rep.outcome.mass_balance,
                rep.outcome.energy_balance, b.wall_s);
    out.push_back(b);
    return out;
}

}  // namespace

double pasandideh_fard_spread(double we, double re, double ste, double pe, double contact_angle,
                              bool solidification) {
    double den = 3.0 * (1.0 - std::cos(contact_angle)) + 4.0 * we / std::sqrt(re);
    if (solidification && ste > 0) den += we * std::sqrt(3.0 * ste / (4.0 * pe));
    return std::sqrt((we + 12.0) / den);
}

ValidationResult validate_tin_solidifying(int resolution) { return spread_case(true, resolution); }
ValidationResult validate_tin_free_drop(int resolution) { return free_drop_case(resolution); }
ValidationResult validate_tin_isothermal(int resolution) { return spread_case(false, resolution); }

double roisman_spread(double we, double re) {
    return 0.87 * std::pow(re, 0.2) - 0.40 * std::pow(re, 0.4) / std::sqrt(we);
}

double madejski_spread(double re) { return 1.2941 * std::pow(re, 0.2); }

ValidationResult validate_ysz_velocity(int dimension, int resolution) {
    ValidationResult r;
    r.metric = "largest relative distance of xi_max outside the band of the published formulas "
               "(PF 1998 with solidification .. Madejski 1976), 50/100/200 m/s";
    // The issue asks for the comparison with Pasandideh-Fard et al. (1998) to be stated, not
    // met. At these Reynolds numbers (33-131) the published estimates disagree by a factor of
    // about 2 (PF's boundary layer 2d/sqrt(Re) is as thick as the splat), so the pass rule is
    // the band they span, widened by the 10 % the tin case is held to.
    r.tolerance = 0.10;
    std::ostringstream det;
    det << dimension << "D, " << resolution << " particles per diameter, YSZ 4 um, 3000 K on "
        << "stainless steel at 300 K (diameter and temperatures assumed: the thesis' chapter 5 "
        << "and its figure 5.11 are not in the seed text), substrate pressure "
        << SplatRunOptions{}.substrate_pressure << "\n"
        << "v [m/s]  We      Re      Ste    Pe      xi SPH  PF98   PF96   Roisman Madejski  "
           "SPH-PF98  xi outermost  xi sheet outer  detached  pieces  splashed\n";
    const double th = kYszContactAngleDeg * constants::pi / 180.0;
    bool all_balanced = true;
    double worst_balance = 0;
    for (const double v : {50.0, 100.0, 200.0}) {
        const SplatReport rep = one_drop("ysz", 4e-6, v, 3000, "stainless_steel_304", 300,
                                         dimension, resolution, StopRule::max_spread, "ysz-v");
        const Groups g = groups("ysz", 4e-6, v, 300);
        const double pf98 = pasandideh_fard_spread(g.we, g.re, g.ste, g.pe, th, true);
        const double pf96 = pasandideh_fard_spread(g.we, g.re, g.ste, g.pe, th, false);
        const double ro = roisman_spread(g.we, g.re), ma = madejski_spread(g.re);
        const double xi = rep.outcome.max_spread_factor;
        all_balanced = all_balanced && balanced(rep.outcome);
        worst_balance = std::max({worst_balance, rep.outcome.mass_balance,
                                  rep.outcome.energy_balance});
        const double lo = std::min({pf98, pf96, ro, ma}), hi = std::max({pf98, pf96, ro, ma});
        const double e = xi < lo ? (lo - xi) / lo : xi > hi ? (xi - hi) / hi : 0.0;
        det << fmt("%5.0f  %7.4g %7.4g %6.3f %7.4g", v, g.we, g.re, g.ste, g.pe)
            << fmt("  %6.3f  %5.3f  %5.3f  %5.3f   %5.3f    %+.3f", xi, pf98, pf96, ro, ma,
                   (xi - pf98) / pf98)
            << fmt("    %7.3f      %7.3f       %7.4f  %6.0f  %8.0f\n", rep.max_outer_spread_factor,
                   rep.max_sheet_outer_spread_factor, rep.detached_fraction, double(rep.pieces),
                   rep.outcome.splashed ? 1.0 : 0.0);
        if (e >= r.error) {
            r.error = e;
            r.value = xi;
            r.reference = xi < lo ? lo : hi;
        }
    }
    det << "PF98: Pasandideh-Fard et al., IJHMT 41 (1998) 2929; PF96: Phys. Fluids 8 (1996) 650 "
           "(isothermal); Roisman, Phys. Fluids 21 (2009) 052104: 0.87 Re^0.2 - 0.40 Re^0.4 "
           "We^-0.5 (isothermal); Madejski, IJHMT 19 (1976) 1009: 1.2941 Re^0.2 (his "
           "model's limit for large We without solidification)\n"
        << "properties: data/materials/ysz.toml (Pasandideh-Fard et al. 2002 values, marked NOT "
           "VERIFIED there), theta_a = 140 deg assumed; xi SPH (the pass rule): area-equivalent "
           "diameter of the contact sheet (largest connected piece of wetted cells, holes "
           "filled); xi outermost: 2 r_max + dx of every droplet particle at the wall (set by "
           "splashed and sparse edge particles); detached: droplet mass outside the largest "
           "connected piece at the end\n";
    det << fmt("largest mass or energy balance error %.2e (within 1 %% asserted)\n", worst_balance);
    r.passed = r.error <= r.tolerance && all_balanced;
    r.details = det.str();
    return r;
}

ValidationResult validate_ysz_velocity(int resolution) {
    return validate_ysz_velocity(3, resolution);
}

namespace {

//! Observed order of convergence p of three values f at spacings h (coarse to fine; any
//! ratios): the root of (f1 − f2)/(f2 − f3) = (h1^p − h2^p)/(h2^p − h3^p) by bisection on
//! p in [0.05, 10]. NaN when the differences change sign (not monotone) or no root is there.
double observed_order(const std::array<double, 3>& h, const std::array<double, 3>& f) {
    const double d12 = f[0] - f[1], d23 = f[1] - f[2];
    if (d12 == 0 || d23 == 0 || (d12 > 0) != (d23 > 0)) return std::nan("");
    const double target = d12 / d23;
    auto g = [&](double p) {
        return (std::pow(h[0], p) - std::pow(h[1], p)) / (std::pow(h[1], p) - std::pow(h[2], p)) -
               target;
    };
    double lo = 0.05, hi = 10;
    if ((g(lo) > 0) == (g(hi) > 0)) return std::nan("");
    for (int k = 0; k < 100; ++k) {
        const double mid = 0.5 * (lo + hi);
        ((g(mid) > 0) == (g(lo) > 0) ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

//! Time average of a sampled series over [0, t_end] (trapezoids; the series linearly
//! interpolated at t_end, values before 0 left out). NaN when the samples end before t_end.
double time_average(const std::vector<double>& t, const std::vector<double>& q, double t_end) {
    double sum = 0;
    for (std::size_t i = 1; i < t.size(); ++i) {
        const double a = std::max(t[i - 1], 0.0), b = std::min(t[i], t_end);
        if (b <= a) {
            if (t[i - 1] >= t_end) break;
            continue;
        }
        auto at = [&](double x) {
            const double w = (x - t[i - 1]) / (t[i] - t[i - 1]);
            return q[i - 1] + w * (q[i] - q[i - 1]);
        };
        sum += 0.5 * (at(a) + at(b)) * (b - a);
    }
    if (t.empty() || t.back() < t_end) return std::nan("");
    return sum / t_end;
}

//! Value of a sampled series at time x (linear interpolation; NaN outside the samples).
double sample_at(const std::vector<double>& t, const std::vector<double>& q, double x) {
    for (std::size_t i = 1; i < t.size(); ++i)
        if (t[i - 1] <= x && x <= t[i])
            return t[i] > t[i - 1]
                       ? q[i - 1] + (x - t[i - 1]) / (t[i] - t[i - 1]) * (q[i] - q[i - 1])
                       : q[i];
    return std::nan("");
}

}  // namespace

double observed_convergence_order(const std::array<double, 3>& h, const std::array<double, 3>& f) {
    return observed_order(h, f);
}

namespace {

// Window of the averaged heat flux at the impact point in the convergence case: the spreading
// and the first cooling, 10 d/v after contact (d/v = 40 ns for the 6 um drop at 150 m/s)
constexpr double kFluxWindowImpactTimes = 10.0;
// Radius of the heat-flux probe at the impact point in the convergence case, fixed in units of
// d so that every resolution averages over the same area (the run's default, 1.5 dx, is a probe
// of nine particles whose area shrinks with dx); 1.5 dx at 12/d, the coarsest the case runs.
constexpr double kFluxProbeRadius = 0.125;
// Early window of the averaged heat flux, 2.5 d/v: the solid front of the 1D reference below,
// 2 λ sqrt(a t) = 0.36 um at its end, is still inside the splat's centre (about 0.65 um thick)
constexpr double kEarlyWindowImpactTimes = 2.5;

//! 1D reference of the heat flux at the impact point: a melt at its melting point T_m in z > 0
//! freezing on a semi-infinite substrate at T_s in z < 0, perfect contact (the Neumann-type
//! solution of Carslaw & Jaeger, Conduction of Heat in Solids, 2nd ed. 1959, ch. XI, for a
//! liquid in x > 0 on a solid of another material in x < 0; as quoted in Crank, Free and
//! Moving Boundary Problems, 1984, §3.2). The solid layer grows as s = 2 λ sqrt(a_d t), the
//! contact temperature T_c is constant and the flux into the substrate is
//! q = e_s (T_c − T_s) / sqrt(π t) (e = sqrt(k ρ c)), from
//!   c_d (T_m − T_c) / L = sqrt(π) λ exp(λ²) erf(λ)   (Stefan condition at the front),
//!   e_d (T_m − T_c) / erf(λ) = e_s (T_c − T_s)      (flux continuity at the contact).
//! The melt's superheat is left out. Valid while the splat is thicker than s and its contact
//! started at t = 0.
struct ContactReference {
    double lambda = 0, t_contact = 0, e_sub = 0, t_sub = 0;
    //! mean flux over [0, t] [W/m²]
    [[nodiscard]] double mean_flux(double t) const {
        return 2 * e_sub * (t_contact - t_sub) / std::sqrt(constants::pi * t);
    }
};
ContactReference contact_reference(const std::string& melt, const std::string& sub,
                                   double t_sub) {
    const Material& m = MaterialDatabase::builtin().condensed(melt);
    const Material& s = MaterialDatabase::builtin().condensed(sub);
    const double kd = m.solid("conductivity"), cd = m.solid("heat_capacity");
    const double ed = std::sqrt(kd * m.solid("density") * cd);
    const double es =
        std::sqrt(s.solid("conductivity") * s.solid("density") * s.solid("heat_capacity"));
    const double tm = m.phase_change("melting_point"), L = m.phase_change("latent_heat_fusion");
    auto tc_of = [&](double lam) {
        return tm - L / cd * std::sqrt(constants::pi) * lam * std::exp(lam * lam) * std::erf(lam);
    };
    auto g = [&](double lam) {
        const double tc = tc_of(lam);
        return ed * (tm - tc) / std::erf(lam) - es * (tc - t_sub);
    };
    // g < 0 for small λ (T_c near T_m), > 0 once T_c has dropped to T_s
    double lo = 1e-9, hi = 10;
    for (int k = 0; k < 200; ++k) {
        const double mid = 0.5 * (lo + hi);
        ((g(mid) > 0) == (g(lo) > 0) ? lo : hi) = mid;
    }
    ContactReference r;
    r.lambda = 0.5 * (lo + hi);
    r.t_contact = tc_of(r.lambda);
    r.e_sub = es;
    r.t_sub = t_sub;
    return r;
}

}  // namespace

ValidationResult validate_ysz_solidification(int dimension, const std::vector<int>& resolutions) {
    // thesis figures 5.12-5.13: a drop of 3 um radius, 150 m/s, 3000 K on steel at 300 K
    ValidationResult r;
    r.metric = "largest relative change between the two finest resolutions of the "
               "solidification time (the splat fully solid) and the mean heat flux at the impact "
               "point over 10 d/v";
    // a convergence check: the finest two resolutions agree to 10 % (no published figure: the
    // thesis' chapter 5 is not in the seed text)
    r.tolerance = 0.10;
    std::ostringstream det;
    const double d = 6e-6, v = 150;
    const double window = kFluxWindowImpactTimes * d / v;
    det << dimension << "D YSZ drop 6 um (radius 3 um), 150 m/s, 3000 K on stainless steel 304 at "
        << "300 K, to full solidification; substrate pressure " << SplatRunOptions{}.substrate_pressure
        << "\n"
        << "t_solid: the splat (the droplet particles attached to the substrate) fully solid, "
           "i.e. its last particle's liquid fraction reaches 0 (the thesis' solidification "
           "time); t50/t90/t99: the times by which 50/90/99 % of the splat's mass is solid; "
           "last: height z and distance r from the impact point of the particle that freezes "
           "last, /d, and its droplet neighbours within 1.5 dx\n"
        << fmt("q_mean: heat flux at the impact point (heat_flux.csv; probe: top-layer "
               "substrate particles within %.3f d of it) averaged over the first %.0f d/v = "
               "%.3g s after contact; Q_sub: heat in the substrate at that time; void: "
               "under-splat gap area\n",
               kFluxProbeRadius, kFluxWindowImpactTimes, window)
        << "res/d  particles  t50 [us]  t90 [us]  t99 [us]  t_solid [us]  last z/d  r/d  nb"
           "  peak q [W/m2]  at t v/d  q_early [W/m2]  q_mean [W/m2]  Q_sub [J/m^(3-D)]"
           "  void [d^2]  gap [dx]  xi_max  CPU [s]\n";
    std::vector<double> ts, t50, t90, t99, qs, qm, qe, qsub, hs;
    const double early = kEarlyWindowImpactTimes * d / v;
    const ContactReference ref = contact_reference("ysz", "stainless_steel_304", 300);
    bool all_balanced = true, all_solid = true;
    double worst_balance = 0;
    for (const int res : resolutions) {
        std::vector<double> tt, qq, ee;
        const std::clock_t c0 = std::clock();
        SplatRunOptions opt = quick(dimension, res, StopRule::solidified);
        opt.flux_probe_radius = kFluxProbeRadius;
        const SplatReport rep = run_scratch(
            single("ysz", d, v, 3000, "stainless_steel_304", 300), opt, "ysz-solid",
            [&](const std::filesystem::path& dir) {
                // heat_flux.csv: time_since_contact_s,stage,heat_flux_W_per_m2,substrate_heat_J
                std::ifstream in(dir / "heat_flux.csv");
                std::string line;
                std::getline(in, line);
                while (std::getline(in, line)) {
                    std::stringstream ls(line);
                    std::vector<std::string> c;
                    for (std::string f; std::getline(ls, f, ',');) c.push_back(f);
                    if (c.size() != 4) continue;
                    tt.push_back(std::stod(c[0]));
                    qq.push_back(std::stod(c[2]));
                    ee.push_back(std::stod(c[3]));
                }
            });
        const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
        const auto& o = rep.outcome;
        all_balanced = all_balanced && balanced(o);
        all_solid = all_solid && o.solidification_time > 0;
        worst_balance = std::max({worst_balance, o.mass_balance, o.energy_balance});
        ts.push_back(o.solidification_time);
        t50.push_back(rep.solid_time_50);
        t90.push_back(rep.solid_time_90);
        t99.push_back(rep.solid_time_99);
        qs.push_back(o.peak_heat_flux);
        qm.push_back(time_average(tt, qq, window));
        qe.push_back(time_average(tt, qq, early));
        qsub.push_back(sample_at(tt, ee, window));
        hs.push_back(1.0 / res);
        det << fmt("%4.0f  %9.0f  %8.4f  %8.4f  %8.4f  %12.4f", double(res), double(rep.particles),
                   1e6 * rep.solid_time_50, 1e6 * rep.solid_time_90, 1e6 * rep.solid_time_99,
                   1e6 * o.solidification_time)
            << fmt("  %8.3f  %5.3f  %2.0f", rep.last_freeze_height, rep.last_freeze_radius,
                   double(rep.last_freeze_neighbours))
            << fmt("  %13.4g  %8.3g  %14.4g  %13.4g  %16.4g", o.peak_heat_flux,
                   rep.peak_heat_flux_time * v / d, qe.back(), qm.back(), qsub.back())
            << fmt("  %10.4f  %8.3f  %6.3f  %7.1f\n", o.void_volume, rep.contact_gap,
                   o.max_spread_factor, cpu);
    }
    const std::size_t n = ts.size();
    if (n >= 3) {
        const std::array<double, 3> h{hs[n - 3], hs[n - 2], hs[n - 1]};
        auto order = [&](const std::vector<double>& f) {
            return observed_order(h, {f[n - 3], f[n - 2], f[n - 1]});
        };
        det << fmt("observed order of convergence (three finest; nan: not monotone or no "
                   "root): t_solid %.2f, t50 %.2f, t90 %.2f, t99 %.2f, q_mean %.2f, Q_sub %.2f",
                   order(ts), order(t50), order(t90), order(t99), order(qm), order(qsub))
            << fmt(", q_early %.2f, peak q %.2f\n", order(qe), order(qs));
    }
    auto change = [&](const std::vector<double>& f) {
        return n >= 2 && f[n - 1] != 0 && std::isfinite(f[n - 1]) && std::isfinite(f[n - 2])
                   ? std::abs(f[n - 1] - f[n - 2]) / std::abs(f[n - 1])
                   : 1.0;
    };
    if (n >= 2 && all_solid) {
        r.value = ts[n - 1];
        r.reference = ts[n - 2];
        r.error = std::max(change(ts), change(qm));
        det << fmt("change between the two finest: t_solid %.3f, q_mean %.3f (the pass rule); "
                   "t50 %.3f, t90 %.3f, t99 %.3f; peak q %.3f; ",
                   change(ts), change(qm), change(t50), change(t90), change(t99), change(qs))
            << fmt("Q_sub %.3f\n", change(qsub));
    } else {
        r.error = 1;
        det << "a run did not reach full solidification\n";
    }
    det << fmt("1D reference (Neumann-type solution, melt at T_m freezing on semi-infinite "
               "steel, perfect contact; Carslaw & Jaeger 1959 ch. XI): lambda %.4f, contact "
               "temperature %.1f K, mean flux over %.1f d/v %.4g W/m2, over %.0f d/v %.4g W/m2",
               ref.lambda, ref.t_contact, kEarlyWindowImpactTimes, ref.mean_flux(early),
               kFluxWindowImpactTimes, ref.mean_flux(window));
    if (n >= 1)
        det << fmt("; finest SPH against it: q_early %+.3f, q_mean %+.3f (the 1D solution holds "
                   "while the splat is thicker than the solid layer: to about 2.5 d/v)\n",
                   (qe[n - 1] - ref.mean_flux(early)) / ref.mean_flux(early),
                   (qm[n - 1] - ref.mean_flux(window)) / ref.mean_flux(window));
    else
        det << "\n";
    det << fmt("largest mass or energy balance error %.2e (within 1 %% asserted)\n", worst_balance);
    r.passed = r.error <= r.tolerance && all_balanced;
    r.details = det.str();
    return r;
}

ValidationResult validate_step_table(int dimension, int resolution) {
    // thesis figures 5.18-5.19: a drop of 3 um radius at 150 m/s against steps at the impact
    // point, 2985 K and 3500 K; where voids form
    ValidationResult r;
    r.metric = "runs completed with mass conserved (the table is the result; no published "
               "void figures: the thesis' chapter 5 is not in the seed text)";
    r.tolerance = 1e-12;
    std::ostringstream det;
    det << dimension << "D YSZ drop 6 um, 150 m/s, on stainless steel 304 at 300 K, step up at "
        << "the impact point (x > 0 raised), " << resolution << " particles per diameter, to "
        << "full solidification, substrate pressure extrapolated (Adami et al. 2012, holding "
        << "tension, with density diffusion)\n"
        << "void on the lower side (x < 0) and on the step (x > 0): area [d^2] and the x/d "
           "span of the void cells\n"
        << "T [K]  step [um]  step/dx  void [d^2]  lower: void  x/d from..to    step: void  "
           "x/d from..to    xi_max  pieces  splashed  t_solid [us]  energy bal.  CPU [s]\n";
    const double d = 6e-6, v = 150;
    double worst = 0, worst_energy = 0;
    for (const double tdrop : {2985.0, 3500.0})
        for (const double step : {0.0, 0.12e-6, 0.24e-6, 0.36e-6, 0.54e-6}) {
            SplatScene sc = single("ysz", d, v, tdrop, "stainless_steel_304", 300);
            if (step > 0) {
                sc.shape.kind = SubstrateShape::Kind::step;
                sc.shape.step_height = step;
                sc.shape.step_distance = 0;
            }
            // per side (0: x < 0, the lower surface; 1: x > 0, the step): void area, span
            std::array<double, 2> vol{0, 0}, xlo{1e300, 1e300}, xhi{-1e300, -1e300};
            SplatRunOptions opt = quick(dimension, resolution, StopRule::solidified);
            // the relaxed substrate explodes at 50/d (2D flat, 2985 K: a fluid particle at the
            // splat's edge reaches 29 km/s after 1170 steps); the extrapolated pressure (the
            // default) runs through
            opt.substrate_pressure = "extrapolated";
            const std::clock_t c0 = std::clock();
            const SplatReport rep = run_scratch(
                sc, opt, "ysz-step",
                [&](const std::filesystem::path& dir) {
                    // thickness.csv: i,j,x/d,y/d,surface/d,thickness/d,gap/d
                    std::ifstream in(dir / "thickness.csv");
                    std::string line;
                    std::getline(in, line);
                    std::vector<std::vector<double>> rows;
                    while (std::getline(in, line)) {
                        std::stringstream ls(line);
                        std::vector<double> c;
                        for (std::string f; std::getline(ls, f, ',');) c.push_back(std::stod(f));
                        if (c.size() == 7) rows.push_back(c);
                    }
                    const double cell = rows.size() > 1 ? rows[1][2] - rows[0][2] : 0.0;
                    for (const auto& c : rows) {
                        if (!(c[6] > 0)) continue;
                        const int side = c[2] > 0 ? 1 : 0;
                        vol[side] += c[6] * cell;
                        xlo[side] = std::min(xlo[side], c[2]);
                        xhi[side] = std::max(xhi[side], c[2]);
                    }
                });
            const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
            const auto& o = rep.outcome;
            worst = std::max(worst, o.mass_balance);
            worst_energy = std::max(worst_energy, o.energy_balance);
            det << fmt("%5.0f  %8.2f  %7.2f  %10.4f", tdrop, 1e6 * step, step * resolution / d,
                       o.void_volume);
            for (int side = 0; side < 2; ++side) {
                if (xlo[side] <= xhi[side])
                    det << fmt("  %10.4f  %+6.3f..%+6.3f", vol[side], xlo[side], xhi[side]);
                else
                    det << "        none                ";
            }
            det << fmt("  %6.3f  %6.0f  %8.0f  %12.4f  %11.2e", o.max_spread_factor,
                       double(rep.pieces), o.splashed ? 1.0 : 0.0, 1e6 * o.solidification_time,
                       o.energy_balance)
                << fmt("  %7.1f\n", cpu);
        }
    r.value = worst;
    r.error = worst;
    // issue 5: every impact run within 1 % in energy as well
    r.passed = worst <= r.tolerance && worst_energy <= kBalanceTolerance;
    det << fmt("largest energy balance error %.2e (within 1 %% asserted)\n", worst_energy);
    det << "void: under-splat gap of at least 0.75 dx between the surface and the lowest "
           "droplet particle, summed over the thickness map (docs/formats.md)\n";
    r.details = det.str();
    return r;
}

ValidationResult validate_columns(int dimension, int resolution) {
    // thesis figures 5.20-5.26: 15 and 18 um drops at 250 m/s, 3173 K, on a patterned substrate
    // (the ridges of scenes/splat_columns_2d.toml: 2 um wide every 4 um, 2 um deep)
    ValidationResult r;
    r.metric = "runs completed with mass conserved (the fill table is the result; no published "
               "fill figures: the thesis' chapter 5 is not in the seed text)";
    r.tolerance = 1e-12;
    std::ostringstream det;
    det << dimension << "D YSZ drops at 250 m/s, 3173 K on stainless steel 304 at 300 K, ridges "
        << "2 um wide every 4 um, 2 um deep, " << resolution << " particles per diameter, to "
        << "full solidification\n"
        << "d [um]  gaps under the splat  filled fraction of their volume  xi_max  void [d^2]\n";
    double worst = 0, worst_energy = 0;
    for (const double d : {15e-6, 18e-6}) {
        SplatScene sc = single("ysz", d, 250, 3173, "stainless_steel_304", 300);
        sc.shape.kind = SubstrateShape::Kind::grooves;
        sc.shape.width = 2e-6;
        sc.shape.spacing = 4e-6;
        sc.shape.depth = 2e-6;
        double gap_sum = 0, depth_sum = 0;
        int gaps = 0;
        const SplatReport rep = run_scratch(
            sc, quick(dimension, resolution, StopRule::solidified), "ysz-columns",
            [&](const std::filesystem::path& dir) {
                std::ifstream in(dir / "thickness.csv");
                std::string line;
                std::getline(in, line);
                std::vector<std::vector<double>> rows;
                while (std::getline(in, line)) {
                    std::stringstream ls(line);
                    std::vector<double> c;
                    for (std::string f; std::getline(ls, f, ',');) c.push_back(std::stod(f));
                    if (c.size() == 7) rows.push_back(c);
                }
                // the splat's footprint: from the first to the last cell with material
                double x0 = 1e300, x1 = -1e300;
                for (const auto& c : rows)
                    if (c[5] > 0) {
                        x0 = std::min(x0, c[2]);
                        x1 = std::max(x1, c[2]);
                    }
                // gap cells (surface below 0) inside the footprint: the empty part of each is
                // the recorded gap, or the whole depth when no material is above it
                double last_x = -1e300;
                for (const auto& c : rows) {
                    if (c[2] < x0 || c[2] > x1 || c[4] >= 0) continue;
                    const double depth = -c[4];
                    depth_sum += depth;
                    gap_sum += c[5] > 0 ? std::min(c[6], depth) : depth;
                    if (c[2] - last_x > 1.5 * (rows.size() > 1 ? rows[1][2] - rows[0][2] : 1))
                        ++gaps;
                    last_x = c[2];
                }
            });
        worst = std::max(worst, rep.outcome.mass_balance);
        worst_energy = std::max(worst_energy, rep.outcome.energy_balance);
        det << fmt("%5.0f  %20.0f  %31.3f  %6.3f  %10.4f\n", 1e6 * d, double(gaps),
                   depth_sum > 0 ? 1 - gap_sum / depth_sum : 0.0,
                   rep.outcome.max_spread_factor, rep.outcome.void_volume);
    }
    r.value = worst;
    r.error = worst;
    // issue 5: every impact run within 1 % in energy as well
    r.passed = worst <= r.tolerance && worst_energy <= kBalanceTolerance;
    det << fmt("largest energy balance error %.2e (within 1 %% asserted)\n", worst_energy);
    r.details = det.str();
    return r;
}

ValidationResult validate_balance(int resolution) {
    ValidationResult r;
    r.metric = "largest of the mass and energy balance errors of a full impact-to-solid run";
    r.tolerance = 0.01;
    const SplatReport rep = one_drop("ysz", 4e-6, 150, 3000, "stainless_steel_304", 300, 2,
                                     resolution, StopRule::solidified, "balance");
    const auto& o = rep.outcome;
    r.value = std::max(o.mass_balance, o.energy_balance);
    r.error = r.value;
    r.reference = 0;
    // the run must also have reached full solidification
    r.passed = r.error <= r.tolerance && o.solidification_time > 0;
    std::ostringstream det;
    det << "2D, " << resolution << " particles per diameter, YSZ 4 um, 150 m/s, 3000 K on steel "
        << "at 300 K, to full solidification\n"
        << fmt("mass balance |dm|/m %.3e; energy balance |dE|/E_in %.3e (E_in %.4g J/m)\n",
               o.mass_balance, o.energy_balance, rep.energy_in)
        << fmt("SPH volume change %.3e; thickness-map volume / droplet volume %.4f\n",
               rep.volume_balance, rep.map_volume_ratio)
        << fmt("heat into the substrate %.4g J/m (%.3f of E_in)\n", rep.heat_to_substrate,
               rep.heat_to_substrate / rep.energy_in)
        << fmt("solidification time %.4g s, flow stage %.4g s (%.0f steps), conduction %.0f "
               "steps\n",
               o.solidification_time, rep.flow_end_time, double(rep.flow_steps),
               double(rep.conduction_steps))
        << fmt("xi_max %.3f, final %.3f, peak heat flux %.4g W/m2, void volume %.3g d^2\n",
               o.max_spread_factor, o.final_spread_factor, o.peak_heat_flux, o.void_volume);
    r.details = det.str();
    return r;
}

void register_cases(CaseRegistry& reg) {
    reg.add(ValidationCase{
        "splat-tin-solidifying", "impact",
        "3D tin drop 2.7 mm, 1 m/s, 240 degC on steel at 25 degC: max spread within 10 % of "
        "Pasandideh-Fard 1998",
        "Pasandideh-Fard et al., Int. J. Heat Mass Transfer 41 (1998) 2929 (energy balance with "
        "solidification); experiment Aziz & Chandra, IJHMT 43 (2000) 2841",
        [] { return validate_tin_solidifying(kTinResolution); },
        true});
    reg.add(ValidationCase{
        "splat-tin-isothermal", "impact",
        "3D tin drop 2.7 mm, 1 m/s, 240 degC on steel at 240 degC: max spread within 10 % of "
        "Pasandideh-Fard 1996",
        "Pasandideh-Fard et al., Phys. Fluids 8 (1996) 650",
        [] { return validate_tin_isothermal(kTinResolution); },
        true});
    reg.add(ValidationCase{
        "splat-tin-free-drop", "impact",
        "3D free tin drop 2.7 mm with the tin cases' flow model: l = 2 oscillation frequency "
        "within 10 % of Lamb's (effective surface tension) and back to a sphere",
        "H. Lamb, Hydrodynamics, 6th ed. (1932), sec. 275 (Rayleigh 1879): w^2 = 8 sigma/(rho R^3)",
        [] { return validate_tin_free_drop(kTinResolution); },
        true});
    reg.add(ValidationCase{
        "splat-ysz-velocity", "impact",
        "3D YSZ drops 4 um at 50/100/200 m/s: max spread against Pasandideh-Fard 1998",
        "Pasandideh-Fard et al., IJHMT 41 (1998) 2929; thesis figure 5.11",
        [] { return validate_ysz_velocity(10); },
        true});
    reg.add(ValidationCase{
        "splat-balance", "impact",
        "2D YSZ drop 4 um, 150 m/s, impact to full solidification: mass and energy within 1 %",
        "conservation (pairwise-conservative conduction; no particle removed)",
        [] { return validate_balance(20); }});
    reg.add(ValidationCase{
        "splat-ysz-solidification", "impact",
        "3D YSZ drop of 3 um radius, 150 m/s, 3000 K: solidification time and mean heat flux at "
        "the impact point at 12/16/20 particles per diameter, the finest two within 10 % "
        "(thesis figs 5.12-5.13)",
        "convergence in resolution (the thesis' values are not in the seed text)",
        [] { return validate_ysz_solidification(3, {12, 16, 20}); },
        true});
    reg.add(ValidationCase{
        "splat-step-table", "impact",
        "2D YSZ drop 6 um, 150 m/s at 2985/3500 K against steps of 0-0.54 um: where voids form "
        "(thesis figs 5.18-5.19)",
        "table only (the thesis' values are not in the seed text); mass conserved",
        [] { return validate_step_table(2, 50); },
        true});
    reg.add(ValidationCase{
        "splat-columns", "impact",
        "2D YSZ drops 15/18 um, 250 m/s, 3173 K on ridges 2 um wide every 4 um: filled fraction "
        "of the gaps (thesis figs 5.20-5.26)",
        "table only (the thesis' values are not in the seed text); mass conserved",
        [] { return validate_columns(2, 30); },
        true});
    reg.add(BenchCase{"impact-ysz-3d",
                      "3D YSZ drop 4 um, 150 m/s, 20 particles per diameter, impact to full "
                      "solidification (target <= 10 min on 2 cores)",
                      bench_ysz_3d});
}

}  // namespace spsim::impact::splat
