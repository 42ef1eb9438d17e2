// The splat library builder's mechanics: every entry built, resume, skip by input hash, an
// interrupted build loses only the running entries, parallel entries, and lookup on the built
// file. The runner injected here is a cheap analytic stand-in for the SPH run (a disc whose
// spread factor is a made-up smooth function of the conditions): these tests check the
// mechanics of the library, not the physics of a splat.
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <cmath>

#include "spsim/core/config.hpp"
#include "spsim/core/errors.hpp"
#include "spsim/core/files.hpp"
#include "spsim/core/splats.hpp"
#include "spsim/impact/library/library.hpp"

using namespace spsim;
using namespace spsim::impact::library;

namespace {
fs::path test_dir(const std::string& name) {
    const fs::path d =
        fs::temp_directory_path() / ("spsim_test_library_" + std::to_string(getpid())) / name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

splats::SplatOutcome analytic(const splats::SplatConditions& c) {
    splats::SplatOutcome o;
    const double xi = 1.5 + 0.4 * std::log(c.diameter / 1e-6) + 0.6 * std::log(c.velocity_normal / 50);
    o.final_spread_factor = o.max_spread_factor = xi;
    const int n = 20;
    o.map.nx = o.map.ny = n;
    o.map.cell = 1.1 * xi / n;
    o.map.thickness.assign(n * n, 0.0);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const double u = (i + 0.5 - 0.5 * n) * o.map.cell, v = (j + 0.5 - 0.5 * n) * o.map.cell;
            if (u * u + v * v <= 0.25 * xi * xi) o.map.thickness[j * n + i] = 2.0 / (3 * xi * xi);
        }
    o.spread_time = {0.0, 1e-8};
    o.spread_factor = {1.0, xi};
    o.solidification_time = 1e-7;
    return o;
}

struct CountingRunner {
    std::shared_ptr<std::atomic<int>> calls = std::make_shared<std::atomic<int>>(0);
    int fail_after = -1;  // throw on the call after this many (an interrupted build)
    Runner runner() const {
        auto c = calls;
        const int f = fail_after;
        return [c, f](const splats::SplatConditions& cond, const fs::path& dir) {
            EXPECT_TRUE(fs::is_directory(dir));
            const int k = c->fetch_add(1);
            if (f >= 0 && k >= f) throw InterruptedError();
            return analytic(cond);
        };
    }
};

LibraryConfig small_grid() {
    LibraryConfig c;
    c.diameters = {1e-6, 2e-6};
    c.velocities = {100, 200};
    c.droplet_temperatures = {3200};
    c.substrate_temperatures = {400};
    c.step_heights = {0};
    return c;
}

BuildOptions options(const fs::path& dir, int parallel = 1) {
    BuildOptions o;
    o.hash_context = "test-context";
    o.version = "test";
    o.parallel = parallel;
    o.work_dir = dir / "runs";
    return o;
}
}  // namespace

TEST(Library, BuildsOneEntryPerGridPoint) {
    const fs::path dir = test_dir("build");
    CountingRunner cr;
    const BuildResult r = build_library(small_grid(), dir / "splats.h5", cr.runner(), options(dir));
    EXPECT_EQ(r.entries, 4U);
    EXPECT_EQ(r.ran, 4U);
    EXPECT_EQ(r.reused, 0U);
    EXPECT_EQ(cr.calls->load(), 4);
    const splats::SplatLibrary lib = splats::read_library(dir / "splats.h5");
    ASSERT_EQ(lib.entries.size(), 4U);
    EXPECT_EQ(lib.diameters, small_grid().diameters);
    EXPECT_EQ(lib.entries[3].conditions.diameter, 2e-6);
    EXPECT_EQ(lib.entries[3].conditions.velocity_normal, 200);
    EXPECT_NEAR(lib.entries[3].outcome.final_spread_factor,
                analytic(lib.entries[3].conditions).final_spread_factor, 1e-15);
    EXPECT_FALSE(fs::exists(dir / "runs" / "000000")) << "run folders are removed";
    const splats::SplatLookup look(lib, "splats.h5");
    EXPECT_TRUE(look.rectangular());
}

TEST(Library, ResumeSkipsEntriesWithTheSameInputHash) {
    const fs::path dir = test_dir("resume");
    const fs::path file = dir / "splats.h5";
    CountingRunner cr;
    (void)build_library(small_grid(), file, cr.runner(), options(dir));
    ASSERT_EQ(cr.calls->load(), 4);
    // same inputs: nothing runs
    BuildResult r = build_library(small_grid(), file, cr.runner(), options(dir));
    EXPECT_EQ(r.reused, 4U);
    EXPECT_EQ(r.ran, 0U);
    EXPECT_EQ(cr.calls->load(), 4);
    // one more diameter: only its two entries run
    LibraryConfig bigger = small_grid();
    bigger.diameters.push_back(4e-6);
    r = build_library(bigger, file, cr.runner(), options(dir));
    EXPECT_EQ(r.reused, 4U);
    EXPECT_EQ(r.ran, 2U);
    EXPECT_EQ(cr.calls->load(), 6);
    EXPECT_EQ(splats::read_library(file).entries.size(), 6U);
    // other SPH options (another hash context): everything runs again, stale entries dropped
    BuildOptions other = options(dir);
    other.hash_context = "resolution 40";
    r = build_library(small_grid(), file, cr.runner(), other);
    EXPECT_EQ(r.ran, 4U);
    EXPECT_EQ(cr.calls->load(), 10);
    EXPECT_EQ(splats::read_library(file).entries.size(), 4U);
    EXPECT_NE(entry_hash(small_grid().grid()[0], "a"), entry_hash(small_grid().grid()[0], "b"));
    EXPECT_NE(entry_hash(small_grid().grid()[0], "a"), entry_hash(small_grid().grid()[1], "a"));
}

TEST(Library, AnInterruptedBuildKeepsTheFinishedEntries) {
    const fs::path dir = test_dir("interrupt");
    const fs::path file = dir / "splats.h5";
    CountingRunner failing;
    failing.fail_after = 3;  // the 4th run is interrupted
    EXPECT_THROW((void)build_library(small_grid(), file, failing.runner(), options(dir)),
                 InterruptedError);
    ASSERT_TRUE(fs::exists(file));
    EXPECT_FALSE(fs::exists(partial_path(file)));
    EXPECT_EQ(splats::read_library(file).entries.size(), 3U);
    CountingRunner cr;
    const BuildResult r = build_library(small_grid(), file, cr.runner(), options(dir));
    EXPECT_EQ(r.reused, 3U);
    EXPECT_EQ(r.ran, 1U);
    EXPECT_EQ(cr.calls->load(), 1);
    EXPECT_EQ(splats::read_library(file).entries.size(), 4U);
}

TEST(Library, AFailedEntryDoesNotStopTheOthers) {
    const fs::path dir = test_dir("failed");
    const fs::path file = dir / "splats.h5";
    // the run of the entry with d = 1 µm, v = 200 m/s leaves its valid range
    const Runner failing = [](const splats::SplatConditions& c, const fs::path&) {
        if (c.diameter == 1e-6 && c.velocity_normal == 200)
            throw NumericalError("SPH run", "|v| <= 1000 m/s", "1500 m/s");
        return analytic(c);
    };
    try {
        (void)build_library(small_grid(), file, failing, options(dir, 2));
        FAIL() << "no error";
    } catch (const NumericalError& e) {
        EXPECT_NE(std::string(e.what()).find("1 of 4"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("v 200"), std::string::npos) << e.what();
    }
    EXPECT_EQ(splats::read_library(file).entries.size(), 3U);
    CountingRunner cr;
    const BuildResult r = build_library(small_grid(), file, cr.runner(), options(dir));
    EXPECT_EQ(r.ran, 1U);
    EXPECT_EQ(splats::read_library(file).entries.size(), 4U);
}

TEST(Library, ParallelEntriesGiveTheSameFile) {
    const fs::path d1 = test_dir("serial"), d2 = test_dir("parallel");
    LibraryConfig c = small_grid();
    c.velocities = {100, 150, 200};
    CountingRunner a, b;
    (void)build_library(c, d1 / "splats.h5", a.runner(), options(d1, 1));
    const BuildResult r = build_library(c, d2 / "splats.h5", b.runner(), options(d2, 2));
    EXPECT_EQ(r.parallel, 2);
    const auto l1 = splats::read_library(d1 / "splats.h5"), l2 = splats::read_library(d2 / "splats.h5");
    ASSERT_EQ(l1.entries.size(), 6U);
    ASSERT_EQ(l2.entries.size(), 6U);
    for (std::size_t k = 0; k < 6; ++k) {
        EXPECT_EQ(l1.entries[k].input_hash, l2.entries[k].input_hash);
        EXPECT_EQ(l1.entries[k].outcome.map.thickness, l2.entries[k].outcome.map.thickness);
    }
}

TEST(Library, LookupOnTheBuiltLibrary) {
    const fs::path dir = test_dir("lookup");
    LibraryConfig c = small_grid();
    c.diameters = {1e-6, 2e-6, 4e-6};
    c.velocities = {100, 150, 200};
    CountingRunner cr;
    (void)build_library(c, dir / "splats.h5", cr.runner(), options(dir));
    const splats::SplatLookup look(splats::read_library(dir / "splats.h5"),
                                   (dir / "splats.h5").string());
    ASSERT_TRUE(look.rectangular());
    // the made-up spread factor is linear in ln d and ln v: multilinear interpolation in
    // (ln Re, ln We) gives it back exactly
    splats::SplatConditions q = c.grid()[0];
    q.diameter = 3e-6;
    q.velocity_normal = 120;
    EXPECT_NEAR(look.interpolate(q).final_spread_factor, analytic(q).final_spread_factor, 1e-12);
    q.velocity_normal = 250;
    try {
        (void)look.blend(q);
        FAIL();
    } catch (const ConfigError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("splats.h5"), std::string::npos) << m;
        EXPECT_TRUE(m.find("Re") != std::string::npos || m.find("We") != std::string::npos) << m;
    }
}

TEST(Library, SceneSectionIsReadAndChecked) {
    const auto read = [](const std::string& text) {
        const config::Document doc = config::Document::parse(text, "lib.toml");
        const config::Table root = doc.root();
        LibraryConfig c = LibraryConfig::read(root.table("library", ""));
        root.finish();
        return c;
    };
    const LibraryConfig c = read(
        "[library]\ndiameter = [1e-6, 2e-6, 4e-6]\nvelocity = [100, 200]\n"
        "droplet_temperature = [3000, 3200, 3400]\nsubstrate_temperature = [300]\n"
        "[library.sph]\ndimension = 2\nresolution = 16\n");
    EXPECT_EQ(c.grid().size(), 18U);
    EXPECT_EQ(c.sph.resolution, 16);
    EXPECT_FALSE(c.sph.write_particles);
    EXPECT_NE(c.sph_text.find("resolution=16"), std::string::npos) << c.sph_text;
    EXPECT_EQ(c.sph_text, options_text(c.sph));
    // the substrate's wall is part of an entry's inputs (a changed wall reruns the entries)
    EXPECT_NE(c.sph_text.find("substrate_pressure=extrapolated"), std::string::npos);
    const LibraryConfig relaxed = read("[library.sph]\nsubstrate_pressure = \"relaxed\"\n");
    EXPECT_EQ(relaxed.sph.substrate_pressure, "relaxed");
    EXPECT_NE(relaxed.sph_text, read("").sph_text);
    EXPECT_THROW((void)read("[library.sph]\nsubstrate_pressure = \"soft\"\n"), ConfigError);
    // the mushy-zone viscosity: the thesis' linear law (eq. 2.77) by default, "none" selectable,
    // and the law is part of an entry's inputs
    EXPECT_EQ(read("").sph.mushy_viscosity, "linear");
    const LibraryConfig no_mushy = read("[library.sph]\nmushy_viscosity = \"none\"\n");
    EXPECT_EQ(no_mushy.sph.mushy_viscosity, "none");
    EXPECT_NE(no_mushy.sph_text, read("").sph_text);
    EXPECT_THROW((void)read("[library.sph]\nmushy_viscosity = \"cubic\"\n"), ConfigError);
    // a term setting's value is an input too (not only how many settings there are), and a
    // library without any keeps the text it had before settings were hashed
    EXPECT_NE(c.sph_text.find("term_settings=0;"), std::string::npos) << c.sph_text;
    impact::splat::SplatRunOptions a = c.sph, b = c.sph;
    a.term_settings.push_back(impact::TermSettings{"gravity", {{"g", 9.81}}});
    b.term_settings.push_back(impact::TermSettings{"gravity", {{"g", 0.0}}});
    EXPECT_NE(options_text(a), options_text(b));
    EXPECT_THROW((void)read("[library]\ndiameter = []\n"), ConfigError);
    EXPECT_THROW((void)read("[library]\ndiameter = [1e-6, 1e-6]\n"), ConfigError);
    EXPECT_THROW((void)read("[library]\nvelocity = [-5]\n"), ConfigError);
    EXPECT_THROW((void)read("[library]\nmaterial = \"unobtainium\"\n"), ConfigError);
    EXPECT_THROW((void)read("[library.sph]\nkernel = \"gauss\"\n"), ConfigError);
    EXPECT_THROW((void)read("[library]\nnot_a_key = 1\n"), ConfigError);
}
