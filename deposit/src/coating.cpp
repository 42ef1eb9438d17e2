#include "spsim/deposit/coating.hpp"

#include <omp.h>
#if defined(__GNUC__) && defined(__x86_64__)
// (GCC 12 warns of its own _mm512_undefined_pd, inlined into padded_rows_avx512, as maybe
// uninitialized: a false alarm, silenced where the header defines it)
#if !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <immintrin.h>
#if !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#define SPSIM_DEPOSIT_AVX2 1
#else
#define SPSIM_DEPOSIT_AVX2 0
#endif
#if defined(__linux__)
#include <sys/mman.h>
#endif
#if defined(__GLIBCXX__) && defined(_OPENMP)
#include <parallel/algorithm>
#endif

#include <algorithm>
#include <cmath>
#include <exception>
#include <iterator>
#include <limits>
#include <memory>

#include "spsim/core/config.hpp"
#include "spsim/core/errors.hpp"
#include "spsim/core/materials.hpp"
#include "spsim/core/splats.hpp"

namespace spsim::deposit {

const BridgingRule& BridgingRule::standard() {
    static const BridgingRule rule = [] {
        using config::Bounds;
        const auto doc =
            config::Document::load_file((data_dir() / "deposit" / "bridging.toml").string());
        const config::Table t = doc.root().table("rule", "");
        BridgingRule r;
        r.critical_step_ratio =
            t.required_number("critical_step_ratio", Bounds::nonnegative(), "1", "");
        r.critical_step = t.required_number("critical_step", Bounds::nonnegative(), "m", "");
        r.bridge_slope = t.required_number("bridge_slope", Bounds::positive(), "1", "");
        return r;
    }();
    return rule;
}

BridgingRule BridgingRule::read(const config::Table& t) {
    using config::Bounds;
    BridgingRule r = standard();
    r.critical_step_ratio =
        t.number("critical_step_ratio", r.critical_step_ratio, Bounds::nonnegative(), "1",
                 "a splat follows surface drops up to critical_step_ratio x its thickness "
                 "(+ critical_step); documented rule, to be calibrated from SPH step runs");
    r.critical_step = t.number("critical_step", r.critical_step, Bounds::nonnegative(), "m",
                               "absolute part of the critical drop a splat still follows");
    r.bridge_slope = t.number("bridge_slope", r.bridge_slope, Bounds::positive(), "1",
                              "beyond the critical drop the splat sheet sinks at most this much "
                              "per unit horizontal distance (bridges gaps)");
    return r;
}

namespace {
#if SPSIM_DEPOSIT_AVX2
// The CPU runs AVX2 (x86-64 builds target the baseline ISA; the AVX2 copies of gather, map_tau
// and lay_footprint, and their kernels, are chosen at run time).
bool have_avx2() {
    static const bool yes = __builtin_cpu_supports("avx2");
    return yes;
}
// And AVX-512 (F and VL): the map sampling eight lanes wide (padded_rows_avx512).
bool have_avx512() {
    static const bool yes = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl");
    return yes;
}
#endif

// Sort in place on the OpenMP threads (libstdc++'s parallel mode; else std::sort): for the
// largest arrays of summarize_record, where an extra copy would raise the peak memory.
template <class It, class Less>
void sort_in_place(It begin, It end, Less less) {
#if defined(__GLIBCXX__) && defined(_OPENMP)
    __gnu_parallel::sort(begin, end, less, __gnu_parallel::balanced_quicksort_tag());
#else
    std::sort(begin, end, less);
#endif
}

// Room for n elements in v, in transparent huge pages where the system gives them on request
// (Linux, THP "madvise"): the per-cell arrays are laid in rows ~10^4 cells apart, so a splat
// touches a page per row and array, and with 4 KiB pages most of those touches miss the TLB.
// Asked before the pages are first touched (assign after this does not reallocate). With
// `prefault` (outside a parallel region), the pages are then first touched on the threads, a
// byte a 4 KiB page: the page faults, and the kernel's zeroing of each (huge) page, in
// parallel instead of in the serial assign or resize that fills the array next.
template <class V>
void reserve_huge(V& v, std::size_t n, bool prefault = true) {
    v.reserve(n);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    constexpr std::uintptr_t kHuge = std::uintptr_t{1} << 21;
    const std::size_t bytes = n * sizeof(typename V::value_type);
    if (bytes < 4 * kHuge) return;
    const auto p = reinterpret_cast<std::uintptr_t>(v.data());
    const std::uintptr_t lo = (p + kHuge - 1) & ~(kHuge - 1), hi = (p + bytes) & ~(kHuge - 1);
    if (hi > lo) (void)madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);  // a hint
    if (prefault && !omp_in_parallel()) {
        constexpr std::size_t kPage = 4096;
        volatile unsigned char* b = reinterpret_cast<unsigned char*>(v.data());
        const std::ptrdiff_t pages = static_cast<std::ptrdiff_t>((bytes + kPage - 1) / kPage);
#pragma omp parallel for schedule(static)
        for (std::ptrdiff_t k = 0; k < pages; ++k) b[static_cast<std::size_t>(k) * kPage] = 0;
    }
#else
    (void)prefault;
#endif
}

// Void runs sorted by column, then first voxel: the runs of a column are disjoint, so the keys
// are unique and this is the order any sort gives. LSD radix sort of the key (column,
// k0 - min k0) in passes of at most 12 bits on the threads, each thread counting and then
// moving its own contiguous part in order (so each pass is stable), through a second array of
// the runs' size (12 bytes a run: as much as the union-find of pores_of_runs adds next, parent
// and size, so the stage's peak is not raised).
void sort_runs(std::vector<VoidRun>& v, int threads) {
    const std::size_t n = v.size();
    auto less = [](const VoidRun& a, const VoidRun& b) {
        return a.column != b.column ? a.column < b.column : a.k0 < b.k0;
    };
    if (n < (std::size_t{1} << 16)) {
        std::sort(v.begin(), v.end(), less);
        return;
    }
    std::uint32_t cmax = 0;
    std::int32_t kmin = std::numeric_limits<std::int32_t>::max(),
                 kmax = std::numeric_limits<std::int32_t>::min();
    const std::ptrdiff_t m = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for num_threads(threads) reduction(max : cmax, kmax) reduction(min : kmin)
    for (std::ptrdiff_t i = 0; i < m; ++i) {
        cmax = std::max(cmax, v[i].column);
        kmin = std::min(kmin, v[i].k0);
        kmax = std::max(kmax, v[i].k0);
    }
    auto bits = [](std::uint64_t x) {
        int b = 0;
        while (b < 64 && (x >> b) != 0) ++b;
        return b;
    };
    const int kbits = bits(static_cast<std::uint64_t>(static_cast<std::int64_t>(kmax) - kmin));
    const int total = kbits + bits(cmax);  // <= 64
    const std::int64_t k_lo = kmin;
    auto key = [kbits, k_lo](const VoidRun& r) {
        return (static_cast<std::uint64_t>(r.column) << kbits) |
               static_cast<std::uint64_t>(static_cast<std::int64_t>(r.k0) - k_lo);
    };
    const int passes = std::max(1, (total + 11) / 12);
    const int width = (total + passes - 1) / passes;
    const std::size_t radix = std::size_t{1} << width;
    const std::uint64_t mask = radix - 1;
    const int nt = std::max(1, threads);
    std::vector<VoidRun> other;
    reserve_huge(other, n);
    other.resize(n);
    std::vector<std::size_t> count(static_cast<std::size_t>(nt) * radix);
    VoidRun* src = v.data();
    VoidRun* dst = other.data();
    for (int p = 0; p < passes; ++p) {
        const int shift = p * width;
#pragma omp parallel num_threads(nt)
        {
            const int me = omp_get_thread_num(), team = omp_get_num_threads();
            const std::size_t b = n * me / team, e = n * (me + 1) / team;
            std::size_t* c = &count[static_cast<std::size_t>(me) * radix];
            std::fill(c, c + radix, 0);
            for (std::size_t i = b; i < e; ++i) ++c[(key(src[i]) >> shift) & mask];
#pragma omp barrier
#pragma omp single
            {
                std::size_t sum = 0;  // digit by digit, thread by thread: stable
                for (std::size_t d = 0; d < radix; ++d)
                    for (int t = 0; t < team; ++t) {
                        std::size_t& x = count[static_cast<std::size_t>(t) * radix + d];
                        const std::size_t here = x;
                        x = sum;
                        sum += here;
                    }
            }
            for (std::size_t i = b; i < e; ++i) dst[c[(key(src[i]) >> shift) & mask]++] = src[i];
        }
        std::swap(src, dst);
    }
    if (src != v.data()) v.swap(other);
}

// CPU time of the calling thread [s] (for the critical path of stamp_all).
double thread_cpu_seconds() {
#if defined(CLOCK_THREAD_CPUTIME_ID)
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
#else
    return static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
#endif
}

inline int wrap(int i, int n) {
    const int m = i % n;
    return m < 0 ? m + n : m;
}
const double kSqrt2 = std::sqrt(2.0), kSqrt5 = std::sqrt(5.0);
// Forward half of the 5x5 chamfer mask (Borgefors 1986): offsets already visited in raster
// order, with their lengths in cells. The backward pass uses the mirrored offsets.
struct Offset {
    int di, dj;
    double len;
};
constexpr int kPad = 2;  // reach of the mask [cells]
// The same-row part of a chamfer pass along a row of n cells from e[0] in steps of `step` (+1 or
// -1; e[-step] is the cell before the first): e[c] = max(e[c], e[c - step] - drop) in order,
// the running maximum. Where a cell is not raised by the one before it (almost everywhere: it
// takes a drop of more than drop between two cells) the next one only needs the values as
// they were, so the loop runs a cheap test per cell and follows the dependent chain of
// maxima only where a raised value goes on; the values are those of the plain loop
// (run = e[c] < run - drop ? run - drop : e[c]), operation for operation.
inline void running_max(double* e, int n, std::ptrdiff_t step, double drop) {
    for (int c = 0; c < n;) {
        double* x = e + c * step;
        if (!(x[0] < x[-step] - drop)) {
            ++c;
            continue;
        }
        double run = x[-step] - drop;
        x[0] = run;
        for (++c; c < n; ++c) {
            double* y = e + c * step;
            const double u = run - drop;
            if (!(y[0] < u)) break;
            run = u;
            y[0] = run;
        }
        ++c;  // cell c was not raised (or c == n)
    }
}

const Offset kForward[] = {{-1, 0, 1.0},    {-2, -1, kSqrt5}, {-1, -1, kSqrt2}, {0, -1, 1.0},
                           {1, -1, kSqrt2}, {2, -1, kSqrt5},  {-1, -2, kSqrt5}, {1, -2, kSqrt5}};
}  // namespace

Coating::Coating(HeightField substrate, CoatingOptions options)
    : Coating(std::make_shared<const HeightField>(std::move(substrate)), options) {}

Coating::Coating(std::shared_ptr<const HeightField> substrate, CoatingOptions options)
    : sub_(std::move(substrate)),
      substrate_(*sub_),
      opt_(options),
      simd_(options.simd && simd_available()) {
    const std::size_t n = substrate_.h.size();
    surface_.nx = substrate_.nx;
    surface_.ny = substrate_.ny;
    surface_.dx = substrate_.dx;
    reserve_huge(surface_.h, n);
    surface_.h.assign(substrate_.h.begin(), substrate_.h.end());
    reserve_huge(count_, n);
    count_.assign(n, 0);
    if (opt_.track_top) {
        reserve_huge(top_, n);
        top_.assign(n, 0);
    }
    if (opt_.track_voxels && opt_.tile_cells > 0) {
        // The logged lower faces name their cell tile-major in 32 bits (summarize_record).
        const std::uint64_t ts = static_cast<std::uint64_t>(opt_.tile_cells);
        tiles_x_ = static_cast<std::uint32_t>((substrate_.nx + ts - 1) / ts);
        const std::uint64_t tiles_y = (substrate_.ny + ts - 1) / ts;
        while ((std::uint64_t{1} << tile_shift_) < ts * ts) ++tile_shift_;
        if ((tiles_x_ * tiles_y) << tile_shift_ > std::numeric_limits<std::uint32_t>::max())
            throw NumericalError("tiled voxel record", "tiles of fewer than 2^32 cells in all",
                                 "tile_cells " + std::to_string(opt_.tile_cells));
    }
    if (opt_.track_voxels && opt_.tile_cells <= 0) {
        voxels_ = std::make_unique<VoxelRecord>(substrate_.nx, substrate_.ny, substrate_.dx,
                                                opt_.voxel_height);
        voxels_->set_expected_runs(opt_.expected_runs);
    }
    if (opt_.track_voxels && opt_.tile_cells > 0 && opt_.tally) {
        if (n > std::numeric_limits<std::uint32_t>::max())
            throw NumericalError("tallied voxel record", "fewer than 2^32 columns",
                                 std::to_string(n) + " columns");
        reserve_huge(tally_, n);
        tally_.resize(n);
        const std::ptrdiff_t m = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static)
        for (std::ptrdiff_t q = 0; q < m; ++q) tally_[q] = TallyColumn{kEmpty, kNoVoid};
        inv_dz_ = 1.0 / opt_.voxel_height;
        if (opt_.cut_row >= 0 && opt_.cut_row < substrate_.ny) {
            cut_record_ =
                std::make_unique<VoxelRecord>(substrate_.nx, 1, substrate_.dx, opt_.voxel_height);
            cut_record_->set_expected_runs(opt_.expected_runs);
        }
    }
    if (std::isfinite(opt_.feature_top))
        for (double z : substrate_.h)
            gap_volume_ += std::max(0.0, opt_.feature_top - z) * substrate_.dx * substrate_.dx;
}

bool Coating::simd_available() noexcept {
#if SPSIM_DEPOSIT_AVX2
    return have_avx2();
#else
    return false;
#endif
}

double Coating::area() const noexcept {
    return static_cast<double>(substrate_.nx) * substrate_.ny * substrate_.dx * substrate_.dx;
}

double Coating::covered_fraction() const noexcept {
    return static_cast<double>(acc_.covered) / static_cast<double>(count_.size());
}

double Coating::fill_fraction() const noexcept {
    return gap_volume_ > 0 ? acc_.gap_solid / gap_volume_
                           : std::numeric_limits<double>::quiet_NaN();
}

void Coating::footprint_range(double x, double r, int& lo, int& hi) const {
    const double dx = surface_.dx;
    lo = static_cast<int>(std::ceil((x - r) / dx - 0.5));
    hi = static_cast<int>(std::floor((x + r) / dx - 0.5));
    // A splat smaller than a cell still lays its volume: on the cell under its centre.
    if (hi < lo) lo = hi = static_cast<int>(std::floor(x / dx));
}

void Coating::Sums::reserve_block(std::vector<VoidRun>& v) {
    reserve_huge(v, kRunBlock, false);  // (filled run by run: touched as filled)
}

std::uint32_t Coating::take_index() {
    const std::uint32_t k = next_index_++;
    if (tiled() && laid_.size() < next_index_) laid_.resize(next_index_);
    return k;
}

void Coating::gather(Window& w, double x, double y, double r, bool heights) const {
#if SPSIM_DEPOSIT_AVX2
    if (simd_) return gather_avx2(w, x, y, r, heights);
#endif
    gather_body(w, x, y, r, heights);
}

#if SPSIM_DEPOSIT_AVX2
__attribute__((target("avx2"))) void Coating::gather_avx2(Window& w, double x, double y, double r,
                                                          bool heights) const {
    gather_body(w, x, y, r, heights);
}
#endif

#if defined(__GNUC__)
__attribute__((always_inline))
#endif
inline void
Coating::gather_body(Window& w, double x, double y, double r, bool heights) const {
    const double dx = surface_.dx;
    int i_lo, i_hi, j_lo, j_hi;
    footprint_range(x, r, i_lo, i_hi);
    footprint_range(y, r, j_lo, j_hi);
    w.i0 = i_lo;
    w.j0 = j_lo;
    w.w = i_hi - i_lo + 1;
    w.h = j_hi - j_lo + 1;
    if (w.w > surface_.nx || w.h > surface_.ny)
        throw NumericalError("splat footprint", "smaller than the substrate patch",
                             "diameter " + config::format_number(2 * r) + " m");
    const std::size_t m = static_cast<std::size_t>(w.w) * w.h;
    if (heights) w.hl.resize(m);
    // Wrapped grid columns and rows of the window, and the squared offsets of their centres.
    w.col.resize(w.w);
    w.row.resize(w.h);
    w.rx2.resize(w.w);
    w.ry2.resize(w.h);
    w.lo.resize(w.h);
    w.hi.resize(w.h);
    for (int a = 0; a < w.w; ++a) {
        w.col[a] = wrap(i_lo + a, surface_.nx);
        const double rx = (i_lo + a + 0.5) * dx - x;
        w.rx2[a] = rx * rx;
    }
    for (int b = 0; b < w.h; ++b) {
        w.row[b] = wrap(j_lo + b, surface_.ny);
        const double ry = (j_lo + b + 0.5) * dx - y;
        w.ry2[b] = ry * ry;
    }
    // In each row the cells with rx² + ry² <= r² form one span (rx², rounded, falls and then
    // rises along the row): located from the exact half-width, then fixed by the test itself
    // (the estimate is widened by 2 cells, far beyond its rounding).
    const double r2 = r * r;
    const double* rx2 = w.rx2.data();
    bool any = false;
    for (int b = 0; b < w.h; ++b) {
        const double ry2 = w.ry2[b];
        int lo = 0, hi = 0;
        if (ry2 <= r2) {
            const double q = std::sqrt(r2 - ry2);
            lo = std::max(0, static_cast<int>(std::floor((x - q) / dx - 0.5)) - i_lo - 2);
            hi = std::min(w.w, static_cast<int>(std::floor((x + q) / dx - 0.5)) - i_lo + 3);
            while (lo < hi && !(rx2[lo] + ry2 <= r2)) ++lo;
            while (hi > lo && !(rx2[hi - 1] + ry2 <= r2)) --hi;
        }
        w.lo[b] = lo;
        w.hi[b] = std::max(lo, hi);
        any |= hi > lo;
    }
    if (!any) {
        // Smaller than a cell: the cell nearest the centre (the first in raster order).
        double best = std::numeric_limits<double>::infinity();
        int bb = 0, ba = 0;
        for (int b = 0; b < w.h; ++b)
            for (int a = 0; a < w.w; ++a) {
                const double rho2 = rx2[a] + w.ry2[b];
                if (rho2 < best) {
                    best = rho2;
                    bb = b;
                    ba = a;
                }
            }
        w.lo[bb] = ba;
        w.hi[bb] = ba + 1;
    }
    if (heights)
        for (int b = 0; b < w.h; ++b) {
            const std::size_t r0 = static_cast<std::size_t>(w.row[b]) * surface_.nx;
            const float* row = &surface_.h[r0];
            double* hl = &w.hl[static_cast<std::size_t>(b) * w.w];
            const int lo = w.lo[b], hi = w.hi[b];
            if (hi > lo && w.col[hi - 1] - w.col[lo] == hi - 1 - lo) {
                // the span does not wrap: one run of the grid row (a vectorized copy)
                const float* src = row + w.col[lo] - lo;
                for (int a = lo; a < hi; ++a) hl[a] = src[a];
            } else {
                for (int a = lo; a < hi; ++a) hl[a] = row[w.col[a]];
            }
#if defined(__GNUC__)
            // The splat counts of the span are written when it is laid: fetch them meanwhile.
            for (int a = w.lo[b]; a < w.hi[b]; a += 32) __builtin_prefetch(&count_[r0 + w.col[a]], 1);
            if (w.hi[b] > w.lo[b]) __builtin_prefetch(&count_[r0 + w.col[w.hi[b] - 1]], 1);
            if (!tally_.empty()) {  // and the tally of its columns (8 cells a cache line)
                for (int a = w.lo[b]; a < w.hi[b]; a += 8)
                    __builtin_prefetch(&tally_[r0 + w.col[a]], 1, 2);
                if (w.hi[b] > w.lo[b]) __builtin_prefetch(&tally_[r0 + w.col[w.hi[b] - 1]], 1, 2);
            }
#endif
        }
}

// Lays splats cell by cell for one stamp: the coating's arrays and options and the running sums
// held in locals for the loop (the sums added in the same order as ever, written back by
// finish()).
struct Coating::Layer {
    Coating& co;
    Sums& s;
    const std::size_t nx;
    float* const hs;
    std::uint16_t* const cnt;
    std::int32_t* const tops;
    const double a, ftop;
    const bool gaps, log_bottoms, tally;
    const std::int32_t arrival;
    const std::uint32_t index;
    double solid, gap_void, gap_solid, voids = 0.0;
    std::uint64_t covered, saturated;

    Layer(Coating& c, Sums& sums, std::int32_t arr, std::uint32_t idx)
        : co(c),
          s(sums),
          nx(static_cast<std::size_t>(c.surface_.nx)),
          hs(c.surface_.h.data()),
          cnt(c.count_.data()),
          tops(c.opt_.track_top ? c.top_.data() : nullptr),
          a(c.surface_.dx * c.surface_.dx),
          ftop(c.opt_.feature_top),
          gaps(std::isfinite(c.opt_.feature_top)),
          log_bottoms(c.tiled()),
          tally(!c.tally_.empty()),
          arrival(arr),
          index(idx),
          solid(sums.solid),
          gap_void(sums.gap_void),
          gap_solid(sums.gap_solid),
          covered(sums.covered),
          saturated(sums.saturated) {}

    // Lays `thickness` [m] on cell (i, j), whose surface was h, from `bottom_in` up, both
    // rounded to the stored precision.
#if defined(__GNUC__)
    __attribute__((always_inline))
#endif
    inline void
    cell(int i, int j, double h, double bottom_in, double thickness) {
        const std::size_t cell = static_cast<std::size_t>(j) * nx + static_cast<std::size_t>(i);
        // Faces rounded to the stored precision first, so the sums, the record and the stored
        // surface agree exactly (and the tiled replay, which rounds alike, rebuilds the same
        // record).
        const float bottom_f = static_cast<float>(bottom_in);
        const double bottom = bottom_f;
        const float top_f = static_cast<float>(bottom + thickness);
        const double top_z = top_f;
        // The tiled record replays this splat with the surface it finds: it needs the lower
        // face wherever that is not the surface (voids, and a sphere's lowest cell by rounding).
        if (log_bottoms && bottom != h) {
            const std::uint32_t ts = static_cast<std::uint32_t>(co.opt_.tile_cells);
            const std::uint32_t ui = static_cast<std::uint32_t>(i),
                                uj = static_cast<std::uint32_t>(j);
            const std::uint32_t tile = (uj / ts) * co.tiles_x_ + ui / ts;
            s.bottoms.push_back(
                {index, (tile << co.tile_shift_) | ((uj % ts) * ts + ui % ts), bottom_f});
        }
        if (tally) {
            co.tally_cell(s, cell, h, bottom, top_z);
            if (co.cut_record_ && j == co.opt_.cut_row) {
                if (bottom > h) co.cut_record_->add_void(i, 0, h, bottom);
                co.cut_record_->add_solid(i, 0, bottom, top_z, arrival);
            }
        }
        if (bottom > h) {
            voids += (bottom - h) * a;
            if (co.voxels_) co.voxels_->add_void(i, j, h, bottom);
            if (gaps && h < ftop) gap_void += (std::min(bottom, ftop) - h) * a;
        }
        // The solid counted is the thickness laid, before the top face is rounded: the sum
        // holds the splat volumes exactly; the stored surface differs from it by < 2^-24 of
        // the height.
        solid += thickness * a;
        if (gaps && bottom < ftop) gap_solid += (std::min(bottom + thickness, ftop) - bottom) * a;
        if (co.voxels_) co.voxels_->add_solid(i, j, bottom, top_z, arrival);
        hs[cell] = top_f;
        std::uint16_t& n = cnt[cell];
        if (n == 0) ++covered;
        if (n < kCountMax)
            ++n;
        else
            ++saturated;
        if (tops) tops[cell] = arrival;
    }
    // The sums back into s; returns the void volume laid [m^3].
    double finish() {
        s.solid = solid;
        s.gap_void = gap_void;
        s.gap_solid = gap_solid;
        s.covered = covered;
        s.saturated = saturated;
        return voids;
    }
};

// As the tile Tally of summarize_record and VoxelRecord::add_run count and merge runs: the
// runs of a column follow each other from the substrate up (each starts at or below the top
// of the last), so a run adds the voxels from the column's top to its end, two void runs in a
// row are one, and a void run closes when a solid run lands on it.
inline void Coating::tally_cell(Sums& s, std::size_t cell, double h, double bottom, double top_z) {
    // voxel_range of the void [h, bottom) and of the solid [bottom, top_z)
    auto voxel = [this](double z) { return static_cast<int>(std::ceil(z * inv_dz_ - 0.5)); };
    const int kt = voxel(top_z);
    TallyColumn& col = tally_[cell];
    // A column's top never lies below the voxel of its surface h (each run ends at or below
    // it, and the surface only rises), so a solid laid on the surface (bottom <= h) of a
    // column with runs starts at or below its top: run() then takes the top, not kb, which
    // need not be found (the voxel boundaries are the costliest part of the tally).
    if (bottom <= h && col.top != kEmpty) {
        if (kt <= col.top) return;
        s.solid_voxels += static_cast<std::uint64_t>(kt - col.top);
        if (col.void0 != kNoVoid) {
            s.add_run({static_cast<std::uint32_t>(cell), col.void0, col.top});
            col.void0 = kNoVoid;
        }
        col.top = kt;
        return;
    }
    const int kh = voxel(h), kb = voxel(bottom);
    auto run = [&](int k0, int k1, bool is_void) {
        std::int32_t& top = col.top;
        std::int32_t& void0 = col.void0;
        if (top == kEmpty) {
            if (k1 <= k0) return;
            (is_void ? s.void_voxels : s.solid_voxels) += static_cast<std::uint64_t>(k1 - k0);
            if (is_void) void0 = k0;
            top = k1;
            return;
        }
        if (k1 <= std::max(k0, top)) return;
        (is_void ? s.void_voxels : s.solid_voxels) += static_cast<std::uint64_t>(k1 - top);
        if (is_void) {
            if (void0 == kNoVoid) void0 = top;
        } else if (void0 != kNoVoid) {
            s.add_run({static_cast<std::uint32_t>(cell), void0, top});
            void0 = kNoVoid;
        }
        top = k1;
    };
    if (bottom > h) run(kh, kb, true);
    run(kb, kt, false);
}

StampResult Coating::stamp_disc(double x, double y, double diameter, double volume,
                                std::int32_t arrival) {
    Placement p{x, y, diameter, volume, arrival, false};
    return disc(windows_[0], acc_, p, take_index());
}

StampResult Coating::stamp_sphere(double x, double y, double diameter, double volume,
                                  std::int32_t arrival) {
    Placement p{x, y, diameter, volume, arrival, true};
    return sphere(windows_[0], acc_, p, take_index());
}

StampResult Coating::stamp_map(double x, double y, double diameter, double volume, double angle,
                               const splats::Blend& blend, const splats::SplatLookup& lookup,
                               std::int32_t arrival) {
    std::vector<std::uint32_t> entries;
    std::vector<double> weights;
    for (const auto& [k, wt] : blend.weights) {
        entries.push_back(static_cast<std::uint32_t>(k));
        weights.push_back(wt);
    }
    Placement p{x, y, diameter, volume, arrival, false};
    p.blend_count = static_cast<std::uint32_t>(entries.size());
    p.angle = angle;
    p.reach = map_reach(lookup, entries.data(), entries.size(), diameter);
    pad_maps(lookup);
    return map(windows_[0], acc_, p, lookup, entries.data(), weights.data(), take_index());
}

double Coating::map_reach(const splats::SplatLookup& lookup, const std::uint32_t* entries,
                          std::size_t count, double diameter) {
    double r = 0;
    for (std::size_t q = 0; q < count; ++q) r = std::max(r, lookup.support_radius(entries[q]));
    return r * diameter;
}

StampResult Coating::disc(Window& w, Sums& sums, const Placement& p, std::uint32_t index) {
    gather(w, p.x, p.y, 0.5 * p.diameter);
    int cells = 0;
    for (int b = 0; b < w.h; ++b) cells += w.hi[b] - w.lo[b];
    const double a = surface_.dx * surface_.dx;
    const double t = p.volume / (cells * a);  // volume-conserving thickness on the grid
    log_laid(index, Laid{t, -1, 1});
    return lay_footprint(w, sums, t, false, p.arrival, index);
}

void Coating::pad_maps(const splats::SplatLookup& lookup) {
    const splats::SplatLibrary& lib = lookup.library();
    if (!opt_.padded_maps) return;
    if (padded_for_ == &lib && padded_.size() == lib.entries.size()) return;
    padded_.assign(lib.entries.size(), {});
    for (std::size_t k = 0; k < lib.entries.size(); ++k) {
        const splats::ThicknessMap& mp = lib.entries[k].outcome.map;
        if (mp.nx <= 0 || mp.ny <= 1 || mp.cell <= 0 ||
            mp.thickness.size() != static_cast<std::size_t>(mp.nx) * mp.ny)
            continue;  // (no map, or a 2D profile: as before)
        const std::size_t px = static_cast<std::size_t>(mp.nx) + 2;
        std::vector<double>& v = padded_[k];
        v.assign(px * (static_cast<std::size_t>(mp.ny) + 2), 0.0);
        for (int j = 0; j < mp.ny; ++j)
            for (int i = 0; i < mp.nx; ++i)
                v[(j + 1) * px + i + 1] = mp.thickness[static_cast<std::size_t>(j) * mp.nx + i];
    }
    padded_for_ = &lib;
}

void Coating::map_frame(MapFrame& f, const Placement& p, const splats::SplatLookup& lookup,
                        const std::uint32_t* entries, const double* weights) const {
    const splats::SplatLibrary& lib = lookup.library();
    f.x = p.x;
    f.y = p.y;
    f.diameter = p.diameter;
    f.c = std::cos(p.angle);
    f.s = std::sin(p.angle);
    f.src.resize(p.blend_count);
    // Each map's index scale 1 / (d cell) and centring offset, once per splat.
    for (std::size_t q = 0; q < p.blend_count; ++q) {
        const splats::ThicknessMap& mp = lib.entries[entries[q]].outcome.map;
        const bool ok = mp.nx > 0 && mp.ny > 0 && mp.cell > 0;
        f.src[q] = {mp.thickness.data(), ok ? mp.nx : 0,
                    ok ? mp.ny : 0,      ok ? 1.0 / (p.diameter * mp.cell) : 0.0,
                    0.5 * mp.nx,         0.5 * mp.ny,
                    weights[q],          ok && mp.ny == 1 ? &mp : nullptr,
                    0.0,                 0.0};
        // reciprocal index steps along a window row (map_span; 0 where about 0)
        const double su = f.c * surface_.dx * f.src[q].inv, sv = -f.s * surface_.dx * f.src[q].inv;
        f.src[q].ru = std::abs(su) < 1e-9 ? 0.0 : 1.0 / su;
        f.src[q].rv = std::abs(sv) < 1e-9 ? 0.0 : 1.0 / sv;
        if (padded_for_ == &lib && entries[q] < padded_.size() && ok && !f.src[q].revolved &&
            !padded_[entries[q]].empty())
            f.src[q].pad = padded_[entries[q]].data();
    }
}

namespace {
#if SPSIM_DEPOSIT_AVX2
// add_map_row (below) for a in [s0, s1) as far as whole groups of four go; returns the first
// column left. Operation for operation the scalar loop's (see fused_rows_avx2).
template <class Source>
__attribute__((target("avx2"))) int add_map_row_avx2(const Source& e, double* t, double gu0,
                                                     double gv0, double du, double dv, int s0,
                                                     int s1) {
    const __m256d vgu0 = _mm256_set1_pd(gu0), vgv0 = _mm256_set1_pd(gv0);
    const __m256d vdu = _mm256_set1_pd(du), vdv = _mm256_set1_pd(dv);
    const __m256d inv = _mm256_set1_pd(e.inv), hx = _mm256_set1_pd(e.hx), hy = _mm256_set1_pd(e.hy),
                  wq = _mm256_set1_pd(e.weight);
    const __m128i lane = _mm_setr_epi32(0, 1, 2, 3), enx = _mm_set1_epi32(e.nx);
    const __m256d all = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));  // gather every lane
    int a = s0;
    for (; a + 4 <= s1; a += 4) {
        const __m256d va = _mm256_cvtepi32_pd(_mm_add_epi32(_mm_set1_epi32(a), lane));
        const __m256d gu = _mm256_add_pd(vgu0, _mm256_mul_pd(va, vdu));
        const __m256d gv = _mm256_add_pd(vgv0, _mm256_mul_pd(va, vdv));
        const __m256d fi = _mm256_add_pd(_mm256_mul_pd(gu, inv), hx);
        const __m256d fj = _mm256_add_pd(_mm256_mul_pd(gv, inv), hy);
        const __m128i idx =
            _mm_add_epi32(_mm_mullo_epi32(_mm256_cvttpd_epi32(fj), enx), _mm256_cvttpd_epi32(fi));
        const __m256d v = _mm256_mask_i32gather_pd(_mm256_setzero_pd(), e.t, idx, all, 8);
        _mm256_storeu_pd(t + a, _mm256_add_pd(_mm256_loadu_pd(t + a), _mm256_mul_pd(wq, v)));
    }
    return a;
}
#endif

// Window columns [s0, s1) of [lo, hi) whose centres lie inside the rectangle of map e, in a row
// whose rotated coordinates are (gu0, gv0) + a (du, dv) [m]. The map indices, rounded, are
// monotone along the row, so these cells are one span: located from the exact bounds and then
// fixed by the test itself (the estimate is widened by 2 cells, far beyond its rounding).
template <class Source>
inline void map_span(const Source& e, double gu0, double gv0, double du, double dv, int lo, int hi,
                     int& s0, int& s1) {
    auto inside = [&](int a) {
        const double fi = (gu0 + a * du) * e.inv + e.hx, fj = (gv0 + a * dv) * e.inv + e.hy;
        return fi >= 0 && fj >= 0 && fi < e.nx && fj < e.ny;
    };
    double alo = lo, ahi = hi;
    bool none = false;
    // f(a) = f0 + a step along each axis, 0 <= f < n; r = 1 / step (0: step about 0)
    auto bound = [&](double f0, double r, int n) {
        if (r == 0) {
            if (!(f0 >= -1 && f0 <= n + 1)) none = true;  // far outside all along the row
            return;
        }
        double p = -f0 * r, q = (n - f0) * r;
        if (p > q) std::swap(p, q);
        alo = std::max(alo, p);
        ahi = std::min(ahi, q);
    };
    bound(gu0 * e.inv + e.hx, e.ru, e.nx);
    bound(gv0 * e.inv + e.hy, e.rv, e.ny);
    s0 = s1 = lo;
    if (none || ahi < alo - 4) return;
    // (truncation instead of floor / ceil: within the widening)
    s0 = std::max(lo, static_cast<int>(alo) - 3);
    s1 = std::min(hi, static_cast<int>(ahi) + 4);
    while (s0 < s1 && !inside(s0)) ++s0;
    while (s1 > s0 && !inside(s1 - 1)) --s1;
}

// t[a] += weight x the value of map e at the centre of window column a, for a in [s0, s1)
// (all inside the map).
template <class Source>
void add_map_row(const Source& e, double* t, double gu0, double gv0, double du, double dv,
                 int s0, int s1) {
    const double* tm = e.t;
    const double wq = e.weight, inv = e.inv, hx = e.hx, hy = e.hy;
    const std::size_t enx = static_cast<std::size_t>(e.nx);
    for (int a = s0; a < s1; ++a) {
        const double gu = gu0 + a * du, gv = gv0 + a * dv;  // [m]
        const double fi = gu * inv + hx, fj = gv * inv + hy;
        // (truncation of 0 <= f < n: the cell holding it, as a size_t cast would)
        t[a] += wq * tm[static_cast<std::size_t>(static_cast<int>(fj)) * enx +
                        static_cast<std::size_t>(static_cast<int>(fi))];
    }
}
}  // namespace

#if SPSIM_DEPOSIT_AVX2
namespace {

// The fused loop of map_tau (t[a] = Σ_q weight_q x map_q at the centre of column a, the maps
// in order) four columns at a time, for a in [cs, ce) as far as whole groups of four go;
// returns the first column left. Operation for operation the scalar loop's (products and
// sums in the same order, truncation to the map cell, IEEE double lanes; no fused
// multiply-add, which target "avx2" does not enable), so the values are the same bits.
template <class Source>
__attribute__((target("avx2"))) int fused_rows_avx2(const Source* e, std::size_t nsrc, double* t,
                                                    double gu0, double gv0, double du, double dv,
                                                    int cs, int ce) {
    const __m256d vgu0 = _mm256_set1_pd(gu0), vgv0 = _mm256_set1_pd(gv0);
    const __m256d vdu = _mm256_set1_pd(du), vdv = _mm256_set1_pd(dv);
    const __m128i lane = _mm_setr_epi32(0, 1, 2, 3);
    const __m256d all = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));  // gather every lane
    int a = cs;
    for (; a + 4 <= ce; a += 4) {
        const __m256d va = _mm256_cvtepi32_pd(_mm_add_epi32(_mm_set1_epi32(a), lane));
        const __m256d gu = _mm256_add_pd(vgu0, _mm256_mul_pd(va, vdu));
        const __m256d gv = _mm256_add_pd(vgv0, _mm256_mul_pd(va, vdv));
        __m256d tau = _mm256_setzero_pd();
        for (std::size_t q = 0; q < nsrc; ++q) {
            const __m256d inv = _mm256_set1_pd(e[q].inv);
            const __m256d fi = _mm256_add_pd(_mm256_mul_pd(gu, inv), _mm256_set1_pd(e[q].hx));
            const __m256d fj = _mm256_add_pd(_mm256_mul_pd(gv, inv), _mm256_set1_pd(e[q].hy));
            const __m128i idx =
                _mm_add_epi32(_mm_mullo_epi32(_mm256_cvttpd_epi32(fj), _mm_set1_epi32(e[q].nx)),
                              _mm256_cvttpd_epi32(fi));
            const __m256d v = _mm256_mask_i32gather_pd(_mm256_setzero_pd(), e[q].t, idx, all, 8);
            tau = _mm256_add_pd(tau, _mm256_mul_pd(_mm256_set1_pd(e[q].weight), v));
        }
        _mm256_storeu_pd(t + a, tau);
    }
    return a;
}

// The padded loop of map_tau (t[a] = Σ_q weight_q x padded map_q at the centre of column a,
// the maps in order, each index clamped to the map's zero border) four columns at a time, for
// a in [cs, ce) as far as whole groups of four go; returns the first column left. Operation
// for operation the scalar loop's, so the same bits.
template <class Source>
__attribute__((target("avx2"))) int padded_rows_avx2(const Source* e, std::size_t nsrc, double* t,
                                                     double gu0, double gv0, double du, double dv,
                                                     int cs, int ce) {
    const __m256d vgu0 = _mm256_set1_pd(gu0), vgv0 = _mm256_set1_pd(gv0);
    const __m256d vdu = _mm256_set1_pd(du), vdv = _mm256_set1_pd(dv);
    const __m256d border = _mm256_set1_pd(-1.0), vone = _mm256_set1_pd(1.0);
    const __m128i lane = _mm_setr_epi32(0, 1, 2, 3);
    const __m256d all = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));  // gather every lane
    int a = cs;
    for (; a + 4 <= ce; a += 4) {
        const __m256d va = _mm256_cvtepi32_pd(_mm_add_epi32(_mm_set1_epi32(a), lane));
        const __m256d gu = _mm256_add_pd(vgu0, _mm256_mul_pd(va, vdu));
        const __m256d gv = _mm256_add_pd(vgv0, _mm256_mul_pd(va, vdv));
        __m256d tau = _mm256_setzero_pd();
        for (std::size_t q = 0; q < nsrc; ++q) {
            const __m256d inv = _mm256_set1_pd(e[q].inv);
            const __m256d fi = _mm256_add_pd(_mm256_mul_pd(gu, inv), _mm256_set1_pd(e[q].hx));
            const __m256d fj = _mm256_add_pd(_mm256_mul_pd(gv, inv), _mm256_set1_pd(e[q].hy));
            const __m256d ci = _mm256_min_pd(_mm256_max_pd(_mm256_floor_pd(fi), border),
                                             _mm256_set1_pd(static_cast<double>(e[q].nx)));
            const __m256d cj = _mm256_min_pd(_mm256_max_pd(_mm256_floor_pd(fj), border),
                                             _mm256_set1_pd(static_cast<double>(e[q].ny)));
            // (cj + 1)(nx + 2) + ci + 1 in doubles: small integers, exact
            const __m128i idx = _mm256_cvttpd_epi32(_mm256_add_pd(
                _mm256_mul_pd(_mm256_add_pd(cj, vone), _mm256_set1_pd(e[q].nx + 2.0)),
                _mm256_add_pd(ci, vone)));
            const __m256d v = _mm256_mask_i32gather_pd(_mm256_setzero_pd(), e[q].pad, idx, all, 8);
            tau = _mm256_add_pd(tau, _mm256_mul_pd(_mm256_set1_pd(e[q].weight), v));
        }
        _mm256_storeu_pd(t + a, tau);
    }
    return a;
}

// padded_rows_avx2 eight columns at a time, on a CPU with AVX-512 (have_avx512: the same
// operations in each lane, so the same bits).
template <class Source>
__attribute__((target("avx512f,avx512vl"))) int padded_rows_avx512(const Source* e,
                                                                   std::size_t nsrc, double* t,
                                                                   double gu0, double gv0,
                                                                   double du, double dv, int cs,
                                                                   int ce) {
    const __m512d vgu0 = _mm512_set1_pd(gu0), vgv0 = _mm512_set1_pd(gv0);
    const __m512d vdu = _mm512_set1_pd(du), vdv = _mm512_set1_pd(dv);
    const __m512d border = _mm512_set1_pd(-1.0), vone = _mm512_set1_pd(1.0);
    const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    int a = cs;
    for (; a + 8 <= ce; a += 8) {
        const __m512d va = _mm512_cvtepi32_pd(_mm256_add_epi32(_mm256_set1_epi32(a), lane));
        const __m512d gu = _mm512_add_pd(vgu0, _mm512_mul_pd(va, vdu));
        const __m512d gv = _mm512_add_pd(vgv0, _mm512_mul_pd(va, vdv));
        __m512d tau = _mm512_setzero_pd();
        for (std::size_t q = 0; q < nsrc; ++q) {
            const __m512d inv = _mm512_set1_pd(e[q].inv);
            const __m512d fi = _mm512_add_pd(_mm512_mul_pd(gu, inv), _mm512_set1_pd(e[q].hx));
            const __m512d fj = _mm512_add_pd(_mm512_mul_pd(gv, inv), _mm512_set1_pd(e[q].hy));
            constexpr int kFloor = _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC;
            const __m512d ci =
                _mm512_min_pd(_mm512_max_pd(_mm512_roundscale_pd(fi, kFloor), border),
                              _mm512_set1_pd(static_cast<double>(e[q].nx)));
            const __m512d cj =
                _mm512_min_pd(_mm512_max_pd(_mm512_roundscale_pd(fj, kFloor), border),
                              _mm512_set1_pd(static_cast<double>(e[q].ny)));
            const __m256i idx = _mm512_cvttpd_epi32(_mm512_add_pd(
                _mm512_mul_pd(_mm512_add_pd(cj, vone), _mm512_set1_pd(e[q].nx + 2.0)),
                _mm512_add_pd(ci, vone)));
            const __m512d v = _mm512_i32gather_pd(idx, e[q].pad, 8);
            tau = _mm512_add_pd(tau, _mm512_mul_pd(_mm512_set1_pd(e[q].weight), v));
        }
        _mm512_storeu_pd(t + a, tau);
    }
    return a;
}

// The part of a chamfer pass along one envelope row that reads the rows already done: for
// c in [0, n) as far as whole groups of four go, e[c] = max(e[c], e[c + Sign off[k]] - drop[k]),
// k = 1..7 (see lay_footprint); returns the first column left. The same subtractions, and
// maxima (exact), as the scalar loop.
template <int Sign>
__attribute__((target("avx2"))) int chamfer_row_avx2(double* e, int n, const std::ptrdiff_t* off,
                                                     const double* drop) {
    static_assert(std::size(kForward) == 8);
    int c = 0;
    for (; c + 4 <= n; c += 4) {
        __m256d v = _mm256_loadu_pd(e + c);
        for (int k = 1; k < 8; ++k) {
            const __m256d u =
                _mm256_sub_pd(_mm256_loadu_pd(e + c + Sign * off[k]), _mm256_set1_pd(drop[k]));
            v = _mm256_max_pd(u, v);  // v < u ? u : v
        }
        _mm256_storeu_pd(e + c, v);
    }
    return c;
}

// running_max (the same-row part of a chamfer pass) along a row of n cells from e[0] in steps
// of Step: four cells at a time it tests, from the values as they are, whether any of them is
// raised by the one before it; a group with none is skipped (each of its cells keeps its value
// since the one before it kept its own), and from the first raised cell the dependent chain is
// followed one cell at a time as in running_max. The same comparisons and subtractions, so the
// same values.
template <int Step>
__attribute__((target("avx2"))) void running_max_avx2(double* e, int n, double drop) {
    const __m256d vdrop = _mm256_set1_pd(drop);
    for (int c = 0; c < n;) {
        if (c + 4 <= n) {
            // the group's cells in address order, and the cells before them in the pass
            const double* g = Step > 0 ? e + c : e - (c + 3);
            const __m256d cur = _mm256_loadu_pd(g), before = _mm256_loadu_pd(g - Step);
            const int m = _mm256_movemask_pd(
                _mm256_cmp_pd(cur, _mm256_sub_pd(before, vdrop), _CMP_LT_OQ));
            if (m == 0) {
                c += 4;
                continue;
            }
            c += Step > 0 ? __builtin_ctz(static_cast<unsigned>(m))
                          : __builtin_clz(static_cast<unsigned>(m)) - 28;
        }
        double* x = e + static_cast<std::ptrdiff_t>(c) * Step;
        if (!(x[0] < x[-Step] - drop)) {
            ++c;
            continue;
        }
        double run = x[-Step] - drop;
        x[0] = run;
        for (++c; c < n; ++c) {
            double* y = e + static_cast<std::ptrdiff_t>(c) * Step;
            const double u = run - drop;
            if (!(y[0] < u)) break;
            run = u;
            y[0] = run;
        }
        ++c;  // cell c was not raised (or c == n)
    }
}

// The lower faces of the cells [lo, hi) of an envelope row e (surface hl), written over e:
// the selection of lay_footprint's loop (see there) four cells at a time, the same operations
// in each lane (the wedge's division included), so the same values.
__attribute__((target("avx2"))) void bottoms_row_avx2(const double* hl, double* e, int lo,
                                                      int hi, double dc, double half) {
    const double q = 4 * half;
    const __m256d vdc = _mm256_set1_pd(dc), vhalf = _mm256_set1_pd(half),
                  vnhalf = _mm256_set1_pd(-half), vq = _mm256_set1_pd(q);
    int c = lo;
    for (; c + 4 <= hi; c += 4) {
        const __m256d h = _mm256_loadu_pd(hl + c), ev = _mm256_loadu_pd(e + c);
        const __m256d self = _mm256_add_pd(_mm256_sub_pd(h, vdc), vhalf);
        const __m256d g = _mm256_sub_pd(ev, h);
        const __m256d gh = _mm256_add_pd(g, vhalf);
        const __m256d wedge = _mm256_div_pd(_mm256_mul_pd(gh, gh), vq);
        const __m256d raised =
            _mm256_add_pd(h, _mm256_blendv_pd(wedge, g, _mm256_cmp_pd(g, vhalf, _CMP_GE_OQ)));
        const __m256d take = _mm256_and_pd(_mm256_cmp_pd(ev, self, _CMP_GT_OQ),
                                           _mm256_cmp_pd(g, vnhalf, _CMP_GT_OQ));
        _mm256_storeu_pd(e + c, _mm256_blendv_pd(h, raised, take));
    }
    for (; c < hi; ++c) {
        const double h = hl[c], self = h - dc + half, g = e[c] - h;
        const double wedge = (g + half) * (g + half) / q;
        const double raised = h + (g >= half ? g : wedge);
        e[c] = e[c] > self && g > -half ? raised : h;
    }
}
}  // namespace
#endif

void Coating::map_tau(Window& w, const MapFrame& f, int b0, int b1, int a0, int a1) const {
#if SPSIM_DEPOSIT_AVX2
    if (simd_) return map_tau_avx2(w, f, b0, b1, a0, a1);
#endif
    map_tau_body(w, f, b0, b1, a0, a1);
}

#if SPSIM_DEPOSIT_AVX2
__attribute__((target("avx2"))) void Coating::map_tau_avx2(Window& w, const MapFrame& f, int b0,
                                                           int b1, int a0, int a1) const {
    map_tau_body(w, f, b0, b1, a0, a1);
}
#endif

#if defined(__GNUC__)
__attribute__((always_inline))
#endif
inline void
Coating::map_tau_body(Window& w, const MapFrame& f, int b0, int b1, int a0, int a1) const {
    const double dx = surface_.dx, d = f.diameter, c = f.c, s = f.s;
    const std::size_t m = static_cast<std::size_t>(w.w) * w.h;
    if (w.t.size() < m) w.t.resize(m);
    if (w.in.size() < m) w.in.resize(m);
    // Thickness / d of the blended maps at each cell centre, in the splat's rotated frame: the
    // piecewise-constant value of the map cell holding it (as splats::sample_map). Along a
    // window row the rotated coordinates grow by (c, −s) dx per cell; map by map, the cells
    // inside its rectangle form one span of the row (map_span), so the inner loops have no
    // branch. The maps are added in the same order in every cell.
    const double rx0 = (w.i0 + 0.5) * dx - f.x, du = c * dx, dv = -s * dx;
    // Every map padded (pad_maps): each row in one loop over all the maps, outside a map its
    // zero border (the same sums: + 0 leaves them as they are).
    bool padded = !f.src.empty();
    for (const MapFrame::Source& e : f.src) padded = padded && e.pad != nullptr;
    const bool sums = w.want_sums && b0 == 0 && b1 == w.h && a0 == 0 && a1 == w.w;
    w.want_sums = w.sums = false;
    if (padded) {
        const MapFrame::Source* e = f.src.data();
        const std::size_t nsrc = f.src.size();
        // map_thickness's sums, as it makes them (row by row, in column order)
        const double inf = std::numeric_limits<double>::infinity();
        double tau_sum = 0, hmin = inf, hmax = -inf;
        int cells = 0;
#if SPSIM_DEPOSIT_AVX2
        const bool wide = simd_ && have_avx512();
#endif
        for (int b = b0; b < b1; ++b) {
            const int lo = std::max(w.lo[b], a0), hi = std::min(w.hi[b], a1);
            if (hi <= lo) continue;
            const std::size_t n0 = static_cast<std::size_t>(b) * w.w;
            double* t = &w.t[n0];
            const double ry = (w.j0 + b + 0.5) * dx - f.y;
            const double gu0 = c * rx0 + s * ry, gv0 = -s * rx0 + c * ry;  // at a = 0 [m]
            int a = lo;
#if SPSIM_DEPOSIT_AVX2
            if (simd_ && wide) a = padded_rows_avx512(e, nsrc, t, gu0, gv0, du, dv, a, hi);
            if (simd_) a = padded_rows_avx2(e, nsrc, t, gu0, gv0, du, dv, a, hi);
#endif
            for (; a < hi; ++a) {
                const double gu = gu0 + a * du, gv = gv0 + a * dv;  // [m]
                double tau = 0;
                for (std::size_t q = 0; q < nsrc; ++q) {
                    const double fi = gu * e[q].inv + e[q].hx, fj = gv * e[q].inv + e[q].hy;
                    // floor, not truncation: -1 (the border) for a centre left of the map
                    const double ci = std::min(std::max(std::floor(fi), -1.0),
                                               static_cast<double>(e[q].nx)),
                                 cj = std::min(std::max(std::floor(fj), -1.0),
                                               static_cast<double>(e[q].ny));
                    tau += e[q].weight *
                           e[q].pad[static_cast<std::size_t>(static_cast<int>(cj) + 1) *
                                        static_cast<std::size_t>(e[q].nx + 2) +
                                    static_cast<std::size_t>(static_cast<int>(ci) + 1)];
                }
                t[a] = tau;
            }
            std::uint8_t* in = &w.in[n0];
            if (sums) {
                const double* hl = &w.hl[n0];
                for (a = lo; a < hi; ++a) {
                    const bool on = t[a] > 0;
                    in[a] = on ? 1 : 0;
                    cells += on ? 1 : 0;
                    tau_sum += t[a];
                    hmin = std::min(hmin, on ? hl[a] : inf);
                    hmax = std::max(hmax, on ? hl[a] : -inf);
                }
            } else {
                for (a = lo; a < hi; ++a) in[a] = t[a] > 0 ? 1 : 0;
            }
        }
        if (sums) {
            w.sums = true;
            w.cells = cells;
            w.tau_sum = tau_sum;
            w.hmin = hmin;
            w.hmax = hmax;
        }
        return;
    }
    for (int b = b0; b < b1; ++b) {
        const int lo = std::max(w.lo[b], a0), hi = std::min(w.hi[b], a1);
        if (hi <= lo) continue;
        const std::size_t n0 = static_cast<std::size_t>(b) * w.w;
        double* t = &w.t[n0];
        for (int a = lo; a < hi; ++a) t[a] = 0.0;
        const double ry = (w.j0 + b + 0.5) * dx - f.y;
        const double gu0 = c * rx0 + s * ry, gv0 = -s * rx0 + c * ry;  // at a = 0 [m]
        // Span of each flat map on this row, then: the cells inside all of them in one loop
        // (the maps added in order in a register), the rest map by map.
        constexpr std::size_t kFused = 4;
        const std::size_t nsrc = f.src.size();
        int s0v[kFused], s1v[kFused];
        bool fuse = nsrc > 0 && nsrc <= kFused;
        int cs = lo, ce = hi;
        for (std::size_t q = 0; q < nsrc; ++q) {
            const MapFrame::Source& e = f.src[q];
            if (e.revolved) {
                fuse = false;
                continue;
            }
            int s0 = lo, s1 = lo;
            if (e.nx > 0) map_span(e, gu0, gv0, du, dv, lo, hi, s0, s1);
            if (q < kFused) {
                s0v[q] = s0;
                s1v[q] = s1;
            }
            cs = std::max(cs, s0);
            ce = std::min(ce, s1);
        }
        if (!fuse || ce <= cs) cs = ce = lo;  // nothing fused
        for (std::size_t q = 0; q < nsrc; ++q) {
            const MapFrame::Source& e = f.src[q];
            if (e.revolved) {
                for (int a = lo; a < hi; ++a) {
                    const double gu = gu0 + a * du, gv = gv0 + a * dv;
                    t[a] += e.weight * splats::sample_map(*e.revolved, gu / d, gv / d);
                }
                continue;
            }
            int s0 = lo, s1 = lo;
            if (q < kFused)
                s0 = s0v[q], s1 = s1v[q];
            else if (e.nx > 0)
                map_span(e, gu0, gv0, du, dv, lo, hi, s0, s1);
            // [s0, s1) without the fused cells [cs, ce)
            int r0 = s0, r1 = std::max(s0, ce);
#if SPSIM_DEPOSIT_AVX2
            if (simd_) {
                r0 = add_map_row_avx2(e, t, gu0, gv0, du, dv, r0, std::min(s1, cs));
                r1 = add_map_row_avx2(e, t, gu0, gv0, du, dv, r1, s1);
            }
#endif
            add_map_row(e, t, gu0, gv0, du, dv, r0, std::min(s1, cs));
            add_map_row(e, t, gu0, gv0, du, dv, r1, s1);
        }
        if (ce > cs) {
            const MapFrame::Source* e = f.src.data();
#if SPSIM_DEPOSIT_AVX2
            if (simd_) cs = fused_rows_avx2(e, nsrc, t, gu0, gv0, du, dv, cs, ce);
#endif
            for (int a = cs; a < ce; ++a) {
                const double gu = gu0 + a * du, gv = gv0 + a * dv;  // [m]
                double tau = 0;
                for (std::size_t q = 0; q < nsrc; ++q) {
                    const double fi = gu * e[q].inv + e[q].hx, fj = gv * e[q].inv + e[q].hy;
                    tau += e[q].weight * e[q].t[static_cast<std::size_t>(static_cast<int>(fj)) *
                                                    static_cast<std::size_t>(e[q].nx) +
                                                static_cast<std::size_t>(static_cast<int>(fi))];
                }
                t[a] = tau;
            }
        }
        std::uint8_t* in = &w.in[n0];
        for (int a = lo; a < hi; ++a) in[a] = t[a] > 0 ? 1 : 0;
    }
}

double Coating::map_thickness(Window& w, const MapFrame& f, double volume, std::int32_t& single,
                              int& cells_out) const {
    w.want_sums = true;
    map_tau(w, f, 0, w.h, 0, w.w);
    double tau_sum = 0;
    int cells = 0;
    // (with the range of the surface under the cells of the map, for lay_footprint)
    double hmin = std::numeric_limits<double>::infinity(), hmax = -hmin;
    const double inf = std::numeric_limits<double>::infinity();
    const bool made = w.sums;  // by map_tau
    w.sums = false;
    if (made) {
        tau_sum = w.tau_sum;
        cells = w.cells;
        hmin = w.hmin;
        hmax = w.hmax;
    }
    for (int b = 0; b < w.h && !made; ++b) {
        const std::size_t n0 = static_cast<std::size_t>(b) * w.w;
        const double* t = &w.t[n0];
        const double* hl = &w.hl[n0];
        const std::uint8_t* in = &w.in[n0];
        for (int a = w.lo[b]; a < w.hi[b]; ++a) {
            cells += in[a];
            tau_sum += t[a];
            // (in[a] is t[a] > 0: selected without a branch)
            hmin = std::min(hmin, t[a] > 0 ? hl[a] : inf);
            hmax = std::max(hmax, t[a] > 0 ? hl[a] : -inf);
        }
    }
    w.range = cells > 0;
    w.cells = cells;
    w.hmin = hmin;
    w.hmax = hmax;
    single = -1;
    if (cells == 0) {
        // Smaller than a cell (no cell centre under the map): the volume on the nearest cell.
        std::size_t nearest = 0;
        double best = std::numeric_limits<double>::infinity();
        for (int b = 0; b < w.h; ++b)
            for (int a = 0; a < w.w; ++a)
                if (w.rx2[a] + w.ry2[b] < best) {
                    best = w.rx2[a] + w.ry2[b];
                    nearest = static_cast<std::size_t>(b) * w.w + a;
                }
        single = static_cast<std::int32_t>(nearest);
        tau_sum = 1.0;
    }
    // Volume correction: the laid thickness is the map's scaled so the grid holds exactly V.
    const double scale = volume / (tau_sum * (surface_.dx * surface_.dx));
    if (single >= 0) {
        for (int b = 0; b < w.h; ++b) w.lo[b] = w.hi[b] = 0;
        const int b = single / w.w, a = single % w.w;
        w.lo[b] = a;
        w.hi[b] = a + 1;
        w.t[single] = 1.0;  // x scale
        w.in[single] = 1;
        cells_out = 1;
        return scale;
    }
    cells_out = cells;
    return scale;
}

StampResult Coating::map(Window& w, Sums& sums, const Placement& p,
                         const splats::SplatLookup& lookup, const std::uint32_t* entries,
                         const double* weights, std::uint32_t index) {
    gather(w, p.x, p.y, p.reach);
    MapFrame& f = frames_[&w - windows_.data()];
    map_frame(f, p, lookup, entries, weights);
    std::int32_t single = -1;
    int cells = 0;
    const double scale = map_thickness(w, f, p.volume, single, cells);
    if (single >= 0) {
        // the heights of the one cell (gathered for the footprint disc, which may miss it)
        const int b = single / w.w, a = single % w.w;
        w.hl[single] = surface_.at(w.col[a], w.row[b]);
    }
    log_laid(index, Laid{scale, single, 0});
    const double a = surface_.dx * surface_.dx;
    return lay_footprint(w, sums, p.volume / (cells * a), true, p.arrival, index, scale);
}

StampResult Coating::lay_footprint(Window& w, Sums& sums, double t, bool per_cell,
                                   std::int32_t arrival, std::uint32_t index, double factor) {
#if SPSIM_DEPOSIT_AVX2
    if (simd_) return lay_footprint_avx2(w, sums, t, per_cell, arrival, index, factor);
#endif
    return lay_footprint_body(w, sums, t, per_cell, arrival, index, factor);
}

#if SPSIM_DEPOSIT_AVX2
// The body inlined and compiled for AVX2: wider envelope passes, and the voxel boundaries
// (ceil) and float roundings of the tally in single instructions (SSE4.1); no fused
// multiply-add (not enabled by target "avx2"), so the same operations and bits.
__attribute__((target("avx2"))) StampResult Coating::lay_footprint_avx2(Window& w, Sums& sums,
                                                                        double t, bool per_cell,
                                                                        std::int32_t arrival,
                                                                        std::uint32_t index,
                                                                        double factor) {
    return lay_footprint_body(w, sums, t, per_cell, arrival, index, factor);
}
#endif

#if defined(__GNUC__)
__attribute__((always_inline))
#endif
inline StampResult
Coating::lay_footprint_body(Window& w, Sums& sums, double t, bool per_cell, std::int32_t arrival,
                            std::uint32_t index, double factor) {
    double hmin = std::numeric_limits<double>::infinity(), hmax = -hmin;
    int cells = 0;
    if (per_cell && w.range) {  // found by map_thickness
        hmin = w.hmin;
        hmax = w.hmax;
        cells = w.cells;
    } else {
        for (int b = 0; b < w.h; ++b) {
            const std::size_t n0 = static_cast<std::size_t>(b) * w.w;
            for (int c = w.lo[b]; c < w.hi[b]; ++c)
                if (!per_cell || w.in[n0 + c]) {
                    ++cells;
                    hmin = std::min(hmin, w.hl[n0 + c]);
                    hmax = std::max(hmax, w.hl[n0 + c]);
                }
        }
    }
    w.range = false;
    const BridgingRule& br = opt_.bridging;
    const double dc = br.critical_step_ratio * t + br.critical_step;

    // Lower face b = max(h, slope-limited envelope of h − Δc). When the surface under the
    // footprint varies by less than Δc the envelope lies below h everywhere: skip it.
    const bool bridging = hmax - hmin > dc;
    const double half = 0.5 * br.bridge_slope * surface_.dx;
    // The envelope lives in a buffer with a border of kPad cells of −∞ around the window, so
    // the chamfer passes need no bounds checks (a −∞ neighbour never raises a cell).
    const int pw = w.w + 2 * kPad;
    if (bridging) {
        const double ninf = -std::numeric_limits<double>::infinity();
        // (each cell written once: −∞ outside the footprint and in the border)
        w.env.resize(static_cast<std::size_t>(pw) * (w.h + 2 * kPad));
        std::fill(w.env.begin(), w.env.begin() + static_cast<std::ptrdiff_t>(kPad) * pw, ninf);
        std::fill(w.env.end() - static_cast<std::ptrdiff_t>(kPad) * pw, w.env.end(), ninf);
        // A cell's surface reaches half a cell towards its neighbours, so distances are counted
        // from the cell edge: sources start s dx / 2 higher, and a cell's own value (which
        // would come out the same) never raises it.
        const double sdx = br.bridge_slope * surface_.dx;
        std::ptrdiff_t off[std::size(kForward)];
        double drop[std::size(kForward)];
        for (std::size_t k = 0; k < std::size(kForward); ++k) {
            off[k] = static_cast<std::ptrdiff_t>(kForward[k].dj) * pw + kForward[k].di;
            drop[k] = sdx * kForward[k].len;
        }
        for (int b = 0; b < w.h; ++b) {
            double* e = &w.env[static_cast<std::size_t>(b + kPad) * pw + kPad];
            const std::size_t n0 = static_cast<std::size_t>(b) * w.w;
            const int lo = w.lo[b], hi = std::max(w.lo[b], w.hi[b]);
            std::fill(e - kPad, e + lo, ninf);
            for (int c = lo; c < hi; ++c)
                e[c] = !per_cell || w.in[n0 + c] ? w.hl[n0 + c] - dc + half : ninf;
            std::fill(e + hi, e + w.w + kPad, ninf);
        }
        // Each pass: first the mask offsets in rows already done (independent along the row,
        // vectorizable), then the one in the same row as a running maximum. Maxima are exact,
        // so the order they are taken in does not change the envelope.
        // (kForward[0] is the same-row offset (-1, 0).)
        for (int b = 0; b < w.h; ++b) {  // forward raster pass
            double* e = &w.env[static_cast<std::size_t>(b + kPad) * pw + kPad];
            int c0 = 0;
#if SPSIM_DEPOSIT_AVX2
            if (simd_) c0 = chamfer_row_avx2<+1>(e, w.w, off, drop);
#endif
            for (int c = c0; c < w.w; ++c) {
                double v = e[c];
                for (std::size_t k = 1; k < std::size(kForward); ++k) {
                    const double u = e[c + off[k]] - drop[k];
                    v = v < u ? u : v;
                }
                e[c] = v;
            }
#if SPSIM_DEPOSIT_AVX2
            if (simd_) {
                running_max_avx2<+1>(e, w.w, drop[0]);
                continue;
            }
#endif
            running_max(e, w.w, 1, drop[0]);
        }
        for (int b = w.h - 1; b >= 0; --b) {  // backward raster pass (mirrored mask)
            double* e = &w.env[static_cast<std::size_t>(b + kPad) * pw + kPad];
            int c0 = 0;
#if SPSIM_DEPOSIT_AVX2
            if (simd_) c0 = chamfer_row_avx2<-1>(e, w.w, off, drop);
#endif
            for (int c = c0; c < w.w; ++c) {
                double v = e[c];
                for (std::size_t k = 1; k < std::size(kForward); ++k) {
                    const double u = e[c - off[k]] - drop[k];
                    v = v < u ? u : v;
                }
                e[c] = v;
            }
#if SPSIM_DEPOSIT_AVX2
            if (simd_) {
                running_max_avx2<-1>(e + (w.w - 1), w.w, drop[0]);
                continue;
            }
#endif
            running_max(e + (w.w - 1), w.w, -1, drop[0]);
        }
    }
    StampResult r;
    r.cells = cells;
    Layer layer(*this, sums, arrival, index);
    // AVX2: the lower faces of each row first, four cells at a time, over its envelope row
    const bool bottoms = SPSIM_DEPOSIT_AVX2 && simd_ && bridging;
    for (int b = 0; b < w.h; ++b) {
        const int j = w.row[b];
        double* e = bridging ? &w.env[static_cast<std::size_t>(b + kPad) * pw + kPad] : nullptr;
        const std::size_t n0 = static_cast<std::size_t>(b) * w.w;
#if SPSIM_DEPOSIT_AVX2
        if (bottoms) bottoms_row_avx2(&w.hl[n0], e, w.lo[b], w.hi[b], dc, half);
#endif
        for (int c = w.lo[b]; c < w.hi[b]; ++c) {
            const std::size_t n = n0 + c;
            if (per_cell && !w.in[n]) continue;
            double bottom = w.hl[n];
            if (bottoms) {
                bottom = e[c];
            } else if (bridging) {
                const double self = w.hl[n] - dc + half;
                // Sub-cell wedge: the sheet's face falls with slope s across the cell, from
                // e + s dx/2 on its source side to e − s dx/2, so the cell's mean void is
                // ∫ max(0, g + ξ) dξ / (2R) over ξ ∈ [−R, R], g = e − h, R = s dx / 2 (a
                // wedge that ends inside a cell is counted by its area, not by whether it
                // reaches the centre). Whether the envelope is raised (e > self) varies from
                // cell to cell (2/3 of them are), so both values are computed and one selected
                // (a branch there is mispredicted often).
                const double g = e[c] - w.hl[n];
                const double wedge = (g + half) * (g + half) / (4 * half);
                const double raised = w.hl[n] + (g >= half ? g : wedge);
                bottom = e[c] > self && g > -half ? raised : bottom;
            }
            layer.cell(w.col[c], j, w.hl[n], bottom, per_cell ? w.t[n] * factor : t);
        }
    }
    r.void_volume = layer.finish();
    sums.voids += r.void_volume;
    return r;
}

Coating::Laid Coating::sphere_lengths(Window& w, double rad, double volume) const {
    double chord_sum = 0;
    int cells = 0;
    for (int b = 0; b < w.h; ++b)
        for (int a = w.lo[b]; a < w.hi[b]; ++a) {
            chord_sum += 2.0 * std::sqrt(std::max(0.0, rad * rad - (w.rx2[a] + w.ry2[b])));
            ++cells;
        }
    const double a = surface_.dx * surface_.dx;
    // Column lengths 2c scaled so the grid holds exactly the sphere volume.
    const double scale = chord_sum > 0 ? volume / (chord_sum * a) : 0.0;
    const std::size_t m = static_cast<std::size_t>(w.w) * w.h;
    if (w.t.size() < m) w.t.resize(m);
    for (int b = 0; b < w.h; ++b)
        for (int q = w.lo[b]; q < w.hi[b]; ++q) {
            const double c = std::sqrt(std::max(0.0, rad * rad - (w.rx2[q] + w.ry2[b])));
            w.t[static_cast<std::size_t>(b) * w.w + q] =
                chord_sum > 0 ? 2.0 * c * scale : volume / (cells * a);
        }
    return chord_sum > 0 ? Laid{scale, -1, 0} : Laid{volume / (cells * a), -1, 1};
}

StampResult Coating::sphere(Window& w, Sums& sums, const Placement& p, std::uint32_t index) {
    const double rad = 0.5 * p.diameter;
    gather(w, p.x, p.y, rad);
    // Rest on the highest point: centre height zc = max over F of h + √(r² − ρ²).
    double zc = -std::numeric_limits<double>::infinity();
    for (int b = 0; b < w.h; ++b)
        for (int a = w.lo[b]; a < w.hi[b]; ++a)
            zc = std::max(zc, w.hl[static_cast<std::size_t>(b) * w.w + a] +
                                  std::sqrt(std::max(0.0, rad * rad - (w.rx2[a] + w.ry2[b]))));
    StampResult r;
    const Laid l = sphere_lengths(w, rad, p.volume);
    log_laid(index, l);
    Layer layer(*this, sums, p.arrival, index);
    for (int b = 0; b < w.h; ++b) {
        const int j = w.row[b];
        for (int cI = w.lo[b]; cI < w.hi[b]; ++cI) {
            const std::size_t n = static_cast<std::size_t>(b) * w.w + cI;
            const double lower = zc - std::sqrt(std::max(0.0, rad * rad - (w.rx2[cI] + w.ry2[b])));
            layer.cell(w.col[cI], j, w.hl[n], lower, w.t[n]);
            ++r.cells;
        }
    }
    r.void_volume = layer.finish();
    sums.voids += r.void_volume;
    return r;
}

void Coating::stamp_all(const std::vector<Placement>& splats, std::size_t begin, std::size_t end,
                        int threads, const LibraryBlends* blends) {
    if (tiled() && laid_.size() < end) laid_.resize(end);
    next_index_ = std::max<std::uint32_t>(next_index_, static_cast<std::uint32_t>(end));
    if (blends && blends->lookup) pad_maps(*blends->lookup);
    const int nx = surface_.nx, ny = surface_.ny;
    // Strips of at least 64 cells; one thread lays the splats of one strip.
    const int strips = std::max(1, std::min(threads, nx / 64));
    double mark = thread_cpu_seconds();
    if (strips == 1) {
        for (std::size_t k = begin; k < end; ++k)
            (void)place(windows_[0], acc_, splats[k], blends, static_cast<std::uint32_t>(k));
        const double t = thread_cpu_seconds() - mark;
        lay_critical_s_ += t;
        lay_thread_s_ += t;
        return;
    }
    if (static_cast<int>(windows_.size()) < strips) {
        windows_.resize(strips);
        frames_.resize(strips);
    }
    // The splats are taken in chunks, each laid in three phases. A: the splats inside one of
    // `strips` strips along x, the strips in parallel. B: the splats that cross a border of A
    // (or overlap an earlier B splat), in the strips shifted by half a strip, in parallel
    // (an A border lies mid-strip there). C: the rest (crossing both, or overlapping an earlier
    // C splat), one by one. A splat overlapping an earlier B or C splat goes to B or C, so each
    // cell still sees its splats in arrival order and the coating is the one laid one by one
    // (up to the rounding of the volume sums). Overlap is tested on a coarse grid of bins
    // marked by the B and C footprints. A chunk holds footprint windows of about 1/16 of the
    // patch area, so a B splat has few dependants (they stay near the A border).
    const int bin = 16;  // cells per bin side
    const int nbx = (nx + bin - 1) / bin, nby = (ny + bin - 1) / bin;
    std::vector<std::uint8_t> marked(static_cast<std::size_t>(nbx) * nby, 0);
    std::vector<std::size_t> touched;
    std::vector<int> bx, by;
    auto bins_of = [&](int lo, int hi, int n, std::vector<int>& out) {
        out.clear();
        for (int i = lo; i <= hi; ++i) {
            const int b = wrap(i, n) / bin;
            if (out.empty() || out.back() != b) out.push_back(b);
        }
    };
    const int shift = nx / (2 * strips);
    auto strip_of = [&](int ilo, int width, int offset, bool& crosses) {
        const int wl = wrap(ilo - offset, nx), wh = wl + width - 1;
        const int s = static_cast<int>(static_cast<long long>(wl) * strips / nx);
        const int s_end = static_cast<int>(static_cast<long long>(s + 1) * nx / strips);
        crosses = wh >= s_end;
        return s;
    };
    const double budget = static_cast<double>(nx) * ny / 16.0;
    std::vector<std::vector<std::size_t>> list_a(strips), list_b(strips);
    std::vector<std::size_t> list_c;
    if (static_cast<int>(parts_.size()) < strips) parts_.resize(strips);
    std::vector<Sums>& part = parts_;
    std::exception_ptr error;
    // Critical path (thread CPU): the serial parts on this thread and, per parallel phase, the
    // slowest strip.
    std::vector<double> strip_s(strips, 0.0);
    auto run_phase = [&](std::vector<std::vector<std::size_t>>& lists) {
        const double t = thread_cpu_seconds() - mark;
        lay_critical_s_ += t;
        lay_thread_s_ += t;
#pragma omp parallel for num_threads(strips) schedule(static, 1)
        for (int s = 0; s < strips; ++s) {
            const double t0 = thread_cpu_seconds();
            try {
                for (std::size_t k : lists[s])
                    (void)place(windows_[s], part[s], splats[k], blends,
                                static_cast<std::uint32_t>(k));
            } catch (...) {
#pragma omp critical
                error = std::current_exception();
            }
            strip_s[s] = thread_cpu_seconds() - t0;
        }
        lay_critical_s_ += *std::max_element(strip_s.begin(), strip_s.end());
        for (double v : strip_s) lay_thread_s_ += v;
        mark = thread_cpu_seconds();
        if (error) std::rethrow_exception(error);
        for (auto& p : part) {
            acc_.add_keeping_runs(std::move(p));
        }
    };
    for (std::size_t k0 = begin; k0 < end;) {
        for (auto& l : list_a) l.clear();
        for (auto& l : list_b) l.clear();
        list_c.clear();
        double load = 0;
        std::size_t k = k0;
        for (; k < end && load < budget; ++k) {
            const Placement& p = splats[k];
            int ilo, ihi, jlo, jhi;
            footprint_range(p.x, footprint_radius(p), ilo, ihi);
            footprint_range(p.y, footprint_radius(p), jlo, jhi);
            load += static_cast<double>(ihi - ilo + 1) * (jhi - jlo + 1);
            bins_of(ilo, ihi, nx, bx);
            bins_of(jlo, jhi, ny, by);
            std::uint8_t mark = 0;  // 1: overlaps a B splat, 2: a C splat
            if (!touched.empty())
                for (int bj : by)
                    for (int bi : bx)
                        mark = std::max(mark, marked[static_cast<std::size_t>(bj) * nbx + bi]);
            bool cross_a, cross_b;
            const int sa = strip_of(ilo, ihi - ilo + 1, 0, cross_a);
            const int sb = strip_of(ilo, ihi - ilo + 1, shift, cross_b);
            std::uint8_t phase;
            if (mark == 0 && !cross_a) {
                list_a[sa].push_back(k);
                continue;
            }
            if (mark < 2 && !cross_b) {
                list_b[sb].push_back(k);
                phase = 1;
            } else {
                list_c.push_back(k);
                phase = 2;
            }
            for (int bj : by)
                for (int bi : bx) {
                    std::uint8_t& m = marked[static_cast<std::size_t>(bj) * nbx + bi];
                    if (m == 0) touched.push_back(static_cast<std::size_t>(bj) * nbx + bi);
                    m = std::max(m, phase);
                }
        }
        run_phase(list_a);
        run_phase(list_b);
        for (std::size_t q : list_c)
            (void)place(windows_[0], acc_, splats[q], blends, static_cast<std::uint32_t>(q));
        for (const auto& l : list_b) deferred_ += l.size();
        deferred_ += list_c.size();
        for (std::size_t b : touched) marked[b] = 0;
        touched.clear();
        k0 = k;
    }
    const double t = thread_cpu_seconds() - mark;
    lay_critical_s_ += t;
    lay_thread_s_ += t;
}

namespace {
// The voxel counts and void runs of a tile's columns, tallied run by run as VoxelRecord stores
// them (add_run: a run reaches down to the top of the column; consecutive runs of one kind
// are one), without keeping the solid runs: what the tiled record needs unless it writes the
// voxels (.vdb). 12 bytes a column.
class Tally {
public:
    explicit Tally(double dz) : inv_dz_(1.0 / dz) {}
    void reset(std::size_t columns) {
        top_.assign(columns, kEmpty);
        last_.assign(columns, 0);
        void0_.assign(columns, 0);
        solid = voids = 0;
    }
    void add(std::size_t c, double z0, double z1, std::int32_t arrival, std::uint32_t column,
             std::vector<VoidRun>& out) {
        int kb, ke;
        voxel_range(z0, z1, inv_dz_, kb, ke);
        std::int32_t& top = top_[c];
        if (top == kEmpty) {
            if (ke <= kb) return;
            count(arrival, ke - kb);
            if (arrival == 0) void0_[c] = kb;
            last_[c] = arrival;
            top = ke;
            return;
        }
        const int from = std::max(kb, top);
        if (ke <= from) return;
        count(arrival, ke - top);
        if (!(last_[c] == arrival && from == top)) {
            if (last_[c] == 0) out.push_back({column, void0_[c], top});
            if (arrival == 0) void0_[c] = top;
            last_[c] = arrival;
        }
        top = ke;
    }
    // The open void run of column c (at the end of the tile).
    void close(std::size_t c, std::uint32_t column, std::vector<VoidRun>& out) const {
        if (top_[c] != kEmpty && last_[c] == 0) out.push_back({column, void0_[c], top_[c]});
    }
    [[nodiscard]] std::size_t memory_bytes() const {
        return (top_.capacity() + last_.capacity() + void0_.capacity()) * sizeof(std::int32_t);
    }
    std::uint64_t solid = 0, voids = 0;

private:
    static constexpr std::int32_t kEmpty = std::numeric_limits<std::int32_t>::min();
    void count(std::int32_t arrival, int n) {
        if (arrival == 0)
            voids += static_cast<std::uint64_t>(n);
        else
            solid += static_cast<std::uint64_t>(n);
    }
    double inv_dz_;
    std::vector<std::int32_t> top_, last_, void0_;
};

// Window index ranges [a0, a1) whose wrapped positions lie in [t0, t0 + tn) of a periodic axis
// of n cells, for a window from grid index i0 of width w (at most two pieces).
int clip_pieces(int i0, int w, int t0, int tn, int n, int (&lo)[2], int (&hi)[2]) {
    int count = 0;
    for (int shift : {-n, 0, n}) {
        const int a0 = std::max(0, t0 + shift - i0), a1 = std::min(w, t0 + shift + tn - i0);
        if (a1 > a0 && count < 2) {
            lo[count] = a0;
            hi[count] = a1;
            ++count;
        }
    }
    return count;
}
}  // namespace

void Coating::cut_range(int j, int& k_lo, int& k_hi) const {
    const double dz = opt_.voxel_height;
    double zlo = 0, zhi = 0;
    for (int i = 0; i < surface_.nx; ++i) {
        zlo = std::min(zlo, substrate_.at(i, j));
        zhi = std::max(zhi, surface_.at(i, j));
    }
    k_lo = static_cast<int>(std::floor(zlo / dz)) - 4;
    k_hi = static_cast<int>(std::ceil(zhi / dz)) + 4;
}

RecordSummary Coating::summarize_record(const std::vector<Placement>& splats, int threads,
                                        const LibraryBlends* blends, const RecordRequest& req) {
    RecordSummary out;
    if (!opt_.track_voxels) return out;
    out.present = true;
    const int nx = surface_.nx, ny = surface_.ny;
    int k_lo = 0, k_hi = -1;
    const bool want_cut = req.cut_row >= 0 && req.cut_row < ny;
    if (want_cut) cut_range(req.cut_row, k_lo, k_hi);
    if (voxels_) {  // the whole record
        out.solid_voxels = voxels_->solid_voxels();
        out.void_voxels = voxels_->void_voxels();
        out.voxel_volume = voxels_->voxel_volume();
        out.memory_bytes = voxels_->memory_bytes();
        out.pores = voxels_->pores();
        if (want_cut) out.cut = voxels_->cut(req.cut_row, k_lo, k_hi);
        if (req.vdb) req.vdb->add(*voxels_, 0, 0);
        return out;
    }
    if (opt_.tally) return tallied_record(threads, req);
    if (splats.size() != laid_.size())
        throw NumericalError("tiled voxel record", "the splats laid, in the order laid",
                             std::to_string(splats.size()) + " splats given, " +
                                 std::to_string(laid_.size()) + " laid");
    if (blends && blends->lookup) pad_maps(*blends->lookup);
    PhaseClock clock(out.phases);
    const int ts = opt_.tile_cells;
    const int ntx = (nx + ts - 1) / ts, nty = (ny + ts - 1) / ts;
    const std::size_t ntiles = static_cast<std::size_t>(ntx) * nty;
    const std::size_t tile_n = static_cast<std::size_t>(ts) * ts;
    // Splats by tile (the tiles their footprint window touches), in the order laid.
    std::vector<std::vector<std::uint32_t>> lists(ntiles);
    std::vector<int> tx, ty;
    auto tiles_of = [ts](int lo, int hi, int n, std::vector<int>& t) {
        t.clear();
        for (int i = lo; i <= hi; ++i) {
            const int q = wrap(i, n) / ts;
            if (std::find(t.begin(), t.end(), q) == t.end()) t.push_back(q);
        }
    };
    for (std::size_t k = 0; k < splats.size(); ++k) {
        int ilo, ihi, jlo, jhi;
        footprint_range(splats[k].x, footprint_radius(splats[k]), ilo, ihi);
        footprint_range(splats[k].y, footprint_radius(splats[k]), jlo, jhi);
        tiles_of(ilo, ihi, nx, tx);
        tiles_of(jlo, jhi, ny, ty);
        for (int b : ty)
            for (int a : tx)
                lists[static_cast<std::size_t>(b) * ntx + a].push_back(
                    static_cast<std::uint32_t>(k));
    }
    clock.lap("tile lists");
    // Logged lower faces by tile, then splat (their `cell` is tile << tile_shift_ | cell of
    // the tile).
    std::vector<Bottom>& bt = acc_.bottoms;
    const int shift = tile_shift_;
    sort_in_place(bt.begin(), bt.end(), [shift](const Bottom& a, const Bottom& b) {
        const std::uint32_t ta = a.cell >> shift, tb = b.cell >> shift;
        return ta != tb ? ta < tb : a.splat < b.splat;
    });
    std::vector<std::size_t> first(ntiles + 1, bt.size());
    for (std::size_t t = 0; t < ntiles; ++t)
        first[t] = static_cast<std::size_t>(
            std::lower_bound(bt.begin(), bt.end(), static_cast<std::uint32_t>(t << shift),
                             [](const Bottom& a, std::uint32_t c) { return a.cell < c; }) -
            bt.begin());
    clock.lap("sort lower faces");
    if (want_cut) {
        out.cut.nx = nx;
        out.cut.k0 = k_lo;
        out.cut.nz = std::max(0, k_hi - k_lo + 1);
        out.cut.arrival.assign(static_cast<std::size_t>(nx) * out.cut.nz, 0);
        out.cut.is_void.assign(out.cut.arrival.size(), 0);
    }
    const int nthreads = std::max(1, std::min<int>(threads, static_cast<int>(ntiles)));
    if (static_cast<int>(windows_.size()) < nthreads) {
        windows_.resize(nthreads);
        frames_.resize(nthreads);
    }
    std::vector<std::vector<VoidRun>> runs(nthreads);
    std::vector<std::uint64_t> solid(nthreads, 0), voids(nthreads, 0);
    std::vector<std::size_t> memory(nthreads, 0);
    std::exception_ptr error;
    const bool full = req.vdb != nullptr;  // the whole tile record, for the .vdb
#pragma omp parallel num_threads(nthreads)
    {
        const int me = omp_get_thread_num();
        Window& w = windows_[me];
        MapFrame& f = frames_[me];
        std::unique_ptr<VoxelRecord> rec;
        if (full) {
            rec = std::make_unique<VoxelRecord>(ts, ts, surface_.dx, opt_.voxel_height);
            rec->set_expected_runs(opt_.expected_runs);
        }
        Tally tally(opt_.voxel_height);
        VoxelRecord cut_rec(ts, 1, surface_.dx, opt_.voxel_height);  // the cut row's columns
        const float nan = std::numeric_limits<float>::quiet_NaN();
        std::vector<float> hloc(tile_n, 0.0f);
        std::vector<float> low(std::size_t{1} << shift, nan);  // lower faces of the splat
#pragma omp for schedule(dynamic, 1)
        for (std::size_t t = 0; t < ntiles; ++t) {
            try {
                const int ti0 = static_cast<int>(t % ntx) * ts,
                          tj0 = static_cast<int>(t / ntx) * ts;
                const int tw = std::min(ts, nx - ti0), th = std::min(ts, ny - tj0);
                const int cut_j = want_cut && req.cut_row >= tj0 && req.cut_row < tj0 + th
                                      ? req.cut_row - tj0
                                      : -1;
                if (full)
                    rec->clear();
                else
                    tally.reset(tile_n);
                if (cut_j >= 0) cut_rec.clear();
                for (int j = 0; j < th; ++j)
                    for (int i = 0; i < tw; ++i)
                        hloc[static_cast<std::size_t>(j) * ts + i] =
                            substrate_.at(ti0 + i, tj0 + j);
                const std::uint32_t local_mask = (std::uint32_t{1} << shift) - 1;
                std::size_t q = first[t];
                const std::size_t q_end = first[t + 1];
                std::vector<VoidRun>& vr = runs[me];
                for (std::uint32_t k : lists[t]) {
                    const Placement& p = splats[k];
                    while (q < q_end && bt[q].splat < k) ++q;
                    std::size_t q1 = q;
                    for (; q1 < q_end && bt[q1].splat == k; ++q1)
                        low[bt[q1].cell & local_mask] = bt[q1].z;
                    const Laid& l = laid_[k];
                    const bool is_map = p.blend_count > 0 && blends && blends->lookup;
                    gather(w, p.x, p.y, footprint_radius(p), false);
                    if (is_map && l.single >= 0) {
                        for (int b = 0; b < w.h; ++b) w.lo[b] = w.hi[b] = 0;
                        w.lo[l.single / w.w] = l.single % w.w;
                        w.hi[l.single / w.w] = l.single % w.w + 1;
                    }
                    int alo[2], ahi[2], blo[2], bhi[2];
                    const int na = clip_pieces(w.i0, w.w, ti0, tw, nx, alo, ahi);
                    const int nbp = clip_pieces(w.j0, w.h, tj0, th, ny, blo, bhi);
                    if (is_map && l.single < 0) map_frame(f, p, *blends->lookup,
                                                          &blends->entry[p.blend_begin],
                                                          &blends->weight[p.blend_begin]);
                    const double rad = 0.5 * p.diameter;
                    for (int pb = 0; pb < nbp; ++pb)
                        for (int pa = 0; pa < na; ++pa) {
                            if (is_map && l.single < 0)
                                map_tau(w, f, blo[pb], bhi[pb], alo[pa], ahi[pa]);
                            for (int b = blo[pb]; b < bhi[pb]; ++b) {
                                const int jl = w.row[b] - tj0;
                                const int c0 = std::max(w.lo[b], alo[pa]),
                                          c1 = std::min(w.hi[b], ahi[pa]);
                                const std::size_t n0 = static_cast<std::size_t>(b) * w.w;
                                for (int a = c0; a < c1; ++a) {
                                    double thick;
                                    if (is_map) {
                                        if (l.single >= 0) {
                                            thick = l.scale;
                                        } else {
                                            if (!w.in[n0 + a]) continue;
                                            thick = w.t[n0 + a] * l.scale;
                                        }
                                    } else if (p.sphere && !l.uniform) {
                                        const double c = std::sqrt(std::max(
                                            0.0, rad * rad - (w.rx2[a] + w.ry2[b])));
                                        thick = 2.0 * c * l.scale;
                                    } else {
                                        thick = l.scale;
                                    }
                                    const int il = w.col[a] - ti0;
                                    const std::size_t c = static_cast<std::size_t>(jl) * ts + il;
                                    const double h = hloc[c];
                                    const double bottom = std::isnan(low[c]) ? h : low[c];
                                    const float top_f = static_cast<float>(bottom + thick);
                                    const std::uint32_t column = static_cast<std::uint32_t>(
                                        static_cast<std::uint64_t>(tj0 + jl) * nx + ti0 + il);
                                    if (full) {
                                        if (bottom > h) rec->add_void(il, jl, h, bottom);
                                        rec->add_solid(il, jl, bottom, top_f, p.arrival);
                                    } else {
                                        if (bottom > h) tally.add(c, h, bottom, 0, column, vr);
                                        tally.add(c, bottom, top_f,
                                                  std::max<std::int32_t>(p.arrival, 1), column,
                                                  vr);
                                    }
                                    if (jl == cut_j) {
                                        if (bottom > h) cut_rec.add_void(il, 0, h, bottom);
                                        cut_rec.add_solid(il, 0, bottom, top_f, p.arrival);
                                    }
                                    hloc[c] = top_f;
                                }
                            }
                        }
                    for (; q < q1; ++q) low[bt[q].cell & local_mask] = nan;
                }
                if (full) {
                    solid[me] += rec->solid_voxels();
                    voids[me] += rec->void_voxels();
                    memory[me] = std::max(memory[me], rec->memory_bytes());
                    rec->append_void_runs(ti0, tj0, nx, vr);
                } else {
                    solid[me] += tally.solid;
                    voids[me] += tally.voids;
                    for (int j = 0; j < th; ++j)
                        for (int i = 0; i < tw; ++i)
                            tally.close(static_cast<std::size_t>(j) * ts + i,
                                        static_cast<std::uint32_t>(
                                            static_cast<std::uint64_t>(tj0 + j) * nx + ti0 + i),
                                        vr);
                    memory[me] = std::max(memory[me], tally.memory_bytes());
                }
                if (cut_j >= 0) {
                    const VoxelCut c = cut_rec.cut(0, k_lo, k_hi);
                    for (int k = 0; k < c.nz; ++k)
                        for (int i = 0; i < tw; ++i) {
                            const std::size_t from = static_cast<std::size_t>(k) * ts + i;
                            const std::size_t to = static_cast<std::size_t>(k) * nx + ti0 + i;
                            out.cut.arrival[to] = c.arrival[from];
                            out.cut.is_void[to] = c.is_void[from];
                        }
                }
                if (full) {
#pragma omp critical(spsim_deposit_vdb)
                    req.vdb->add(*rec, ti0, tj0);
                }
            } catch (...) {
#pragma omp critical(spsim_deposit_error)
                error = std::current_exception();
            }
        }
    }
    if (error) std::rethrow_exception(error);
    clock.lap("tiles");
    if (req.release_log) {
        std::vector<Bottom>().swap(acc_.bottoms);
        std::vector<std::vector<std::uint32_t>>().swap(lists);
    }
    std::vector<VoidRun> all;
    std::size_t total_runs = 0;
    for (const auto& r : runs) total_runs += r.size();
    all.reserve(total_runs);  // no growth copies: the runs are the largest vector at this point
    for (int me = 0; me < nthreads; ++me) {
        out.solid_voxels += solid[me];
        out.void_voxels += voids[me];
        out.memory_bytes += memory[me];
        all.insert(all.end(), runs[me].begin(), runs[me].end());
        std::vector<VoidRun>().swap(runs[me]);
    }
    clock.lap("gather runs");
    sort_runs(all, nthreads);
    clock.lap("sort runs");
    out.voxel_volume = surface_.dx * surface_.dx * opt_.voxel_height;
    out.pores = pores_of_runs(all, nx, ny, out.voxel_volume);
    clock.lap("pores");
    return out;
}

RecordSummary Coating::tallied_record(int threads, const RecordRequest& req) {
    RecordSummary out;
    out.present = true;
    PhaseClock clock(out.phases);
    const int ny = surface_.ny;
    if (req.vdb)
        throw NumericalError("tallied voxel record", "no .vdb grids asked for",
                             "a .vdb from a coating laid with CoatingOptions::tally");
    const bool want_cut = req.cut_row >= 0 && req.cut_row < ny;
    if (want_cut && req.cut_row != opt_.cut_row)
        throw NumericalError("tallied voxel record", "the cut at CoatingOptions::cut_row",
                             "row " + std::to_string(req.cut_row) + " asked for, " +
                                 std::to_string(opt_.cut_row) + " tallied");
    if (tally_.empty())
        throw NumericalError("tallied voxel record", "summarized once when its log is released",
                             "a second summary");
    out.solid_voxels = acc_.solid_voxels;
    out.void_voxels = acc_.void_voxels;
    out.voxel_volume = surface_.dx * surface_.dx * opt_.voxel_height;
    if (want_cut) {
        int k_lo, k_hi;
        cut_range(req.cut_row, k_lo, k_hi);
        out.cut = cut_record_->cut(0, k_lo, k_hi);
    }
    // The void runs still open at the top of their column, by thread.
    const int nthreads = std::max(1, threads);
    std::vector<Sums> open(nthreads);
    const std::size_t n = tally_.size();
#pragma omp parallel num_threads(nthreads)
    {
        Sums& mine = open[omp_get_thread_num()];
#pragma omp for schedule(static)
        for (std::size_t c = 0; c < n; ++c)
            if (tally_[c].top != kEmpty && tally_[c].void0 != kNoVoid)
                mine.add_run({static_cast<std::uint32_t>(c), tally_[c].void0, tally_[c].top});
    }
    out.memory_bytes =
        tally_.capacity() * sizeof(TallyColumn) + (cut_record_ ? cut_record_->memory_bytes() : 0);
    if (req.release_log) {
        decltype(tally_)().swap(tally_);
    }
    clock.lap("open runs");
    // (the blocks the strips' threads of stamp_all were filling, with the coating's)
    for (Sums& p : parts_)
        if (!p.runs.empty()) {
            p.runs.shrink_to_fit();
            acc_.run_blocks.push_back(std::move(p.runs));
            p.runs = {};
        }
    std::size_t total = acc_.runs.size();
    for (const auto& b : acc_.run_blocks) total += b.size();
    for (const Sums& o : open) {
        total += o.runs.size();
        for (const auto& b : o.run_blocks) total += b.size();
    }
    out.memory_bytes += total * sizeof(VoidRun);
    // All runs in one array (exactly: the runs are the largest array at this point), the
    // blocks copied in parallel, each freed once copied when the log is released.
    std::vector<std::vector<VoidRun>*> blocks;
    for (auto& b : acc_.run_blocks) blocks.push_back(&b);
    blocks.push_back(&acc_.runs);
    const std::size_t own = blocks.size();  // the ones after these are the open runs
    for (Sums& o : open) {
        for (auto& b : o.run_blocks) blocks.push_back(&b);
        blocks.push_back(&o.runs);
    }
    std::vector<std::size_t> at(blocks.size() + 1, 0);
    for (std::size_t b = 0; b < blocks.size(); ++b) at[b + 1] = at[b] + blocks[b]->size();
    std::vector<VoidRun> all;
    reserve_huge(all, total);
    all.resize(total);
    const std::ptrdiff_t nblocks = static_cast<std::ptrdiff_t>(blocks.size());
#pragma omp parallel for num_threads(nthreads) schedule(dynamic, 16)
    for (std::ptrdiff_t b = 0; b < nblocks; ++b) {
        std::copy(blocks[b]->begin(), blocks[b]->end(), all.begin() + at[b]);
        if (req.release_log || static_cast<std::size_t>(b) >= own)
            std::vector<VoidRun>().swap(*blocks[b]);
    }
    if (req.release_log) std::vector<std::vector<VoidRun>>().swap(acc_.run_blocks);
    clock.lap("gather runs");
    sort_runs(all, nthreads);
    clock.lap("sort runs");
    out.pores = pores_of_runs(all, surface_.nx, ny, out.voxel_volume);
    clock.lap("pores");
    return out;
}

}  // namespace spsim::deposit
