// Deposit with splat shapes from a splat library (splats.h5): a library of disc-shaped maps lays
// the same coating as the analytic disc path (to within the grid discretisation), the laid
// volume equals the droplet volume, the parallel strips give the coating laid one by one, and an
// impact outside the library's grid is an error or an analytic disc as the scene chooses. The
// libraries here are made by the test (discs and rings), not by SPH runs.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <iostream>

#include "spsim/core/errors.hpp"
#include "spsim/core/rng.hpp"
#include "spsim/core/splats.hpp"
#include "spsim/deposit/coating.hpp"
#include "spsim/deposit/stage.hpp"

using namespace spsim;
using namespace spsim::deposit;

namespace {
constexpr double kPi = 3.14159265358979323846;

// A disc of spread factor xi (diameter xi·d), or a ring (thicker rim, thin centre) on a square
// map of n x n cells covering 1.1 xi, with the thickness that holds the droplet volume.
splats::ThicknessMap make_map(double xi, int n, bool ring) {
    splats::ThicknessMap m;
    m.nx = m.ny = n;
    m.cell = 1.1 * xi / n;
    m.thickness.assign(static_cast<std::size_t>(n) * n, 0.0);
    double sum = 0;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const double u = (i + 0.5 - 0.5 * n) * m.cell, v = (j + 0.5 - 0.5 * n) * m.cell;
            const double r = std::hypot(u, v) / (0.5 * xi);
            if (r > 1) continue;
            const double t = ring ? 0.3 + r * r + 0.2 * (u > 0 ? 1 : 0) : 1.0;
            m.thickness[static_cast<std::size_t>(j) * n + i] = t;
            sum += t * m.cell * m.cell;
        }
    for (double& t : m.thickness) t *= (kPi / 6) / sum;  // volume of a unit-diameter droplet
    return m;
}

splats::SplatEntry entry(double d, double v, double td, double ts, double xi, int n, bool ring) {
    splats::SplatEntry e;
    e.conditions.diameter = d;
    e.conditions.velocity_normal = v;
    e.conditions.droplet_temperature = td;
    e.conditions.substrate_temperature = ts;
    e.outcome.final_spread_factor = e.outcome.max_spread_factor = xi;
    e.outcome.map = make_map(xi, n, ring);
    e.input_hash = std::to_string(d) + std::to_string(v);
    return e;
}

SubstrateConfig flat_substrate(double l, double cell) {
    SubstrateConfig s;
    s.kind = "flat";
    s.length_x = s.length_y = l;
    s.cell_size = cell;
    s.temperature = 573;
    return s;
}

//! Square columns 4 um wide with 2 um gaps, 2 um deep, on an l x l patch: gaps a splat bridges.
SubstrateConfig bridged_columns(double l, double cell) {
    SubstrateConfig s = flat_substrate(l, cell);
    s.kind = "columns";
    s.feature_width = 4e-6;
    s.feature_spacing = 2e-6;
    s.feature_depth = 2e-6;
    return s;
}

Impacts monodisperse(int count, double d, double v, double t, double l) {
    ImpactGeneratorConfig g;
    g.count = count;
    g.diameter_median = d;
    g.diameter_gsd = 1.0;
    g.velocity_mean = v;
    g.velocity_std = 0;
    g.temperature_mean = t;
    g.temperature_std = 0;
    return generate_impacts(g, l, l, 3);
}
}  // namespace

TEST(DepositLibrary, DiscMapsGiveTheAnalyticDiscCoating) {
    const double d = 2e-6, v = 250, td = 3200, l = 60e-6, cell = 0.25e-6;
    const SubstrateConfig sub = flat_substrate(l, cell);
    const HeightField field = make_substrate(sub, 1);
    const Impacts im = monodisperse(600, d, v, td, l);
    DepositConfig cfg;
    cfg.positions = "random";
    cfg.voxels = true;
    cfg.voxel_height = 0.02e-6;
    const SplatShape s =
        analytic_splat(cfg.splat, SplatMaterial::from_database("ysz"), d, v, 1.0, sub.temperature);
    // one entry at exactly these conditions, its map the analytic disc on a fine map grid
    splats::SplatLibrary lib;
    lib.diameters = {d};
    lib.velocities = {v};
    lib.droplet_temperatures = {td};
    lib.substrate_temperatures = {sub.temperature};
    lib.step_heights = {0};
    lib.entries.push_back(entry(d, v, td, sub.temperature, s.spread_factor, 400, false));
    const splats::SplatLookup look(lib, "disc.h5");

    std::unique_ptr<Coating> ca, cb;
    const DepositResult a = lay_impacts(cfg, sub, field, im, 7, &ca);
    const DepositResult b = lay_impacts(cfg, sub, field, im, 7, &cb, &look);
    EXPECT_EQ(b.library_splats, static_cast<std::int64_t>(im.size()));
    EXPECT_EQ(a.laid, b.laid);
    double diff = 0;
    for (std::size_t k = 0; k < field.h.size(); ++k)
        diff += std::abs(ca->surface().h[k] - cb->surface().h[k]);
    diff /= static_cast<double>(field.h.size());
    std::cout << "disc maps vs analytic discs: covered " << a.final.covered_fraction << " / "
              << b.final.covered_fraction << ", mean thickness " << a.final.mean_thickness << " / "
              << b.final.mean_thickness << " m, porosity " << a.final.porosity << " / "
              << b.final.porosity << ", mean |dh| " << diff << " m ("
              << 100 * diff / a.final.mean_thickness << " % of the mean thickness)\n";
    // Footprints differ only in rim cells (a cell is in when its centre is inside the disc, or
    // inside a map cell inside the disc): the covered fraction agrees to a fraction of the rim
    // cells' share (splat 2.3 µm cells across, rim ~ 1/radius of the cells).
    EXPECT_NEAR(a.final.covered_fraction, b.final.covered_fraction, 0.01);
    EXPECT_NEAR(a.solid_volume, b.solid_volume, 1e-9 * a.solid_volume);  // both lay V exactly
    EXPECT_NEAR(a.final.mean_thickness, b.final.mean_thickness, 1e-4 * a.final.mean_thickness);
    EXPECT_NEAR(a.final.porosity, b.final.porosity, 0.005);
    EXPECT_NEAR(a.mean_spread_factor, b.mean_spread_factor, 1e-12);
    EXPECT_LT(diff, 0.05 * a.final.mean_thickness);
}

TEST(DepositLibrary, LaidVolumeEqualsDropletVolume) {
    // Ring-shaped, asymmetric maps on a 2 x 2 grid, rotated at random, on a rough substrate
    // with voids: the solid laid is the droplets' volume and solid + voids fill the height field.
    SubstrateConfig sub = flat_substrate(50e-6, 0.25e-6);
    sub.kind = "grit_blasted";
    sub.ra = 0.5e-6;
    sub.correlation_length = 3e-6;
    const HeightField field = make_substrate(sub, 4);
    splats::SplatLibrary lib;
    lib.diameters = {1e-6, 3e-6};
    lib.velocities = {150, 300};
    lib.droplet_temperatures = {3200};
    lib.substrate_temperatures = {sub.temperature};
    lib.step_heights = {0};
    for (double d : lib.diameters)
        for (double v : lib.velocities)
            lib.entries.push_back(entry(d, v, 3200, sub.temperature, 2.0 + v / 300, 60, true));
    const splats::SplatLookup look(lib, "rings.h5");
    ImpactGeneratorConfig g;
    g.count = 1500;
    g.diameter_median = 1.7e-6;
    g.diameter_gsd = 1.3;
    g.diameter_min = 1e-6;
    g.diameter_max = 3e-6;
    g.velocity_mean = 220;
    g.velocity_std = 30;
    g.temperature_std = 0;
    Impacts im = generate_impacts(g, 50e-6, 50e-6, 5);
    for (double& vn : im.velocity_normal) vn = std::clamp(vn, 150.0, 300.0);
    DepositConfig cfg;
    cfg.voxel_height = 0.02e-6;
    std::unique_ptr<Coating> c;
    const DepositResult r = lay_impacts(cfg, sub, field, im, 9, &c, &look);
    EXPECT_EQ(r.library_splats, static_cast<std::int64_t>(im.size()));
    const double solid_err = std::abs(r.solid_volume - r.splat_volume) / r.splat_volume;
    const double height_err =
        std::abs(r.height_volume - (r.solid_volume + r.void_volume)) / r.height_volume;
    std::cout << "library splats: solid " << r.solid_volume << " m^3 for droplets "
              << r.splat_volume << " m^3 (error " << 100 * solid_err << " %), voids "
              << r.void_volume << " m^3, height field error " << 100 * height_err << " %, porosity "
              << r.final.porosity << "\n";
    EXPECT_LT(solid_err, 0.005);
    EXPECT_LT(height_err, 0.005);
    EXPECT_GT(r.void_volume, 0.0) << "a rough substrate and ring maps leave some voids";
}

TEST(DepositLibrary, StripsGiveTheCoatingLaidOneByOne) {
    const HeightField field = make_substrate(flat_substrate(64e-6, 0.25e-6), 1);  // 256 cells
    splats::SplatLibrary lib;
    lib.diameters = {2e-6};
    lib.velocities = {200};
    lib.droplet_temperatures = {3200};
    lib.substrate_temperatures = {573};
    lib.step_heights = {0};
    lib.entries.push_back(entry(2e-6, 200, 3200, 573, 3.0, 50, true));
    const splats::SplatLookup look(lib, "one.h5");
    const splats::Blend blend = look.blend(lib.entries[0].conditions);
    CoatingOptions opt;
    Coating a(field, opt), b(field, opt);
    RngStream rng(5, "test");
    std::vector<Placement> ps;
    LibraryBlends blends;
    blends.lookup = &look;
    blends.entry = {0};
    blends.weight = {1.0};
    for (int k = 0; k < 2000; ++k) {
        Placement p{rng.uniform(0, 64e-6),
                    rng.uniform(0, 64e-6),
                    2e-6 * (0.8 + 0.4 * rng.uniform()),
                    0.0,
                    k + 1,
                    false};
        p.volume = kPi * std::pow(p.diameter, 3) / 6;
        p.blend_begin = 0;
        p.blend_count = 1;
        p.angle = rng.uniform(0, 2 * kPi);
        p.reach = Coating::map_reach(look, &blends.entry[0], 1, p.diameter);
        ps.push_back(p);
    }
    for (const Placement& p : ps)
        (void)a.stamp_map(p.x, p.y, p.diameter, p.volume, p.angle, blend, look, p.arrival);
    b.stamp_all(ps, 0, ps.size(), 2, &blends);
    EXPECT_EQ(a.surface().h, b.surface().h);
    EXPECT_EQ(a.top(), b.top());
    EXPECT_NEAR(a.void_volume(), b.void_volume(), 1e-9 * std::max(1e-30, a.void_volume()));
    EXPECT_LT(b.deferred_splats(), ps.size());
}

// The AVX2 kernels of the laying (blended map sampling, envelope passes; chosen at run time on
// CPUs that have AVX2) lay the bits the portable loops lay: the same surface, top splats, voxel
// record and volume sums, for rotated blends of four ring maps of different spread over bridged
// columns.
TEST(DepositLibrary, Avx2KernelsLayTheSameBits) {
    if (!Coating::simd_available()) GTEST_SKIP() << "no AVX2 on this CPU: one code path only";
    SubstrateConfig sub = bridged_columns(48e-6, 0.25e-6);  // 192 x 192 cells
    const HeightField field = make_substrate(sub, 1);
    splats::SplatLibrary lib;
    lib.diameters = {1e-6, 3e-6};
    lib.velocities = {100, 300};
    lib.droplet_temperatures = {3200};
    lib.substrate_temperatures = {573};
    lib.step_heights = {0};
    for (double d : lib.diameters)
        for (double v : lib.velocities)
            lib.entries.push_back(entry(d, v, 3200, 573, 2.5 + d / 1e-6 + v / 200, 40, true));
    // two maps thick up to their edges (their rectangle's border, not only a disc inside it,
    // is then laid: where the padded and the span sampling differ if either is wrong)
    for (std::size_t k : {std::size_t{1}, std::size_t{2}})
        for (double& t : lib.entries[k].outcome.map.thickness)
            if (t == 0) t = 0.1;
    const splats::SplatLookup look(lib, "four.h5");
    LibraryBlends blends;
    blends.lookup = &look;
    RngStream rng(7, "test");
    std::vector<Placement> ps;
    for (int k = 0; k < 1500; ++k) {
        splats::SplatConditions q = lib.entries[0].conditions;
        q.diameter = rng.uniform(1e-6, 3e-6);
        q.velocity_normal = rng.uniform(100, 300);
        Placement p{rng.uniform(0, 48e-6), rng.uniform(0, 48e-6), q.diameter, 0.0, k + 1, false};
        p.volume = kPi * std::pow(p.diameter, 3) / 6;
        const splats::Blend b = look.blend(q);
        p.blend_begin = static_cast<std::uint32_t>(blends.entry.size());
        for (const auto& [e, wt] : b.weights) {
            blends.entry.push_back(static_cast<std::uint32_t>(e));
            blends.weight.push_back(wt);
        }
        p.blend_count = static_cast<std::uint32_t>(b.weights.size());
        p.angle = rng.uniform(0, 2 * kPi);
        p.reach = Coating::map_reach(look, &blends.entry[p.blend_begin], p.blend_count, p.diameter);
        ps.push_back(p);
    }
    std::size_t four = 0;
    for (const Placement& p : ps) four += p.blend_count == 4;
    ASSERT_GT(four, ps.size() / 2);  // most splats blend four maps
    // AVX2 and portable code, each with the padded maps (one loop over all maps of a row)
    // and with the span of each map found (CoatingOptions::padded_maps = false)
    CoatingOptions on, off, on_spans, off_spans;
    off.simd = off_spans.simd = false;
    on_spans.padded_maps = off_spans.padded_maps = false;
    Coating a(field, on), b(field, off), c(field, on_spans), d(field, off_spans);
    for (Coating* x : {&a, &b, &c, &d}) x->stamp_all(ps, 0, ps.size(), 1, &blends);
    auto same = [](const Coating& x, const Coating& y, const char* what) {
        std::size_t differ = 0;
        for (std::size_t k = 0; k < x.surface().h.size(); ++k)
            differ += x.surface().h[k] != y.surface().h[k];
        std::printf(
            "%s: %zu of %zu heights differ; void volume %.17g / %.17g m^3, "
            "solid voxels %llu / %llu, void voxels %llu / %llu\n",
            what, differ, x.surface().h.size(), x.void_volume(), y.void_volume(),
            static_cast<unsigned long long>(x.voxels()->solid_voxels()),
            static_cast<unsigned long long>(y.voxels()->solid_voxels()),
            static_cast<unsigned long long>(x.voxels()->void_voxels()),
            static_cast<unsigned long long>(y.voxels()->void_voxels()));
        ASSERT_GT(y.void_volume(), 0.0);  // bridged: the envelope mattered
        EXPECT_EQ(differ, 0u) << what;
        EXPECT_EQ(x.top(), y.top()) << what;
        EXPECT_EQ(x.void_volume(), y.void_volume()) << what;
        EXPECT_EQ(x.solid_volume(), y.solid_volume()) << what;
        EXPECT_EQ(x.voxels()->solid_voxels(), y.voxels()->solid_voxels()) << what;
        EXPECT_EQ(x.voxels()->void_voxels(), y.voxels()->void_voxels()) << what;
        EXPECT_EQ(x.voxels()->pores().volumes, y.voxels()->pores().volumes) << what;
    };
    same(a, b, "AVX2 vs portable");
    same(c, d, "AVX2 vs portable, map spans");
    same(a, c, "AVX2, padded maps vs map spans");
    same(b, d, "portable, padded maps vs map spans");
}

TEST(DepositLibrary, OutsideTheGridIsAnErrorOrAnAnalyticDisc) {
    const SubstrateConfig sub = flat_substrate(30e-6, 0.25e-6);
    const HeightField field = make_substrate(sub, 1);
    splats::SplatLibrary lib;
    lib.diameters = {1e-6, 2e-6};
    lib.velocities = {200};
    lib.droplet_temperatures = {3200};
    lib.substrate_temperatures = {573};
    lib.step_heights = {0};
    for (double d : lib.diameters) lib.entries.push_back(entry(d, 200, 3200, 573, 3.0, 40, false));
    const splats::SplatLookup look(lib, "small.h5");
    Impacts im = monodisperse(50, 1.5e-6, 200, 3200, 30e-6);
    im.diameter[10] = 4e-6;  // Re and We beyond the library
    DepositConfig cfg;
    cfg.voxels = false;
    try {
        (void)lay_impacts(cfg, sub, field, im, 1, nullptr, &look);
        FAIL() << "no error outside the grid";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("small.h5"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("Re"), std::string::npos) << e.what();
    }
    cfg.outside_library = "analytic";
    const DepositResult r = lay_impacts(cfg, sub, field, im, 1, nullptr, &look);
    EXPECT_EQ(r.outside_library, 1);
    EXPECT_EQ(r.library_splats, 49);
    // another droplet material than the library's
    im.material = "tin";
    EXPECT_THROW((void)lay_impacts(cfg, sub, field, im, 1, nullptr, &look), ConfigError);
}

// The voxel record built tile by tile after laying (deposit.tile_cells > 0: the height field
// alone is kept while laying, with the logged lower faces; what lay_impacts does when a .vdb is
// asked for) and the record tallied while laying (tile_cells > 0 without a .vdb: counts, void
// runs and the cut row only) are the record kept whole: the same solid and void voxels, the
// same pores and the same cut, for library maps, analytic discs and spheres over columns that
// are bridged, on 1 and 2 threads, with tiles that do and do not divide the patch.
TEST(DepositTiles, TiledRecordIsTheWholeRecord) {
    SubstrateConfig sub = bridged_columns(64e-6, 0.25e-6);  // 256 x 256 cells
    const HeightField field = make_substrate(sub, 1);
    splats::SplatLibrary lib;
    lib.diameters = {2e-6};
    lib.velocities = {200};
    lib.droplet_temperatures = {3200};
    lib.substrate_temperatures = {573};
    lib.step_heights = {0};
    lib.entries.push_back(entry(2e-6, 200, 3200, 573, 3.0, 50, true));
    const splats::SplatLookup look(lib, "one.h5");
    ImpactGeneratorConfig g;
    g.count = 4000;
    g.diameter_median = 2e-6;
    g.diameter_gsd = 1.3;
    g.unmolten_probability = 0.1;
    const Impacts im = generate_impacts(g, 64e-6, 64e-6, 9);
    DepositConfig cfg;
    cfg.outside_library = "analytic";
    cfg.voxel_height = 0.05e-6;
    cfg.samples = 3;
    RecordRequest req;
    req.cut_row = 100;
    cfg.tile_cells = 0;
    omp_set_num_threads(1);
    const DepositResult whole = lay_impacts(cfg, sub, field, im, 9, nullptr, &look, req);
    ASSERT_GT(whole.library_splats, 0);
    ASSERT_GT(whole.spheres, 0);
    ASSERT_GT(whole.pores.count, 10);
    // (tallied: the tile size only picks the mode; replayed: tiles that do and do not divide
    // the patch)
    struct Run {
        bool replay;
        int threads;
        std::int64_t tile;
    };
    for (const Run& run :
         {Run{false, 1, 37}, Run{false, 2, 37}, Run{true, 1, 37}, Run{true, 2, 300}}) {
        const bool replay = run.replay;
        const int threads = run.threads;
        const std::int64_t tile = run.tile;
        omp_set_num_threads(threads);
        cfg.tile_cells = tile;
        VdbGrids grids(sub.cell_size, cfg.voxel_height);
        RecordRequest r = req;
        if (replay) r.vdb = &grids;  // a .vdb: rebuilt tile by tile, else tallied
        const DepositResult t = lay_impacts(cfg, sub, field, im, 9, nullptr, &look, r);
        std::printf(
            "%s, tiles %lld, %d threads: solid %llu / %llu voxels, void %llu / %llu, pores "
            "%lld / %lld, record memory %.3g / %.3g MB\n",
            replay ? "replayed" : "tallied", static_cast<long long>(tile), threads,
            static_cast<unsigned long long>(t.solid_voxels),
            static_cast<unsigned long long>(whole.solid_voxels),
            static_cast<unsigned long long>(t.void_voxels),
            static_cast<unsigned long long>(whole.void_voxels),
            static_cast<long long>(t.pores.count), static_cast<long long>(whole.pores.count),
            t.voxel_memory / 1e6, whole.voxel_memory / 1e6);
        EXPECT_EQ(t.solid_voxels, whole.solid_voxels);
        EXPECT_EQ(t.void_voxels, whole.void_voxels);
        EXPECT_EQ(t.pores.volumes, whole.pores.volumes);
        EXPECT_EQ(t.cut.k0, whole.cut.k0);
        EXPECT_EQ(t.cut.arrival, whole.cut.arrival);
        EXPECT_EQ(t.cut.is_void, whole.cut.is_void);
        // Volume sums are added per strip on 2 threads (rounding only).
        EXPECT_NEAR(t.final.porosity, whole.final.porosity, 1e-12);
        if (replay && tile < 256) {
            EXPECT_LT(t.voxel_memory, whole.voxel_memory);
        }
    }
    omp_set_num_threads(omp_get_num_procs());
}

// A partially molten droplet lays a liquid disc and a solid core sphere under one arrival index
// (deposit/src/stage.cpp): in the tiled record each splat takes its own logged lower faces
// (they are logged by the index of the splat, not its arrival), so the record is still the
// whole record: the same solid and void voxels, pores and cut, with bridged discs over columns
// and cores whose lowest cells are logged.
TEST(DepositTiles, SplatsSharingAnArrivalKeepTheirOwnLowerFaces) {
    SubstrateConfig sub = bridged_columns(32e-6, 0.25e-6);  // 128 x 128 cells
    const HeightField field = make_substrate(sub, 1);
    RngStream rng(3, "test");
    std::vector<Placement> ps;
    const double d = 2e-6, v = kPi * d * d * d / 6, f = 0.7;  // molten fraction f
    for (int k = 0; k < 300; ++k) {
        const double x = rng.uniform(0, 32e-6), y = rng.uniform(0, 32e-6);
        ps.push_back(Placement{x, y, 3.0 * std::cbrt(f) * d, f * v, k + 1, false});
        ps.push_back(Placement{x, y, std::cbrt(1 - f) * d, (1 - f) * v, k + 1, true});
    }
    CoatingOptions whole;
    whole.voxel_height = 0.05e-6;
    whole.track_top = false;
    CoatingOptions tiled = whole;
    tiled.tile_cells = 50;
    CoatingOptions tallied = tiled;
    tallied.tally = true;
    tallied.cut_row = 60;
    Coating a(field, whole), b(field, tiled), c(field, tallied);
    a.stamp_all(ps, 0, ps.size(), 1);
    b.stamp_all(ps, 0, ps.size(), 2);
    c.stamp_all(ps, 0, ps.size(), 2);
    RecordRequest req;
    req.cut_row = 60;
    const RecordSummary ra = a.summarize_record(ps, 1, nullptr, req);
    const RecordSummary rb = b.summarize_record(ps, 2, nullptr, req);
    const RecordSummary rc = c.summarize_record(ps, 2, nullptr, req);
    // the tallied record as the whole one (summarized twice: the log is kept)
    const RecordSummary rc2 = c.summarize_record(ps, 1, nullptr, req);
    for (const RecordSummary* r : {&rc, &rc2}) {
        EXPECT_EQ(r->solid_voxels, ra.solid_voxels);
        EXPECT_EQ(r->void_voxels, ra.void_voxels);
        EXPECT_EQ(r->pores.volumes, ra.pores.volumes);
        EXPECT_EQ(r->cut.k0, ra.cut.k0);
        EXPECT_EQ(r->cut.arrival, ra.cut.arrival);
        EXPECT_EQ(r->cut.is_void, ra.cut.is_void);
    }
    // a cut at another row than the tallied one, or a .vdb, cannot be given
    RecordRequest other = req;
    other.cut_row = 61;
    EXPECT_THROW((void)c.summarize_record(ps, 1, nullptr, other), NumericalError);
    VdbGrids grids(0.25e-6, 0.05e-6);
    RecordRequest with_vdb;
    with_vdb.vdb = &grids;
    EXPECT_THROW((void)c.summarize_record(ps, 1, nullptr, with_vdb), NumericalError);
    std::printf("shared arrivals: solid %llu / %llu voxels, void %llu / %llu, pores %lld / %lld\n",
                static_cast<unsigned long long>(rb.solid_voxels),
                static_cast<unsigned long long>(ra.solid_voxels),
                static_cast<unsigned long long>(rb.void_voxels),
                static_cast<unsigned long long>(ra.void_voxels),
                static_cast<long long>(rb.pores.count), static_cast<long long>(ra.pores.count));
    ASSERT_GT(ra.void_voxels, 0u);
    EXPECT_EQ(a.surface().h, b.surface().h);
    EXPECT_EQ(rb.solid_voxels, ra.solid_voxels);
    EXPECT_EQ(rb.void_voxels, ra.void_voxels);
    EXPECT_EQ(rb.pores.volumes, ra.pores.volumes);
    EXPECT_EQ(rb.cut.arrival, ra.cut.arrival);
    EXPECT_EQ(rb.cut.is_void, ra.cut.is_void);
}
