// The command line as a user meets it: exit codes, one-line errors, output folders.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "spsim/core/vtk_io.hpp"
#include "spsim/deposit/impacts.hpp"
#include "spsim/pipelines/scene.hpp"

namespace fs = std::filesystem;

namespace {

struct Result {
    int code = -1;
    std::string out;
    std::string err;
};

// Runs build/bin/spsim with arguments; captures stdout and stderr separately.
Result run_cli(const std::string& args) {
    // one folder per test process: ctest runs the tests of this file in parallel
    const fs::path tmp = fs::temp_directory_path() / "spsim_cli_test" /
                         ("io_" + std::to_string(getpid()));
    fs::create_directories(tmp);
    const std::string cmd = std::string(SPSIM_TEST_BINARY) + " " + args + " >" +
                            (tmp / "stdout").string() + " 2>" + (tmp / "stderr").string();
    const int status = std::system(cmd.c_str());
    Result r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    auto slurp = [](const fs::path& p) {
        std::ifstream f(p);
        std::stringstream s;
        s << f.rdbuf();
        return s.str();
    };
    r.out = slurp(tmp / "stdout");
    r.err = slurp(tmp / "stderr");
    return r;
}

fs::path scratch(const std::string& name) {
    const fs::path d = fs::temp_directory_path() / "spsim_cli_test" / name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

fs::path write_scene(const std::string& name, const std::string& text) {
    const fs::path p = scratch(name) / "scene.toml";
    std::ofstream(p) << text;
    return p;
}

const std::string kSmallScene =
    "[scene]\nname = \"small\"\nseed = 3\n"
    "[substrate]\nkind = \"grit_blasted\"\nlength_x = 40e-6\nlength_y = 40e-6\n"
    "cell_size = 1e-6\nra = 0.5e-6\ncorrelation_length = 4e-6\n"
    "[output]\npng_width = 200\npng_height = 150\n";

int lines(const std::string& s) {
    int n = 0;
    for (char c : s) n += c == '\n';
    return n;
}

}  // namespace

TEST(Cli, HelpListsEveryCommand) {
    const Result r = run_cli("--help");
    EXPECT_EQ(r.code, 0);
    for (const char* c : {"flight", "impact", "library", "deposit", "run", "render", "validate",
                          "bench"})
        EXPECT_NE(r.out.find(std::string("  ") + c), std::string::npos) << c;
    for (const char* c : {"flight", "impact", "library", "deposit", "run", "render", "validate",
                          "bench", "materials", "scene-keys"})
        EXPECT_EQ(run_cli(std::string(c) + " --help").code, 0) << c;
}

TEST(Cli, UnknownCommandOrOptionIsExit2) {
    Result r = run_cli("frobnicate");
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(lines(r.err), 1) << r.err;
    r = run_cli("run --bogus x.toml");
    EXPECT_EQ(r.code, 2);
}

TEST(Cli, MissingSceneFileIsExit2WithOneLine) {
    const Result r = run_cli("run /nonexistent/scene.toml");
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.err,
              "spsim: error: /nonexistent/scene.toml: cannot open file; found no such readable "
              "file\n");
}

TEST(Cli, UnknownKeyIsExit2ListingValidKeys) {
    const fs::path p = write_scene("unknown", "[substrate]\nkind = \"flat\"\nlenght_x = 1e-4\n");
    const Result r = run_cli("run " + p.string() + " --out " + (p.parent_path() / "out").string());
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(lines(r.err), 1);
    EXPECT_NE(r.err.find(p.string() + ":3: substrate.lenght_x: unknown key; valid keys here: "
                                      "cell_size, correlation_length,"),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(p.parent_path() / "out")) << "no output folder for a bad scene";
}

TEST(Cli, WrongTypeIsExit2) {
    const fs::path p = write_scene("type", "[substrate]\nlength_x = \"wide\"\n");
    const Result r = run_cli("run " + p.string());
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.err, "spsim: error: " + p.string() +
                         ":2: substrate.length_x = \"wide\": expected a number [m], found a "
                         "string\n");
}

TEST(Cli, OutOfRangeIsExit2) {
    const fs::path p = write_scene("range", "[scene]\nseed = 1\n[substrate]\ncell_size = -1.3\n");
    const Result r = run_cli("run " + p.string());
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.err, "spsim: error: " + p.string() + ":4: substrate.cell_size = -1.3: must be > 0\n");
}

TEST(Cli, ErrorLateInSceneLeavesNoOutputFolder) {
    // The [output] section comes after a valid [substrate]: nothing may be written.
    const fs::path p = write_scene("late", kSmallScene + "png_colour = 3\n");
    const fs::path out = p.parent_path() / "out";
    const Result r = run_cli("run " + p.string() + " --out " + out.string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("output.png_colour: unknown key"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, RunWritesCompleteFolder) {
    const fs::path p = write_scene("ok", kSmallScene);
    const fs::path out = p.parent_path() / "out";
    const Result r = run_cli("--quiet run " + p.string() + " --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, "") << "--quiet prints nothing on success";
    for (const char* f : {"scene.toml", "substrate.vti", "substrate.png", "report.md", "summary.json",
                          "results.vtm"})
        EXPECT_TRUE(fs::exists(out / f)) << f;
    // the ParaView bundle lists the run's datasets (read_vtm checks VTK loads every block)
    const auto blocks = spsim::vtk::read_vtm(out / "results.vtm");
    ASSERT_FALSE(blocks.empty());
    EXPECT_EQ(blocks[0].file, "substrate.vti");
    for (const auto& e : fs::directory_iterator(out))
        EXPECT_EQ(e.path().extension() == ".part", false) << e.path();
    std::ifstream js(out / "summary.json");
    const auto j = nlohmann::json::parse(js);
    EXPECT_TRUE(j["complete"].get<bool>());
    EXPECT_EQ(j["scene"], "small");
    EXPECT_NEAR(j["stages"]["substrate"]["ra_m"].get<double>(), 0.5e-6, 1e-12);
}

TEST(Cli, LibraryWithoutLibrarySectionIsExit2) {
    const fs::path p = write_scene("nb", kSmallScene);
    const Result r = run_cli("library " + p.string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("[library]"), std::string::npos) << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
}

// A two-entry library at a coarse SPH resolution (6 particles per diameter, under a second per
// entry) feeding the deposit: checks the stage chain, the cache and the resume, not the splats.
const std::string kLibraryScene =
    "[scene]\nname = \"lib\"\nseed = 3\n"
    "[substrate]\nkind = \"flat\"\nlength_x = 30e-6\nlength_y = 30e-6\ncell_size = 0.5e-6\n"
    "temperature = 573.0\n"
    "[library]\ndiameter = [1.5e-6, 2.5e-6]\nvelocity = [150.0]\n"
    "droplet_temperature = [3200.0]\nsubstrate_temperature = [573.0]\n"
    "[library.sph]\ndimension = 2\nresolution = 6\n"
    "[deposit]\nvoxels = false\n"
    "[deposit.generate]\ncount = 300\ndiameter_median = 2e-6\ndiameter_gsd = 1.2\n"
    "diameter_min = 1.5e-6\ndiameter_max = 2.5e-6\nvelocity_mean = 150.0\nvelocity_std = 0.0\n"
    "temperature_std = 0.0\n"
    "[output]\nrender = false\n";

TEST(Cli, LibraryStageFeedsTheDepositAndIsCached) {
    const fs::path p = write_scene("library", kLibraryScene);
    const fs::path out = p.parent_path() / "out";
    Result r = run_cli("run " + p.string() + " --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    ASSERT_TRUE(fs::exists(out / "splats.h5"));
    nlohmann::json s = nlohmann::json::parse(std::ifstream(out / "summary.json"));
    EXPECT_EQ(s["stages"]["library"]["entries"], 2);
    EXPECT_EQ(s["stages"]["library"]["ran"], 2);
    EXPECT_EQ(s["stages"]["deposit"]["library_splats"], 300);
    EXPECT_EQ(s["stages"]["deposit"]["splat_shapes"], "splats.h5");
    std::ifstream report(out / "report.md");
    EXPECT_NE(std::string(std::istreambuf_iterator<char>(report), {}).find("## Splat library"),
              std::string::npos);
    // unchanged: no stage work
    r = run_cli("run " + p.string() + " --out " + out.string());
    ASSERT_EQ(r.code, 0);
    EXPECT_NE(r.err.find("library: up to date"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("deposit: up to date"), std::string::npos) << r.err;
    // one more velocity: the library stage re-runs but only the two new entries run
    std::string text = kLibraryScene;
    text.replace(text.find("velocity = [150.0]"), 18, "velocity = [150.0, 200.0]");
    std::ofstream(p) << text;
    r = run_cli("run " + p.string() + " --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    s = nlohmann::json::parse(std::ifstream(out / "summary.json"));
    EXPECT_EQ(s["stages"]["library"]["entries"], 4);
    EXPECT_EQ(s["stages"]["library"]["reused"], 2);
    EXPECT_EQ(s["stages"]["library"]["ran"], 2);
    // spsim library alone into another folder, and a deposit that names that file
    const fs::path alone = p.parent_path() / "alone";
    r = run_cli("library " + p.string() + " --out " + alone.string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(fs::exists(alone / "splats.h5"));
    // a deposit that names a library file: the deposit re-runs, the library stage does not
    const std::string named = text;
    text.replace(text.find("[deposit]\n"), 10,
                 "[deposit]\nlibrary = \"" + (alone / "splats.h5").string() + "\"\n");
    std::ofstream(p) << text;
    r = run_cli("run " + p.string() + " --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("library: up to date"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("deposit: up to date"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find((alone / "splats.h5").string()), std::string::npos) << r.err;
    // analytic discs when the scene says library = "none"
    text = named;
    text.replace(text.find("[deposit]\n"), 10, "[deposit]\nlibrary = \"none\"\n");
    std::ofstream(p) << text;
    r = run_cli("run " + p.string() + " --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    s = nlohmann::json::parse(std::ifstream(out / "summary.json"));
    EXPECT_EQ(s["stages"]["deposit"]["splat_shapes"], "analytic discs");
    EXPECT_NE(r.err.find("library: up to date"), std::string::npos) << r.err;
}

TEST(Cli, ValidateListAndJson) {
    Result r = run_cli("validate --list");
    ASSERT_EQ(r.code, 0);
    ASSERT_FALSE(r.out.empty());
    const std::string first = r.out.substr(0, r.out.find('\t'));
    // the 4th column says which cases `--quick` leaves out: the long static-drop grids are slow,
    // the kernel checks quick
    std::istringstream lines(r.out);
    std::map<std::string, std::string> speed;
    for (std::string line; std::getline(lines, line);) {
        const auto last = line.rfind('\t');
        ASSERT_NE(last, std::string::npos) << line;
        speed[line.substr(0, line.find('\t'))] = line.substr(last + 1);
    }
    EXPECT_EQ(speed["sph-static-drop-3d"], "slow");
    EXPECT_EQ(speed["sph-static-drop-2d"], "slow");
    EXPECT_EQ(speed["sph-kernels"], "quick");
    for (const auto& [name, s] : speed) EXPECT_TRUE(s == "slow" || s == "quick") << name << " " << s;
    r = run_cli("validate --case " + first + " --json");
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    const auto j = nlohmann::json::parse(r.out.substr(0, r.out.find('\n')));
    for (const char* k : {"case", "metric", "value", "reference", "error", "tolerance", "passed",
                          "wall_s", "source"})
        EXPECT_TRUE(j.contains(k)) << k;
    EXPECT_EQ(j["case"], first);
    // the report: the summary chart of every case, and the case's own curve against its reference
    const fs::path dir = fs::temp_directory_path() / ("spsim_validate_" + std::to_string(getpid()));
    r = run_cli("validate --case " + first + " --out " + dir.string());
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(fs::exists(dir / "summary.png"));
    EXPECT_TRUE(fs::exists(dir / (first + ".png")))
        << "the first case draws spsim against the analytic curve";
    std::ifstream report_in(dir / "report.md");
    const std::string md(std::istreambuf_iterator<char>(report_in), {});
    EXPECT_NE(md.find("](" + first + ".png)"), std::string::npos);
    EXPECT_NE(md.find("](summary.png)"), std::string::npos);
    fs::remove_all(dir);
    r = run_cli("validate --case no-such-case");
    EXPECT_EQ(r.code, 2);
}

TEST(Cli, BenchListAndJson) {
    Result r = run_cli("bench --list");
    ASSERT_EQ(r.code, 0);
    EXPECT_NE(r.out.find("deposit-substrate"), std::string::npos);
    r = run_cli("bench deposit-substrate --threads 1 --repeats 1 --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out.substr(0, r.out.find('\n')));
    for (const char* k : {"bench", "threads", "wall_s", "items", "item", "us_per_item"})
        EXPECT_TRUE(j.contains(k)) << k;
    EXPECT_EQ(j["threads"], 1);
}

TEST(Cli, RenderCommand) {
    const fs::path p = write_scene("render", kSmallScene);
    const fs::path out = p.parent_path() / "out";
    ASSERT_EQ(run_cli("-q run " + p.string() + " --out " + out.string()).code, 0);
    const Result r = run_cli("-q render " + (out / "substrate.vti").string() + " --out " +
                           (out / "top.png").string() + " --view top --width 300 --height 200");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(fs::exists(out / "top.png"));
    EXPECT_EQ(run_cli("render " + (out / "missing.vti").string()).code, 2);
}

TEST(Docs, ScenesMdListsEveryKey) {
    // docs/scenes.md carries the generated key tables; regenerate with scripts/gen-scene-docs.sh.
    std::ifstream f(std::string(SPSIM_TEST_SOURCE_DIR) + "/docs/scenes.md");
    std::stringstream s;
    s << f.rdbuf();
    const std::string doc = s.str();
    const std::string keys = spsim::pipelines::scene_keys_markdown();
    EXPECT_NE(doc.find(keys), std::string::npos)
        << "docs/scenes.md is out of date: run scripts/gen-scene-docs.sh";
}

TEST(Cli, SecondRunSkipsFinishedStagesAndFromForcesThem) {
    const fs::path p = write_scene("cache", kSmallScene);
    const fs::path out = p.parent_path() / "out";
    ASSERT_EQ(run_cli("run " + p.string() + " --out " + out.string()).code, 0);
    const auto t1 = fs::last_write_time(out / "substrate.vti");
    Result r = run_cli("run " + p.string() + " --out " + out.string());
    ASSERT_EQ(r.code, 0);
    EXPECT_NE(r.err.find("substrate: up to date"), std::string::npos) << r.err;
    EXPECT_EQ(fs::last_write_time(out / "substrate.vti"), t1);
    r = run_cli("run " + p.string() + " --out " + out.string() + " --from substrate");
    ASSERT_EQ(r.code, 0);
    EXPECT_EQ(r.err.find("up to date"), std::string::npos) << r.err;
    // a changed input re-runs the stage
    std::ofstream(p, std::ios::app) << "";
    {
        std::string text = kSmallScene;
        text.replace(text.find("ra = 0.5e-6"), 11, "ra = 0.7e-6");
        std::ofstream(p) << text;
    }
    r = run_cli("run " + p.string() + " --out " + out.string());
    ASSERT_EQ(r.code, 0);
    EXPECT_EQ(r.err.find("up to date"), std::string::npos) << r.err;
    std::ifstream js(out / "summary.json");
    EXPECT_NEAR(nlohmann::json::parse(js)["stages"]["substrate"]["ra_m"].get<double>(), 0.7e-6,
                1e-12);
}

TEST(Cli, InterruptLeavesNoCompleteLookingFiles) {
    // A deposit long enough to be interrupted: SIGINT after 2 s must give exit code 130, keep
    // completed files, leave no .part files and no summary.json.
    const std::string scene =
        kSmallScene + "[deposit]\nvoxels = false\n[deposit.generate]\ncount = 20000000\nduration = 1.0\n";
    const fs::path p = write_scene("sigint", scene);
    const fs::path out = p.parent_path() / "out";
    const std::string cmd = std::string(SPSIM_TEST_BINARY) + " -q run " + p.string() + " --out " +
                            out.string() + " & pid=$!; sleep 3; kill -INT $pid; wait $pid";
    const int status = std::system(("bash -c '" + cmd + "'").c_str());
    EXPECT_EQ(WEXITSTATUS(status), 130);
    EXPECT_FALSE(fs::exists(out / "summary.json"));
    EXPECT_TRUE(fs::exists(out / "substrate.vti")) << "the finished stage's files stay";
    for (const auto& e : fs::recursive_directory_iterator(out))
        EXPECT_NE(e.path().extension(), ".part") << e.path();
}

TEST(Scenes, EveryExampleSceneLoads) {
    int n = 0;
    for (const auto& e : fs::directory_iterator(std::string(SPSIM_TEST_SOURCE_DIR) + "/scenes")) {
        if (e.path().extension() != ".toml") continue;
        EXPECT_NO_THROW((void)spsim::pipelines::load_scene(e.path())) << e.path();
        ++n;
    }
    EXPECT_GE(n, 6);
}

// spsim inspect: the distributions of an impacts.h5, weighted by droplets and by volume, and the
// molten-fraction classes; a file of another kind is refused with exit code 2.
TEST(Cli, InspectImpactsWeighsRowsByDropletsAndVolume) {
    const fs::path d = scratch("inspect");
    spsim::deposit::Impacts im;
    // 1 row of a 10 µm droplet (weight 1, half molten) and 9 rows of 1 µm droplets (weight 1 each,
    // fully molten): median diameter 1 µm, volume share of the big one 1000 / 1009.
    im.push_back(0.0, 0, 0, 10e-6, 200, 0, 3000, 0.5, 0, 1.0);
    for (int k = 1; k < 10; ++k) im.push_back(1e-6 * k, 1e-3, 0, 1e-6, 100, 0, 3200, 1.0, 0, 1.0);
    spsim::deposit::write_impacts(d / "impacts.h5", im, 1);
    const Result r = run_cli("inspect " + (d / "impacts.h5").string());
    ASSERT_EQ(r.code, 0) << r.err;
    std::cout << r.out;
    EXPECT_NE(r.out.find("10 rows"), std::string::npos);
    std::istringstream in(r.out);
    std::string l;
    bool seen_diameter = false, seen_partly = false;
    while (std::getline(in, l)) {
        std::istringstream f(l);
        std::string name;
        f >> name;
        if (name == "diameter") {
            std::string unit;
            double mn, p10, p50, p90, mx, mean_d, mean_v;
            f >> unit >> mn >> p10 >> p50 >> p90 >> mx >> mean_d >> mean_v;
            EXPECT_DOUBLE_EQ(mn, 1);
            EXPECT_DOUBLE_EQ(p50, 1);
            EXPECT_DOUBLE_EQ(mx, 10);
            EXPECT_NEAR(mean_d, 1.9, 1e-3);                             // (10 + 9) / 10
            EXPECT_NEAR(mean_v, (10 * 1000.0 + 9) / 1009.0, 1e-3);      // by d³
            seen_diameter = true;
        }
        if (l.rfind("partly molten, f >= 0.5", 0) == 0) {
            // rows, share of droplets, share of volume
            EXPECT_NE(l.find(" 1 "), std::string::npos) << l;
            EXPECT_NE(l.find("10.00%"), std::string::npos) << l;
            EXPECT_NE(l.find("99.11%"), std::string::npos) << l;  // 1000 / 1009
            seen_partly = true;
        }
    }
    EXPECT_TRUE(seen_diameter);
    EXPECT_TRUE(seen_partly);
    std::ofstream(d / "scene.toml") << "x = 1\n";
    const Result bad = run_cli("inspect " + (d / "scene.toml").string());
    EXPECT_EQ(bad.code, 2);
    const Result missing = run_cli("inspect " + (d / "nothing.h5").string());
    EXPECT_EQ(missing.code, 2);
    EXPECT_NE(missing.err.find("no such file"), std::string::npos) << missing.err;
}

// A run with a flight stage: its report section and summary give the molten-fraction classes by
// droplets and by sprayed volume (each a partition: shares sum to 1) and the volume means.
TEST(Cli, FlightSectionGivesMoltenClassesByDropletsAndVolume) {
    const fs::path p = write_scene(
        "flight_classes",
        "[scene]\nname = \"fc\"\nseed = 5\n"
        "[substrate]\nkind = \"flat\"\nlength_x = 20e-6\nlength_y = 20e-6\ncell_size = 0.5e-6\n"
        "[flight]\ndroplets = 40\nsubstrate_distance = 0.05\ntrajectories = 0\n"
        "[flight.torch]\npower = 40e3\nefficiency = 0.55\nargon_flow = 45.0\n"
        "hydrogen_flow = 15.0\nnozzle_diameter = 8e-3\n"
        "[flight.injection]\naxial_position = 5e-3\nradial_position = 8e-3\nangle = 15.0\n"
        "flow_rate = 5.0e-7\nsolid_mass_fraction = 0.1\nliquid = \"ethanol\"\nsolid = \"ysz\"\n"
        "[deposit]\nvoxels = false\n[output]\nrender = false\n");
    const fs::path out = p.parent_path() / "out";
    const Result r = run_cli("-q run " + p.string() + " --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json s = nlohmann::json::parse(std::ifstream(out / "summary.json"));
    const nlohmann::json& f = s["stages"]["flight"];
    ASSERT_TRUE(f.contains("molten_classes")) << f.dump();
    double sd = 0, sv = 0;
    for (const char* k : {"solid", "partly_below_half", "partly_above_half", "fully_molten"}) {
        sd += f["molten_classes"][k]["droplets"].get<double>();
        sv += f["molten_classes"][k]["volume"].get<double>();
    }
    EXPECT_NEAR(sd, 1.0, 1e-9);
    EXPECT_NEAR(sv, 1.0, 1e-9);
    // the volume mean diameter is at least the droplet mean (d³ weights favour large droplets)
    EXPECT_GE(f["volume_means"]["diameter"].get<double>() * 1e-6,
              f["mean_diameter_m"].get<double>() * (1 - 1e-9));
    std::ifstream report(out / "report.md");
    EXPECT_NE(std::string(std::istreambuf_iterator<char>(report), {}).find("share of sprayed volume"),
              std::string::npos);
}

// Warnings logged by a stage go into its summary and at the top of report.md, and stay there when
// the stage is up to date on the next run.
TEST(Cli, StageWarningsReachTheReportAndSurviveTheCache) {
    std::string text = kLibraryScene;
    text.replace(text.find("velocity_mean = 150.0"), 21, "velocity_mean = 300.0");
    text.replace(text.find("[deposit]\n"), 10, "[deposit]\noutside_library = \"analytic\"\n");
    const fs::path p = write_scene("warnings", text);
    const fs::path out = p.parent_path() / "out";
    for (int pass = 0; pass < 2; ++pass) {
        const Result r = run_cli("run " + p.string() + " --out " + out.string());
        ASSERT_EQ(r.code, 0) << r.err;
        if (pass == 1) {
            EXPECT_NE(r.err.find("deposit: up to date"), std::string::npos) << r.err;
        }
        const nlohmann::json s = nlohmann::json::parse(std::ifstream(out / "summary.json"));
        ASSERT_TRUE(s["stages"]["deposit"].contains("warnings")) << "pass " << pass;
        const std::string w = s["stages"]["deposit"]["warnings"][0].get<std::string>();
        EXPECT_NE(w.find("300 of 300 impacts lie outside the splat library"), std::string::npos)
            << w;
        std::ifstream report(out / "report.md");
        const std::string md(std::istreambuf_iterator<char>(report), {});
        const auto at = md.find("## Warnings");
        ASSERT_NE(at, std::string::npos) << "pass " << pass;
        EXPECT_LT(at, md.find("## Substrate"));  // first, before the stages' sections
        EXPECT_NE(md.find("- deposit: 300 of 300 impacts"), std::string::npos);
    }
}
