#pragma once
//! Superposition of splats in arrival order on a periodic height field, with the record of the
//! voids they leave.
//!
//! Bridging rule (explicit, uncalibrated: to be calibrated against spsim's SPH step and
//! patterned-substrate runs; the thesis' SPH steps were 0.12–0.54 µm). Its parameters, their
//! reasoning and the outcomes it is held to (the calibration) are kept in
//! data/deposit/bridging.toml, checked by the validation deposit-bridging-calibration. A splat of
//! thickness t
//! lands on the current surface h over its footprint F. Its liquid follows every drop of the
//! surface up to a critical height Δc = critical_step_ratio · t + critical_step; beyond that it
//! leaves the edge of the drop as a sheet that sinks at most with slope s = bridge_slope per unit
//! horizontal distance. Its lower face is therefore
//!     b(x) = max( h(x),  max_{y ∈ F} [ h(y) − Δc − s |x − y| ] ),   x ∈ F,
//! a slope-limited envelope of the surface. The gap [h(x), b(x)) is a void; the splat's solid
//! fills [b(x), b(x) + t_F) with t_F = V / (|F| dx²), so the splat volume V is laid exactly.
//! Consequences: drops up to Δc are followed without voids (on a flat substrate the only drops
//! are splat rims, so equal discs leave no pores until four rims pile up in one place); a step
//! of height H > Δc leaves a wedge of void of height H − Δc and length (H − Δc)/s in its lower
//! corner; a trench or column gap of width w and depth H is bridged with a V-shaped void, so
//! narrow gaps stay nearly empty and wide ones fill. Small splats (Δc small) leave wedges beside
//! the rims of large ones, so porosity depends on the size distribution. In a coating most voids
//! are wedges at piles of rims just deeper than Δc, of length (H − Δc)/s below a cell: each cell
//! therefore takes the mean of the wedge over its width, not its value at the centre — with e
//! the envelope at the centre, g = e − h and R = s dx / 2 (the envelope falls by 2R across the
//! cell), the void is g for g ≥ R, (g + R)² / (4R) for |g| < R and 0 below, so a wedge shorter
//! than a cell still leaves its volume (bench deposit-resolution). On the grid, |x − y|
//! is the distance from the edge of source cell y to the centre of x (centre distance − dx/2: a
//! cell's surface reaches half a cell towards its neighbours, so a cliff between two cells is at
//! their common edge), measured with a 5×5 chamfer (weights 1, √2, √5 cells; within 2 % of
//! Euclidean; Borgefors, Comput. Vision Graph. Image Process. 34 (1986) 344); a cell is never its
//! own source. Unmolten droplets are rigid spheres resting on the highest point beneath them; the
//! space under their lower hemisphere is void (a height field holds no overhangs).
#include <chrono>
#include <cstdint>
#include <ctime>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "spsim/deposit/substrate.hpp"
#include "spsim/deposit/voxel_record.hpp"

namespace spsim::config {
class Table;
}
namespace spsim::splats {
class SplatLookup;
struct SplatLibrary;
struct Blend;
struct ThicknessMap;
}  // namespace spsim::splats

namespace spsim::deposit {

//! Scene sub-table [deposit.bridging]: parameters of the bridging rule above. Defaults: [rule]
//! of data/deposit/bridging.toml (standard()), where their reasoning is given.
struct BridgingRule {
    double critical_step_ratio = 0.0;  //!< Δc / t [1]
    double critical_step = 0.0;        //!< absolute part of Δc [m]
    double bridge_slope = 0.0;         //!< s: sink of a detached sheet per unit length [1]

    //! The rule of data/deposit/bridging.toml (read once; a missing file or key is an error).
    static const BridgingRule& standard();
    static BridgingRule read(const config::Table& t);
};

struct CoatingOptions {
    BridgingRule bridging = BridgingRule::standard();
    bool track_voxels = true;      //!< keep the 3D voxel record
    bool track_top = true;         //!< keep the top splat of each cell (4 bytes a cell)
    double voxel_height = 0.1e-6;  //!< dz [m]
    //! Height of the top of the patterned features [m]; the "gaps" to fill lie between the
    //! substrate and this plane. NaN: none (fill fraction not computed).
    double feature_top = std::numeric_limits<double>::quiet_NaN();
    //! Room reserved per voxel column at its first run (2 x splats over a point is plenty) [1].
    int expected_runs = 8;
    //! 0: the voxel record is kept whole while laying. > 0: only the height field is kept while
    //! laying (with the lower face of every cell a splat did not lay on the surface); the record
    //! is then rebuilt tile by tile, tiles of tile_cells x tile_cells columns, by
    //! summarize_record, so its memory is that of a tile per thread [cells].
    int tile_cells = 0;
    //! With tile_cells > 0: the voxel counts, the void runs and the cut at cut_row are tallied
    //! while laying, column by column as VoxelRecord stores them (8 bytes a cell and the void
    //! runs), instead of rebuilding the record tile by tile in summarize_record (which can then
    //! not add the record to a .vdb, and gives the cut at cut_row only).
    bool tally = false;
    int cut_row = -1;  //!< tally: row j of the x-z cut (< 0: none)
    //! Lay with the AVX2 code (the per-splat work compiled for AVX2, with four-lane kernels
    //! for the library map sampling and the envelope passes) where the CPU has it
    //! (Coating::simd_available()); it gives the same bits as the portable code (a switch for
    //! the test that checks so). Not a scene key.
    bool simd = true;
    //! Sample the library maps through copies with a zero border (Coating::pad_maps): the
    //! same bits as finding each map's span on a row (a switch for the test that checks so).
    //! Not a scene key.
    bool padded_maps = true;
};

//! What summarize_record should produce besides the counts and pores.
struct RecordRequest {
    int cut_row = -1;         //!< row j of the x-z cut (< 0: none)
    VdbGrids* vdb = nullptr;  //!< grids to add the record to (for coating.vdb)
    //! Tiled: free the log of lower faces before the pores are found (less peak memory); the
    //! record can then not be summarized again.
    bool release_log = false;
};

//! Wall and CPU time (all threads: user + system of the process) of one phase of the stage [s].
struct PhaseTime {
    std::string name;
    double wall_s = 0.0, cpu_s = 0.0;
};

//! Times phase after phase: lap(name) adds the time since the last lap (or construction or
//! restart) to the phase `name` (appended at its first lap).
class PhaseClock {
public:
    explicit PhaseClock(std::vector<PhaseTime>& out) : out_(out) { restart(); }
    void lap(const std::string& name) {
        const auto wall = std::chrono::steady_clock::now();
        const std::clock_t cpu = std::clock();
        PhaseTime* p = nullptr;
        for (PhaseTime& q : out_)
            if (q.name == name) p = &q;
        if (!p) p = &out_.emplace_back(PhaseTime{name, 0.0, 0.0});
        p->wall_s += std::chrono::duration<double>(wall - wall0_).count();
        p->cpu_s += static_cast<double>(cpu - cpu0_) / CLOCKS_PER_SEC;
        wall0_ = wall;
        cpu0_ = cpu;
    }
    void restart() {
        wall0_ = std::chrono::steady_clock::now();
        cpu0_ = std::clock();
    }

private:
    std::vector<PhaseTime>& out_;
    std::chrono::steady_clock::time_point wall0_;
    std::clock_t cpu0_ = 0;
};

//! The voxel record's figures.
struct RecordSummary {
    bool present = false;  //!< false when the coating keeps no record
    std::uint64_t solid_voxels = 0, void_voxels = 0;
    double voxel_volume = 0.0;     //!< [m^3]
    std::size_t memory_bytes = 0;  //!< record held in memory (tiled: the tiles of all threads)
    PoreStats pores;
    VoxelCut cut;                   //!< at RecordRequest::cut_row (empty if none)
    std::vector<PhaseTime> phases;  //!< of summarize_record
};

//! What one stamp did.
struct StampResult {
    int cells = 0;             //!< footprint cells
    double void_volume = 0.0;  //!< [m^3]
};

//! One splat to lay (see Coating::stamp_all).
struct Placement {
    double x = 0.0, y = 0.0;   //!< centre [m]
    double diameter = 0.0;     //!< [m]
    double volume = 0.0;       //!< [m^3]
    std::int32_t arrival = 0;  //!< 1-based arrival index
    bool sphere = false;       //!< rigid sphere (unmolten) instead of a disc
    //! Library splat: blend_count > 0 entries of the LibraryBlends given to stamp_all, from
    //! blend_begin; `diameter` is then the droplet diameter d that scales the maps.
    std::uint32_t blend_begin = 0;
    std::uint32_t blend_count = 0;
    double angle = 0.0;  //!< rotation of a library splat's map about its centre [rad]
    double reach = 0.0;  //!< library splat: footprint radius [m]
};

//! The library splats of a stamp_all call: for each, (entry, weight) pairs into `lookup`'s
//! library, flat (see Placement::blend_begin).
struct LibraryBlends {
    const splats::SplatLookup* lookup = nullptr;
    std::vector<std::uint32_t> entry;
    std::vector<double> weight;
};

class Coating {
public:
    Coating(HeightField substrate, CoatingOptions options);
    //! The same on a substrate shared with the caller (no copy of its heights).
    Coating(std::shared_ptr<const HeightField> substrate, CoatingOptions options);

    //! Lays a disc of diameter D [m] and volume V [m^3] centred at (x, y) [m] (periodic).
    StampResult stamp_disc(double x, double y, double diameter, double volume,
                           std::int32_t arrival);
    //! Lays a splat from the library: the blend of the entries' thickness maps (lengths / d),
    //! scaled by the droplet diameter d [m], rotated by `angle` [rad] and scaled in thickness
    //! so that exactly the volume V [m^3] is laid, centred at (x, y) [m] (periodic). Bridging as
    //! for a disc, with the mean thickness of the footprint for t.
    StampResult stamp_map(double x, double y, double diameter, double volume, double angle,
                          const splats::Blend& blend, const splats::SplatLookup& lookup,
                          std::int32_t arrival);
    //! Lays a rigid sphere of diameter d [m] (volume V [m^3], kept exact) at (x, y).
    StampResult stamp_sphere(double x, double y, double diameter, double volume,
                             std::int32_t arrival);
    //! Lays splats [begin, end) in order, with up to `threads` threads: chunk by chunk, the
    //! splats inside strips along x in parallel, then those crossing a strip border (or
    //! depending on such) in the strips shifted by half a strip, in parallel, then the rest
    //! one by one; each cell sees its splats in arrival order, so the coating is the same as
    //! laid one by one (up to the rounding of the volume sums). splats[k] is the k-th splat
    //! laid (the tiled record logs it so).
    void stamp_all(const std::vector<Placement>& splats, std::size_t begin, std::size_t end,
                   int threads, const LibraryBlends* blends = nullptr);
    //! Footprint radius of a library splat of diameter d [m] made of these entries [m].
    [[nodiscard]] static double map_reach(const splats::SplatLookup& lookup,
                                          const std::uint32_t* entries, std::size_t count,
                                          double diameter);

    [[nodiscard]] const HeightField& surface() const noexcept { return surface_; }
    [[nodiscard]] const HeightField& substrate() const noexcept { return substrate_; }
    //! Splats over each cell, saturating at kCountMax (see count_saturated()).
    [[nodiscard]] const std::vector<std::uint16_t>& count() const noexcept { return count_; }
    static constexpr std::uint16_t kCountMax = std::numeric_limits<std::uint16_t>::max();
    //! Splats laid on a cell whose count had saturated (0 when every count is exact).
    [[nodiscard]] std::uint64_t count_saturated() const noexcept { return acc_.saturated; }
    //! 1-based arrival index of the top splat of each cell (0: bare; empty unless
    //! CoatingOptions::track_top).
    [[nodiscard]] const std::vector<std::int32_t>& top() const noexcept { return top_; }
    //! The whole voxel record (nullptr when tracking is off or the record is tiled).
    [[nodiscard]] const VoxelRecord* voxels() const noexcept { return voxels_.get(); }
    //! Counts, pores and the requested cut of the voxel record. Tiled (tile_cells > 0): the
    //! record is rebuilt tile by tile from `splats` (every splat laid so far, in the order laid,
    //! with the blends given to stamp_all) on `threads` threads; each tile replays the splats
    //! over it with their laid thickness and the lower faces logged while laying, so the result
    //! is the record the whole coating would have kept.
    [[nodiscard]] RecordSummary summarize_record(const std::vector<Placement>& splats, int threads,
                                                 const LibraryBlends* blends,
                                                 const RecordRequest& request);
    //! Voxel rows [k_lo, k_hi] of the cut at row j: from 4 below the lowest substrate point of
    //! the row to 4 above its highest surface point.
    void cut_range(int j, int& k_lo, int& k_hi) const;
    [[nodiscard]] const CoatingOptions& options() const noexcept { return opt_; }
    //! Whether this CPU runs the AVX2 kernels of CoatingOptions::simd (x86-64 with AVX2).
    [[nodiscard]] static bool simd_available() noexcept;

    [[nodiscard]] double area() const noexcept;
    [[nodiscard]] double solid_volume() const noexcept { return acc_.solid; }  //!< [m^3]
    [[nodiscard]] double void_volume() const noexcept { return acc_.voids; }   //!< [m^3]
    //! Fraction of cells covered by at least one splat.
    [[nodiscard]] double covered_fraction() const noexcept;
    //! Volume between substrate and feature_top [m^3] (0 if none).
    [[nodiscard]] double gap_volume() const noexcept { return gap_volume_; }
    //! Solid volume below feature_top / gap volume (NaN if no features).
    [[nodiscard]] double fill_fraction() const noexcept;
    [[nodiscard]] double gap_void_volume() const noexcept { return acc_.gap_void; }
    //! Splats stamp_all laid after the strips (crossing a border or depending on such): in the
    //! shifted strips or, crossing their borders too, one by one.
    [[nodiscard]] std::uint64_t deferred_splats() const noexcept { return deferred_; }
    //! stamp_all's thread CPU time [s]: its critical path (the serial parts and, in each
    //! parallel phase, the slowest strip: about its wall time on idle cores) and its total.
    [[nodiscard]] double lay_critical_seconds() const noexcept { return lay_critical_s_; }
    [[nodiscard]] double lay_thread_seconds() const noexcept { return lay_thread_s_; }

private:
    // Local window of one stamp (reused buffers; one per thread). The footprint is, in each
    // window row b, the contiguous span of columns [lo[b], hi[b]) whose centres lie in the
    // footprint disc (a library map further drops the cells where it is zero: `in`).
    struct Window {
        int i0 = 0, j0 = 0, w = 0, h = 0;
        std::vector<int> col, row;     // wrapped grid column / row of each window column / row
        std::vector<double> rx2, ry2;  // squared offsets of column / row centres [m^2]
        std::vector<int> lo, hi;       // footprint span of each row
        std::vector<std::uint8_t> in;  // library map: the span cells the map covers
        std::vector<double> hl, env, t;
        // Set by map_thickness for the next lay_footprint (which then skips its own pass):
        // the footprint cells (w.in) and their lowest and highest surface.
        bool range = false;
        int cells = 0;
        double hmin = 0.0, hmax = 0.0;
        // map_thickness asks map_tau for the footprint's sums (want_sums); `sums` says it
        // made them (in its loop over all maps): cells, hmin, hmax and tau_sum (the map
        // thickness / d summed row by row in column order)
        bool want_sums = false, sums = false;
        double tau_sum = 0.0;
    };
    // What the tiled replay needs to recompute a splat's laid thickness on a part of its
    // footprint: the factor found on the whole footprint while laying.
    struct Laid {
        double scale = 0.0;        // disc or `uniform`: the thickness [m]; map: per unit map
                                   // thickness; sphere: per unit chord
        std::int32_t single = -1;  // map smaller than a cell: the window cell it was laid on
        std::uint8_t uniform = 0;  // sphere laid with equal thickness (no chord inside)
    };
    // Lower face of a splat in a cell where it is not the surface it landed on (tiled record).
    struct Bottom {
        std::uint32_t splat;  // index of the splat in the order laid
        std::uint32_t cell;   // tile << tile_shift_ | cell of the tile (row-major, ts wide)
        float z;  // [m], as stored
    };
    // Running sums (one per thread, added up after each parallel stretch).
    struct Sums {
        std::uint64_t covered = 0, saturated = 0;
        double solid = 0, voids = 0, gap_solid = 0, gap_void = 0;
        std::vector<Bottom> bottoms;
        // tallied record: voxel counts, and the void runs closed, in full blocks of kRunBlock
        // (no growth copies of the largest array) and the one being filled
        std::uint64_t solid_voxels = 0, void_voxels = 0;
        std::vector<std::vector<VoidRun>> run_blocks;
        std::vector<VoidRun> runs;
        // 12 MiB blocks, asked for in huge pages (reserve_block): a page fault per 2 MiB
        static constexpr std::size_t kRunBlock = std::size_t{1} << 20;
        static void reserve_block(std::vector<VoidRun>& v);
        void add_run(const VoidRun& r) {
            if (runs.capacity() == 0) reserve_block(runs);
            runs.push_back(r);
            if (runs.size() == kRunBlock) {
                run_blocks.push_back(std::move(runs));
                runs = {};
            }
        }
        // Adds o to these sums and clears it, but for the block of void runs o is filling,
        // which o keeps (a thread's sums go on filling it in the next parallel phase; the
        // runs are sorted before they are used, so where they are kept does not matter).
        void add_keeping_runs(Sums&& o) {
            std::vector<VoidRun> open = std::move(o.runs);
            o.runs = {};
            add(std::move(o));
            o.runs = std::move(open);
        }
        void add(Sums&& o) {
            covered += o.covered;
            saturated += o.saturated;
            solid += o.solid;
            voids += o.voids;
            gap_solid += o.gap_solid;
            gap_void += o.gap_void;
            bottoms.insert(bottoms.end(), o.bottoms.begin(), o.bottoms.end());
            solid_voxels += o.solid_voxels;
            void_voxels += o.void_voxels;
            for (auto& b : o.run_blocks) run_blocks.push_back(std::move(b));
            if (!o.runs.empty()) {
                o.runs.shrink_to_fit();
                run_blocks.push_back(std::move(o.runs));
            }
            o = Sums{};
        }
    };
    // A library splat's blended maps in its rotated frame (see map_tau).
    struct MapFrame {
        struct Source {
            const double* t;
            int nx, ny;
            double inv, hx, hy, weight;
            const splats::ThicknessMap* revolved;  // 2D profile: splats::sample_map
            double ru, rv;  // 1 / index step along a window row (0: none)
            // the map with a border of one zero cell (see pad_maps; nullptr: none), nx + 2
            // wide
            const double* pad = nullptr;
        };
        std::vector<Source> src;
        double x = 0, y = 0, diameter = 0, c = 1, s = 0;
    };
    // Cell range [lo, hi] of the footprint of a disc of radius r about x (before wrapping).
    void footprint_range(double x, double r, int& lo, int& hi) const;
    // The footprint of a disc of radius r about (x, y) in w (spans), and the surface under it
    // (hl) if `heights`.
    void gather(Window& w, double x, double y, double r, bool heights = true) const;
    void gather_body(Window& w, double x, double y, double r, bool heights) const;
    void gather_avx2(Window& w, double x, double y, double r, bool heights) const;
    // The library's maps with a border of one zero cell (padded_), for map_tau: a cell centre
    // outside a map samples the border (its index clamped to it), which adds the same +0 as
    // leaving the map out, so the maps of a blend are summed over the whole row in one loop
    // without finding the span of each. Made once per library, before any thread reads it.
    void pad_maps(const splats::SplatLookup& lookup);
    void map_frame(MapFrame& f, const Placement& p, const splats::SplatLookup& lookup,
                   const std::uint32_t* entries, const double* weights) const;
    // w.t = blended map thickness / d (tau) and w.in = tau > 0 on the footprint cells of window
    // rows [b0, b1) and columns [a0, a1).
    void map_tau(Window& w, const MapFrame& f, int b0, int b1, int a0, int a1) const;
    // (gather and map_tau: their bodies, and the bodies compiled for AVX2 as lay_footprint's)
    void map_tau_body(Window& w, const MapFrame& f, int b0, int b1, int a0, int a1) const;
    void map_tau_avx2(Window& w, const MapFrame& f, int b0, int b1, int a0, int a1) const;
    // w.t = map thickness / d of a library splat on the gathered footprint (w.in updated; 1 on
    // the one cell of a map smaller than a cell); returns the factor from it to the laid,
    // volume-corrected thickness, in `single` the cell a map smaller than a cell is laid on
    // (-1: none) and in `cells` the footprint cells.
    double map_thickness(Window& w, const MapFrame& f, double volume, std::int32_t& single,
                         int& cells) const;
    // w.t = column length of a rigid sphere on the gathered footprint.
    Laid sphere_lengths(Window& w, double radius, double volume) const;
    // Lays the cells of one stamp (coating.cpp).
    struct Layer;
    StampResult disc(Window& w, Sums& s, const Placement& p, std::uint32_t index);
    StampResult sphere(Window& w, Sums& s, const Placement& p, std::uint32_t index);
    StampResult map(Window& w, Sums& s, const Placement& p, const splats::SplatLookup& lookup,
                    const std::uint32_t* entries, const double* weights, std::uint32_t index);
    // Lays the footprint with per-cell thickness (w.t x factor on the cells w.in, when
    // `per_cell`) or t_mean everywhere, bridging with the critical drop of mean thickness
    // t_mean.
    StampResult lay_footprint(Window& w, Sums& s, double t_mean, bool per_cell,
                              std::int32_t arrival, std::uint32_t index, double factor = 1.0);
    // Its body, and the body compiled for AVX2 (the same operations; lay_footprint takes it
    // with simd_).
    StampResult lay_footprint_body(Window& w, Sums& s, double t_mean, bool per_cell,
                                   std::int32_t arrival, std::uint32_t index, double factor);
    StampResult lay_footprint_avx2(Window& w, Sums& s, double t_mean, bool per_cell,
                                   std::int32_t arrival, std::uint32_t index, double factor);
    StampResult place(Window& w, Sums& s, const Placement& p, const LibraryBlends* b,
                      std::uint32_t index) {
        if (p.blend_count > 0 && b && b->lookup)
            return map(w, s, p, *b->lookup, &b->entry[p.blend_begin], &b->weight[p.blend_begin],
                       index);
        return p.sphere ? sphere(w, s, p, index) : disc(w, s, p, index);
    }
    void log_laid(std::uint32_t index, const Laid& l) {
        if (index < laid_.size()) laid_[index] = l;
    }
    // Index of the next splat laid by a stamp_* call of one splat (log of the tiled record).
    std::uint32_t take_index();
    static double footprint_radius(const Placement& p) {
        return p.blend_count > 0 ? p.reach : 0.5 * p.diameter;
    }
    // Tiled record rebuilt by replay: the splats' thickness factors, by index in the order laid.
    bool tiled() const noexcept { return opt_.track_voxels && opt_.tile_cells > 0 && !opt_.tally; }
    // Tallied record (CoatingOptions::tally): adds to the tally of column `cell` the void
    // [h, bottom) (if bottom > h) and the solid [bottom, top_z) of a splat.
    void tally_cell(Sums& s, std::size_t cell, double h, double bottom, double top_z);
    // summarize_record of a tallied record.
    RecordSummary tallied_record(int threads, const RecordRequest& req);

    std::shared_ptr<const HeightField> sub_;
    const HeightField& substrate_;
    HeightField surface_;
    CoatingOptions opt_;
    bool simd_ = false;  // the AVX2 kernels (CoatingOptions::simd on a CPU that has them)
    std::vector<std::uint16_t> count_;
    std::vector<std::int32_t> top_;
    std::unique_ptr<VoxelRecord> voxels_;
    // Tallied record: per column the top voxel of its runs (kEmpty: none yet) and the first
    // voxel of its open void run (kNoVoid: the top run is solid), and the cut row's record.
    static constexpr std::int32_t kEmpty = std::numeric_limits<std::int32_t>::min();
    static constexpr std::int32_t kNoVoid = std::numeric_limits<std::int32_t>::min();
    struct TallyColumn {
        std::int32_t top, void0;
    };
    // (elements left uninitialized by resize: the tally is filled on the threads, so its pages
    // are first touched in parallel)
    template <class T>
    struct UninitializedAllocator : std::allocator<T> {
        template <class U>
        struct rebind {
            using other = UninitializedAllocator<U>;
        };
        UninitializedAllocator() = default;
        template <class U>
        UninitializedAllocator(const UninitializedAllocator<U>&) noexcept {}
        template <class U>
        void construct(U* p) noexcept {
            ::new (static_cast<void*>(p)) U;
        }
        template <class U, class... A>
        void construct(U* p, A&&... a) {
            ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
        }
    };
    std::vector<TallyColumn, UninitializedAllocator<TallyColumn>> tally_;
    std::unique_ptr<VoxelRecord> cut_record_;
    double inv_dz_ = 0.0;
    double gap_volume_ = 0.0;
    Sums acc_;
    std::uint64_t deferred_ = 0;
    double lay_critical_s_ = 0.0, lay_thread_s_ = 0.0;
    // stamp_all: the running sums of each strip's thread (their blocks of void runs being
    // filled kept from call to call; see Sums::add_keeping_runs and tallied_record)
    std::vector<Sums> parts_;
    std::vector<Window> windows_{1};
    std::vector<MapFrame> frames_{1};
    std::vector<std::vector<double>> padded_;           // pad_maps: by library entry
    const splats::SplatLibrary* padded_for_ = nullptr;  // the library padded_ holds
    std::vector<Laid> laid_;        // tiled record: per splat laid, see Laid
    std::uint32_t next_index_ = 0;  // splats laid so far
    std::uint32_t tiles_x_ = 0;     // tiled record: tiles along x
    int tile_shift_ = 0;            // tiled record: bits of a cell index inside a tile
};

}  // namespace spsim::deposit
