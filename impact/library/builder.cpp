#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <mutex>
#include <thread>

#include "builder_internal.hpp"
#include "spsim/core/config.hpp"
#include "spsim/core/errors.hpp"
#include "spsim/core/files.hpp"
#include "spsim/core/log.hpp"
#include "spsim/core/materials.hpp"
#include "spsim/core/rng.hpp"
#include "spsim/impact/heat/phase_change.hpp"
#include "spsim/impact/kernels.hpp"
#include "spsim/impact/library/library.hpp"

namespace spsim::impact::library {

LibraryConfig LibraryConfig::read(const config::Table& t) {
    using config::Bounds;
    LibraryConfig c;
    c.material = t.string("material", c.material,
                          "droplet material of every entry (data/materials name)");
    c.substrate = t.string("substrate", c.substrate,
                           "substrate material of every entry (data/materials name)");
    const MaterialDatabase& db = MaterialDatabase::builtin();
    if (!db.has_condensed(c.material)) t.fail("material", "must name a condensed material in data/materials");
    if (!db.has_condensed(c.substrate)) t.fail("substrate", "must name a condensed material in data/materials");
    auto axis = [&](const char* key, std::vector<double>& v, Bounds b, const char* unit,
                    const char* doc) {
        v = t.numbers(key, v, b, unit, doc);
        if (v.empty()) t.fail(key, "must hold at least one value");
        std::vector<double> s = v;
        std::sort(s.begin(), s.end());
        if (std::adjacent_find(s.begin(), s.end()) != s.end())
            t.fail(key, "must not hold a value twice");
    };
    axis("diameter", c.diameters, Bounds::positive(), "m", "grid axis: droplet diameters");
    axis("velocity", c.velocities, Bounds::positive(), "m/s",
         "grid axis: normal impact velocities");
    axis("droplet_temperature", c.droplet_temperatures, Bounds::positive(), "K",
         "grid axis: droplet temperatures at impact");
    axis("substrate_temperature", c.substrate_temperatures, Bounds::positive(), "K",
         "grid axis: substrate temperatures");
    axis("step_height", c.step_heights, Bounds::any(), "m",
         "grid axis: substrate step under the impact point (0: flat)");
    c.output = t.string("output", c.output, "library file name, in the run folder");
    if (c.output.empty() || c.output.find('/') != std::string::npos)
        t.fail("output", "must be a file name (no folder)");
    c.parallel = static_cast<int>(t.integer("parallel", c.parallel, Bounds::range(0, 4096),
                                            "entries run at once, each single-threaded; 0: one "
                                            "per core"));
    c.keep_runs = t.boolean("keep_runs", c.keep_runs,
                            "keep each entry's SPH output under library_runs/NNNNNN/");

    const config::Table s = t.table("sph", "numerics of every SPH run of the library");
    splat::SplatRunOptions& o = c.sph;
    o.write_particles = false;  // a library keeps outcomes, not particle series
    o.quiet = true;
    o.dimension = static_cast<int>(s.integer("dimension", o.dimension, Bounds::range(2, 3),
                                             "2 (cylinders per metre depth) or 3"));
    o.resolution = static_cast<int>(s.integer("resolution", o.resolution, Bounds::range(4, 400),
                                              "particles per droplet diameter"));
    o.kernel = s.string("kernel", o.kernel, "SPH kernel");
    const auto& kn = kernel_names();
    if (std::find(kn.begin(), kn.end(), o.kernel) == kn.end())
        s.fail("kernel", "must be one of the kernels of impact/kernels.hpp");
    o.smoothing_ratio = s.number("smoothing_ratio", o.smoothing_ratio, Bounds::range(1.0, 3.0),
                                 "1", "h / particle spacing");
    o.sound_speed_factor = s.number("sound_speed_factor", o.sound_speed_factor,
                                    Bounds::greater_than(1.0), "1",
                                    "sound speed / impact velocity");
    o.latent_method = s.string("latent_method", o.latent_method,
                               "latent-heat method (impact/heat/phase_change.hpp)");
    const auto& lm = heat::latent_method_names();
    if (std::find(lm.begin(), lm.end(), o.latent_method) == lm.end())
        s.fail("latent_method", "must be one of the latent-heat methods");
    const std::string stop = s.choice("stop", "solidified", {"solidified", "max_spread"},
                                      "end of a run: fully solid, or at maximum spread");
    o.stop = stop == "max_spread" ? splat::StopRule::max_spread : splat::StopRule::solidified;
    o.flow_stop_fraction = s.number("flow_stop_fraction", o.flow_stop_fraction,
                                    Bounds::range(0.0, 1.0), "1",
                                    "flow stage ends once kinetic energy < this x initial");
    o.max_flow_time = s.number("max_flow_time", o.max_flow_time, Bounds::nonnegative(), "s",
                               "longest flow stage; 0: 30 d/v");
    o.max_time = s.number("max_time", o.max_time, Bounds::nonnegative(), "s",
                          "longest run; 0: no limit");
    o.max_conduction_steps =
        static_cast<int>(s.integer("max_conduction_steps", o.max_conduction_steps,
                                   Bounds::range(1, 1e9), "conduction-only steps at most"));
    o.map_cell = s.number("map_cell", o.map_cell, Bounds::positive(), "1",
                          "thickness map cell / particle spacing");
    o.substrate_width = s.number("substrate_width", o.substrate_width, Bounds::positive(), "1",
                                 "substrate width / (spread estimate x d)");
    o.substrate_depth = s.number("substrate_depth", o.substrate_depth, Bounds::positive(), "1",
                                 "substrate depth / d");
    o.max_steps = s.integer("max_steps", o.max_steps, Bounds::nonnegative(),
                            "flow steps per run at most; 0: no limit");
    o.substrate_pressure = s.choice("substrate_pressure", o.substrate_pressure,
                                    {"relaxed", "none", "dynamic", "extrapolated"},
                                    "substrate particles' pressure (as impact.splat.substrate."
                                    "pressure)");
    o.substrate_relaxation = s.number("substrate_relaxation", o.substrate_relaxation,
                                      Bounds::positive(), "1",
                                      "substrate_pressure = relaxed: relaxation time / (h/c)");
    o.wall_tension = s.boolean("wall_tension", o.wall_tension,
                               "substrate_pressure = extrapolated: the wall holds tension "
                               "(as impact.splat.substrate.wall_tension)");
    o.density_diffusion = s.boolean("density_diffusion", o.density_diffusion,
                                    "substrate_pressure = extrapolated: density diffusion term "
                                    "(as impact.splat.substrate.density_diffusion)");
    o.write_particles = s.boolean("write_particles", o.write_particles,
                                  "write each run's particle series (with keep_runs)");
    o.mushy_viscosity = s.choice("mushy_viscosity", o.mushy_viscosity,
                                 {"none", "linear", "kozeny"},
                                 "mushy-zone viscosity law (as impact.splat.thermal."
                                 "mushy_viscosity; thesis 2.7.3)");
    c.sph_text = options_text(o);
    return c;
}

std::string options_text(const splat::SplatRunOptions& o) {
    // Every option that changes a run's outcome, resolved (defaults included), so a changed
    // default also changes the entries' hashes. Output-only options (particles, snapshots,
    // threads, quiet) are left out.
    using config::format_number;
    std::string t = "dimension=" + std::to_string(o.dimension) +
                    ";resolution=" + std::to_string(o.resolution) + ";kernel=" + o.kernel +
                    ";smoothing_ratio=" + format_number(o.smoothing_ratio) +
                    ";sound_speed_factor=" + format_number(o.sound_speed_factor) + ";terms=";
    for (const auto& n : o.terms) t += n + ",";
    // the term settings by name and value (none in a library read from a scene, where the
    // text stays "term_settings=0" as before, so existing entries keep their hashes)
    t += ";term_settings=" + std::to_string(o.term_settings.size());
    for (const auto& g : o.term_settings) {
        t += ":" + g.name + "{";
        for (const auto& [key, value] : g.values) t += key + "=" + format_number(value) + ",";
        t += "}";
    }
    t += ";latent_method=" + o.latent_method +
         ";latent_half_width=" + format_number(o.latent_half_width) +
         ";lattice_correction=" + std::to_string(o.lattice_correction) +
         ";mushy_viscosity=" + splat::mushy_viscosity_text(o) +  // law and its parameters
         ";stop=" + std::to_string(static_cast<int>(o.stop)) +
         ";flow_stop_fraction=" + format_number(o.flow_stop_fraction) +
         ";max_flow_time=" + format_number(o.max_flow_time) +
         ";max_time=" + format_number(o.max_time) +
         ";implicit_conduction=" + std::to_string(o.implicit_conduction) +
         ";implicit_step_factor=" + format_number(o.implicit_step_factor) +
         ";max_conduction_steps=" + std::to_string(o.max_conduction_steps) +
         ";substrate_width=" + format_number(o.substrate_width) +
         ";substrate_depth=" + format_number(o.substrate_depth) +
         ";map_cell=" + format_number(o.map_cell) + ";max_steps=" + std::to_string(o.max_steps) +
         ";substrate_pressure=" + o.substrate_pressure +
         ";substrate_relaxation=" + format_number(o.substrate_relaxation) +
         ";wall_tension=" + std::to_string(o.wall_tension) +
         ";density_diffusion=" + std::to_string(o.density_diffusion);
    return t;
}

std::vector<splats::SplatConditions> LibraryConfig::grid() const {
    std::vector<splats::SplatConditions> g;
    for (double d : diameters)
        for (double v : velocities)
            for (double td : droplet_temperatures)
                for (double ts : substrate_temperatures)
                    for (double h : step_heights) {
                        splats::SplatConditions c;
                        c.material = material;
                        c.substrate = substrate;
                        c.diameter = d;
                        c.velocity_normal = v;
                        c.droplet_temperature = td;
                        c.substrate_temperature = ts;
                        c.step_height = h;
                        g.push_back(c);
                    }
    return g;
}

std::string entry_hash(const splats::SplatConditions& c, const std::string& context) {
    std::string all = "spsim-splat-entry\x1f" + c.material + "\x1f" + c.substrate;
    for (double x : {c.diameter, c.velocity_normal, c.droplet_temperature,
                     c.substrate_temperature, c.step_height})
        all += "\x1f" + config::format_number(x);
    all += "\x1f" + context;
    char out[33];
    std::snprintf(out, sizeof out, "%016llx%016llx",
                  static_cast<unsigned long long>(stable_hash(all)),
                  static_cast<unsigned long long>(stable_hash("splat\x1e" + all)));
    return out;
}

namespace detail {

std::string spread_text(const splats::SplatOutcome& o) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", o.final_spread_factor);
    return buf;
}

void check_balance(std::size_t k, const splats::SplatEntry& e, BuildResult& r) {
    if (splat::balanced(e.outcome)) return;
    char buf[96];
    std::snprintf(buf, sizeof buf, "mass %.3g, energy %.3g", e.outcome.mass_balance,
                  e.outcome.energy_balance);
    const std::string note = "entry " + std::to_string(k + 1) + " (" + entry_label(e.conditions) +
                             "): " + buf;
    log_warning("library: balance beyond " + config::format_number(splat::kBalanceTolerance) +
                " in " + note);
    r.unbalanced.push_back(note);
}

std::string entry_label(const splats::SplatConditions& c) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "d %.3g um, v %.4g m/s, T %.4g K on %.4g K%s", c.diameter * 1e6,
                  c.velocity_normal, c.droplet_temperature, c.substrate_temperature,
                  c.step_height != 0 ? (", step " + config::format_number(c.step_height * 1e6) +
                                        " um")
                                           .c_str()
                                     : "");
    return buf;
}

Plan make_plan(const LibraryConfig& cfg, const std::filesystem::path& file,
               const BuildOptions& opt) {
    Plan p;
    p.grid = cfg.grid();
    p.slots.resize(p.grid.size());
    p.lib.material = cfg.material;
    p.lib.substrate = cfg.substrate;
    p.lib.diameters = cfg.diameters;
    p.lib.velocities = cfg.velocities;
    p.lib.droplet_temperatures = cfg.droplet_temperatures;
    p.lib.substrate_temperatures = cfg.substrate_temperatures;
    p.lib.step_heights = cfg.step_heights;
    splats::SplatLibrary old;
    if (std::filesystem::exists(file)) old = splats::read_library(file);
    for (std::size_t k = 0; k < p.grid.size(); ++k) {
        const std::string h = entry_hash(p.grid[k], opt.hash_context);
        if (const splats::SplatEntry* e = old.find(h)) {
            p.slots[k] = *e;
            ++p.reused;
        } else {
            p.todo.push_back(k);
        }
    }
    return p;
}

void Plan::write(const std::filesystem::path& file, const std::string& version) {
    lib.entries.clear();
    for (const auto& s : slots)
        if (s) lib.entries.push_back(*s);
    splats::write_library(file, lib, version);
}

splats::SplatEntry run_entry(const Plan& p, std::size_t k, const Runner& runner,
                             const BuildOptions& opt) {
    splats::SplatEntry e;
    e.conditions = p.grid[k];
    e.input_hash = entry_hash(e.conditions, opt.hash_context);
    char name[32];
    std::snprintf(name, sizeof name, "%06zu", k);
    const std::filesystem::path dir =
        (opt.work_dir.empty() ? std::filesystem::temp_directory_path() / "spsim_library"
                              : opt.work_dir) /
        name;
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
    ensure_directory(dir);
    const auto t0 = std::chrono::steady_clock::now();
    try {
        e.outcome = runner(e.conditions, dir);
    } catch (...) {
        if (!opt.keep_runs) std::filesystem::remove_all(dir, ec);
        throw;
    }
    if (e.outcome.wall_s <= 0)
        e.outcome.wall_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!opt.keep_runs) std::filesystem::remove_all(dir, ec);
    return e;
}

int resolve_parallel(int wanted, std::size_t todo) {
    // omp_get_max_threads: the cores spsim may use (--threads, OMP_NUM_THREADS, or all)
    int p = wanted > 0 ? wanted : std::max(1, omp_get_max_threads());
    return std::max(1, std::min<int>(p, static_cast<int>(std::max<std::size_t>(todo, 1))));
}

void run_entries(const Plan& plan, const std::vector<std::size_t>& indices, const Runner& runner,
                 const BuildOptions& opt, int parallel,
                 const std::function<void(std::size_t, splats::SplatEntry&&)>& done) {
    std::atomic<std::size_t> next{0};
    std::atomic<bool> stop{false};
    std::mutex m;
    std::exception_ptr error;
    std::string failed;  // entries whose SPH run left its valid range
    std::size_t n_failed = 0;
    // Each run gets an even share of the threads spsim may use (one when several entries run
    // at once).
    const int run_threads = std::max(1, omp_get_max_threads() / parallel);
    auto worker = [&] {
        omp_set_num_threads(run_threads);
        while (!stop.load()) {
            const std::size_t i = next.fetch_add(1);
            if (i >= indices.size()) break;
            if (interrupted()) {
                stop = true;
                break;
            }
            try {
                splats::SplatEntry e = run_entry(plan, indices[i], runner, opt);
                std::lock_guard<std::mutex> lock(m);
                done(indices[i], std::move(e));
            } catch (const NumericalError& ex) {
                // One entry's run failed: the others go on; the build fails at the end.
                std::lock_guard<std::mutex> lock(m);
                const std::string label = "entry " + std::to_string(indices[i] + 1) + " (" +
                                          entry_label(plan.grid[indices[i]]) + ")";
                log_warning("library: " + label + " failed: " + ex.what());
                failed += (failed.empty() ? "" : "; ") + label + ": " + ex.what();
                ++n_failed;
            } catch (...) {
                std::lock_guard<std::mutex> lock(m);
                if (!error) error = std::current_exception();
                stop = true;
            }
        }
    };
    if (parallel == 1) {
        worker();
    } else {
        std::vector<std::thread> pool;
        for (int t = 0; t < parallel; ++t) pool.emplace_back(worker);
        for (auto& t : pool) t.join();
    }
    if (error) std::rethrow_exception(error);
    check_interrupted();
    if (n_failed > 0)
        throw NumericalError("splat library: " + std::to_string(n_failed) + " of " +
                                 std::to_string(indices.size()) +
                                 " entries (the others are in the file; a rerun retries these)",
                             "no numerical failure", failed);
}

}  // namespace detail

BuildResult build_library(const LibraryConfig& cfg, const std::filesystem::path& file,
                          const Runner& runner, const BuildOptions& opt) {
    if (opt.mpi && mpi_size() > 1) return detail::build_library_mpi(cfg, file, runner, opt);
    const auto t0 = std::chrono::steady_clock::now();
    detail::Plan plan = detail::make_plan(cfg, file, opt);
    BuildResult r;
    r.file = file;
    r.entries = plan.grid.size();
    r.reused = plan.reused;
    r.parallel = detail::resolve_parallel(opt.parallel > 0 ? opt.parallel : cfg.parallel,
                                          plan.todo.size());
    log_info("library: " + std::to_string(r.entries) + " entries, " + std::to_string(r.reused) +
             " already in " + file.filename().string() + " with the same inputs, " +
             std::to_string(plan.todo.size()) + " to run (" + std::to_string(r.parallel) +
             " at once)");
    // The file always reflects the grid: stale entries (other inputs) are dropped at once.
    if (plan.todo.empty() || plan.reused > 0 || std::filesystem::exists(file))
        plan.write(file, opt.version);
    Progress progress("library entries", plan.todo.size());
    detail::run_entries(plan, plan.todo, runner, opt, r.parallel,
                        [&](std::size_t k, splats::SplatEntry&& e) {
                            log_info("library: entry " + std::to_string(k + 1) + "/" +
                                     std::to_string(r.entries) + " (" +
                                     detail::entry_label(e.conditions) + ") done in " +
                                     config::format_number(std::round(e.outcome.wall_s * 10) / 10) +
                                     " s, spread factor " + detail::spread_text(e.outcome));
                            r.run_wall_s += e.outcome.wall_s;
                            detail::check_balance(k, e, r);
                            plan.slots[k] = std::move(e);
                            plan.write(file, opt.version);
                            ++r.ran;
                            if (!interrupted()) progress.advance(1);
                        });
    progress.finish();
    std::error_code ec;
    if (!opt.keep_runs && !opt.work_dir.empty() && std::filesystem::is_empty(opt.work_dir, ec))
        std::filesystem::remove(opt.work_dir, ec);
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
}

}  // namespace spsim::impact::library
