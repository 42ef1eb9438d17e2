//! spsim command line: parses, calls the library, catches. Exit codes: 0 success, 2 bad input
//! (one line on stderr naming file, key, rule and value), 1 internal failure.
#include <omp.h>

#include <cstdio>
#include <iostream>
#include <optional>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "spsim/core/errors.hpp"
#include "spsim/core/files.hpp"
#include "spsim/core/plot.hpp"
#include "spsim/core/log.hpp"
#include "spsim/core/materials.hpp"
#include "spsim/core/render.hpp"
#include "spsim/impact/library/library.hpp"
#include "spsim/pipelines/commands.hpp"
#include "spsim/pipelines/inspect.hpp"
#include "spsim/pipelines/registry.hpp"
#include "spsim/pipelines/run.hpp"
#include "spsim/pipelines/scene.hpp"

namespace {

using namespace spsim;

struct Args {
    std::string scene;
    std::string out;
    std::string input;
    std::string color_by;
    std::string title;
    std::string view = "iso";
    std::string case_name;
    std::string bench_name;
    std::string from_stage;
    std::string impacts;
    std::string stage;
    std::string only_stage;
    int width = 1200;
    int height = 900;
    int threads = 0;
    int repeats = 5;
    bool list = false;
    bool json = false;
    bool quick = false;  // validate: leave out the slow cases
};

void apply_threads(int threads) {
    if (threads > 0) omp_set_num_threads(threads);
}

int cmd_run(const Args& a) {
    const pipelines::Scene scene = pipelines::load_scene(a.scene);
    const auto rep = pipelines::run_scene(scene, {a.out, a.from_stage, a.only_stage});
    log_info("done in " + config::format_number(std::round(rep.wall_s * 10) / 10) + " s: " +
             rep.out_dir.string() + "/ (" + std::to_string(rep.files.size()) +
             " files; report.md to read, summary.json for scripts)");
    return 0;
}

int cmd_stage(const Args& a) {
    const pipelines::Scene scene = pipelines::load_scene(a.scene);
    const auto rep = pipelines::run_stage_alone(scene, a.stage, a.out, a.impacts);
    if (impact::library::mpi_rank() != 0) return 0;  // rank 0 reports
    log_info(a.stage + " done in " + config::format_number(std::round(rep.wall_s * 10) / 10) +
             " s: " + rep.out_dir.string() + "/ (" + std::to_string(rep.files.size()) + " files)");
    return 0;
}

int cmd_render(const Args& a) {
    render::Options o;
    o.width = a.width;
    o.height = a.height;
    o.color_by = a.color_by;
    o.title = a.title;
    o.view = a.view;
    std::filesystem::path out = a.out.empty() ? std::filesystem::path(a.input).replace_extension(".png")
                                              : std::filesystem::path(a.out);
    render::to_png(a.input, out, o);
    log_info("wrote " + out.string());
    return 0;
}

int cmd_validate(const Args& a) {
    const CaseRegistry& reg = pipelines::registry();
    if (a.list) {
        for (const auto& c : reg.validation())
            std::printf("%s\t%s\t%s\t%s\n", c.name.c_str(), c.stage.c_str(),
                        c.description.c_str(), c.slow ? "slow" : "quick");
        return 0;
    }
    std::vector<const ValidationCase*> cases;
    if (!a.case_name.empty()) {
        cases.push_back(&reg.validation(a.case_name));
    } else {
        int slow = 0;
        for (const auto& c : reg.validation()) {
            if (c.slow) ++slow;
            if (!c.slow || !a.quick) cases.push_back(&c);
        }
        if (!a.json && slow > 0)
            log_info(a.quick ? std::to_string(cases.size()) + " cases; " + std::to_string(slow) +
                                   " slow ones left out (--quick)"
                             : std::to_string(cases.size()) + " cases, " + std::to_string(slow) +
                                   " of them slow (minutes to an hour each on two cores; "
                                   "--quick leaves them out)");
    }
    nlohmann::json results = nlohmann::json::array();
    std::string details;
    bool all = true;
    const bool writes_report = a.case_name.empty() || !a.out.empty();
    const std::filesystem::path report_dir = a.out.empty() ? "validation" : a.out;
    for (const ValidationCase* c : cases) {
        if (!a.json) log_info("validating " + c->name + " ...");
        const ValidationResult r = pipelines::run_validation(*c);
        const nlohmann::json j = pipelines::to_json(*c, r);
        all = all && r.passed;
        if (a.json)
            std::printf("%s\n", j.dump().c_str());
        else
            std::printf("%-28s %s  error %-10s tolerance %-8s (%s)\n", c->name.c_str(),
                        r.passed ? "pass" : "FAIL", config::format_number(r.error).c_str(),
                        config::format_number(r.tolerance).c_str(), r.metric.c_str());
        results.push_back(j);
        details += "## " + c->name + "\n\n" + c->description + "\n\nReference: " + c->source +
                   "\n\n" + r.details + "\n";
        if (!r.plot.series.empty() && writes_report) {
            ensure_directory(report_dir);
            const std::string png = c->name + ".png";
            plot::chart(report_dir / png, r.plot.title.empty() ? c->description : r.plot.title,
                        r.plot.x_label, r.plot.y_label, r.plot.series, r.plot.options);
            details += "![" + c->name + ": spsim against the reference](" + png + ")\n\n";
        }
    }
    if (writes_report) pipelines::write_validation_report(report_dir, results, details);
    return all ? 0 : 1;
}

int cmd_bench(const Args& a) {
    const CaseRegistry& reg = pipelines::registry();
    if (a.list || a.bench_name.empty()) {
        for (const auto& b : reg.bench())
            std::printf("%s\t%s\n", b.name.c_str(), b.description.c_str());
        return 0;
    }
    std::vector<const BenchCase*> benches;
    if (a.bench_name == "all")
        for (const auto& b : reg.bench()) benches.push_back(&b);
    else
        benches.push_back(&reg.bench(a.bench_name));
    std::vector<int> threads;
    if (a.threads > 0)
        threads = {a.threads};
    else
        threads = {1, std::max(2, omp_get_num_procs())};
    if (!a.json) std::printf("# %s\n", pipelines::machine_description().c_str());
    std::vector<BenchResult> all;
    for (const BenchCase* b : benches)
        for (int t : threads)
            for (const BenchResult& r : b->run(t, a.repeats)) {
                all.push_back(r);
                if (a.json)
                    std::printf("%s\n", pipelines::to_json(r).dump().c_str());
                else
                    std::printf("%-20s %-16s threads %d  median %.4g s  %.4g us/%s  (%d runs)\n",
                                r.bench.c_str(), r.variant.c_str(), r.threads, r.wall_s,
                                r.us_per_item, r.item.c_str(), r.repeats);
                std::fflush(stdout);
            }
    if (!a.out.empty()) {
        std::map<std::string, std::string> descriptions;
        for (const BenchCase* b : benches) descriptions[b->name] = b->description;
        pipelines::write_bench_report(a.out, all, descriptions);
        log_info("wrote " + a.out);
    }
    return 0;
}

int cmd_materials() {
    const auto& db = MaterialDatabase::builtin();
    for (const auto& name : db.condensed_names()) {
        const Material& m = db.condensed(name);
        std::printf("%s: %s\n", name.c_str(), m.description.c_str());
        for (const auto& [sec, props] : m.sections)
            for (const auto& [k, q] : props)
                std::printf("  %s.%s = %s %s  (%s)\n", sec.c_str(), k.c_str(),
                            config::format_number(q.value).c_str(), q.unit.c_str(),
                            q.source.c_str());
    }
    for (const auto& name : db.names())
        if (!db.has_condensed(name)) {
            const GasMixture& g = db.gas(name);
            std::printf("%s: %s\n", name.c_str(), g.description.c_str());
            for (const auto& t : g.tables)
                std::printf("  table x_H2 = %s: %zu temperatures %s-%s K  (%s)\n",
                            config::format_number(t.h2_mole_fraction).c_str(),
                            t.temperature.size(), config::format_number(t.temperature.front()).c_str(),
                            config::format_number(t.temperature.back()).c_str(), t.source.c_str());
        }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"spsim: suspension plasma spray coating simulation — flight of droplets through "
                 "the plasma jet, SPH impact and solidification, coating build-up.\n"
                 "Scenes are TOML files (docs/scenes.md); results go to out/<scene name>/."};
    app.set_version_flag("--version", pipelines::version());
    bool quiet = false;
    app.add_flag("-q,--quiet", quiet, "no progress bars or info messages (errors still printed)");
    app.require_subcommand(1);
    Args a;
    int (*action)(const Args&) = nullptr;
    std::string not_built;

    auto scene_cmd = [&](const char* name, const char* help) {
        CLI::App* c = app.add_subcommand(name, help);
        c->add_option("scene", a.scene, "scene file (TOML)")->required();
        c->add_option("--out", a.out, "output folder (default out/<scene name>)");
        c->add_option("--threads", a.threads, "OpenMP threads (default: all cores)")
            ->check(CLI::Range(1, 1024));
        return c;
    };

    CLI::App* run = scene_cmd("run", "run every stage of a scene: flight -> splat library -> deposit; "
                                     "stages whose inputs are unchanged are not re-run");
    run->add_option("--from", a.from_stage, "re-run this stage and the ones after it")
        ->check(CLI::IsMember(pipelines::stage_names()));
    run->add_option("--only", a.only_stage, "run only this stage (earlier ones must be complete)")
        ->check(CLI::IsMember(pipelines::stage_names()));
    run->callback([&] { action = cmd_run; });
    scene_cmd("flight", "the flight stage alone: droplets through the plasma jet -> impacts.h5")
        ->callback([&] {
            a.stage = "flight";
            action = cmd_stage;
        });
    scene_cmd("impact", "an SPH case alone (drop impact, dam break, ...) -> <out>/impact/")
        ->callback([&] {
            a.stage = "impact";
            action = cmd_stage;
        });
    scene_cmd("library", "build the splat library splats.h5: one SPH impact run per entry of the "
                         "scene's [library] grid, resumable; under mpirun (MPI build) ranks share "
                         "the entries")
        ->callback([&] {
            a.stage = "library";
            action = cmd_stage;
        });
    CLI::App* dep = scene_cmd("deposit", "the deposit stage alone: splats on the substrate -> coating");
    dep->add_option("--impacts", a.impacts,
                    "impacts.h5 to lay (default: <out>/impacts.h5 with [flight], else generated)");
    dep->callback([&] {
        a.stage = "deposit";
        action = cmd_stage;
    });

    CLI::App* render = app.add_subcommand("render", "render a .vti, .vtu or .vtp file to PNG");
    render->add_option("file", a.input, "VTK XML file")->required();
    render->add_option("--out", a.out, "PNG to write (default: the input with .png)");
    render->add_option("--color-by", a.color_by, "point field to colour by (default: the first)");
    render->add_option("--title", a.title, "title text");
    render->add_option("--view", a.view, "iso, top or side")
        ->check(CLI::IsMember({"iso", "top", "side"}));
    render->add_option("--width", a.width, "width [pixel]")->check(CLI::Range(64, 8192));
    render->add_option("--height", a.height, "height [pixel]")->check(CLI::Range(64, 8192));
    render->callback([&] { action = cmd_render; });

    CLI::App* validate = app.add_subcommand(
        "validate", "run the validation cases against their references; writes validation/report.md");
    validate->add_flag("--list", a.list, "list the cases, one per line, name first");
    validate->add_option("--case", a.case_name, "run one case");
    validate->add_flag("--quick", a.quick,
                       "leave out the slow cases (4th column of --list; minutes to an hour each)");
    validate->add_flag("--json", a.json, "one JSON object per case on stdout");
    validate->add_option("--out", a.out, "folder of report.md (default validation/)");
    validate->add_option("--threads", a.threads, "OpenMP threads")->check(CLI::Range(1, 1024));
    validate->callback([&] { action = cmd_validate; });

    CLI::App* bench = app.add_subcommand("bench", "run a benchmark (1 and 2 threads by default)");
    bench->add_option("name", a.bench_name, "benchmark name (see --list), or all");
    bench->add_option("--out", a.out, "also write the results as a markdown report to this file");
    bench->add_flag("--list", a.list, "list the benchmarks");
    bench->add_option("--threads", a.threads, "only this thread count")->check(CLI::Range(1, 1024));
    bench->add_option("--repeats", a.repeats, "runs per figure (median reported)")
        ->check(CLI::Range(1, 1000));
    bench->add_flag("--json", a.json, "one JSON object per result on stdout");
    bench->callback([&] { action = cmd_bench; });

    CLI::App* inspect = app.add_subcommand(
        "inspect", "what an impacts.h5 or splats.h5 holds: distributions at the substrate, "
                   "molten-fraction classes, library entries");
    inspect->add_option("file", a.input, "impacts.h5 or splats.h5")->required();
    inspect->callback([&] {
        action = [](const Args& x) {
            std::printf("%s", pipelines::inspect_file(x.input).c_str());
            return 0;
        };
    });

    app.add_subcommand("materials", "list the materials database with every value's source")
        ->callback([&] { action = [](const Args&) { return cmd_materials(); }; });
    app.add_subcommand("scene-keys", "print every scene key with unit, default and bounds (markdown)")
        ->callback([&] {
            action = [](const Args&) {
                std::printf("%s", pipelines::scene_keys_markdown().c_str());
                return 0;
            };
        });

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "spsim: error: %s (see spsim --help)\n", e.what());
        return 2;
    }
    // MPI for the library command only (a no-op without the MPI build).
    std::optional<impact::library::MpiSession> mpi;
    if (a.stage == "library" && impact::library::mpi_built()) mpi.emplace(&argc, &argv);
    set_quiet(quiet || impact::library::mpi_rank() != 0);
    install_interrupt_handler();
    try {
        if (!not_built.empty()) throw NotBuiltError(not_built);
        apply_threads(a.threads);
        return action ? action(a) : 1;
    } catch (const spsim::Error& e) {
        std::fprintf(stderr, "spsim: error: %s\n", e.what());
        return e.exit_code();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "spsim: internal error: %s\n", e.what());
        return 1;
    }
}
