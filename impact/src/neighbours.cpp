#include "spsim/impact/neighbours.hpp"

#include <algorithm>
#include <ctime>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>

#include <omp.h>

#include "spsim/core/errors.hpp"

namespace spsim::impact {

namespace {

//! Resizes a buffer whose old contents are not needed: on growth it allocates with headroom and
//! copies nothing (the pair list changes its length a little every step).
template <class T, class A>
void resize_buffer(std::vector<T, A>& v, std::size_t n) {
    if (n > v.capacity()) {
        v.clear();
        v.reserve(n + n / 8 + 16);
    }
    v.resize(n);
}

}  // namespace

std::pair<std::size_t, std::size_t> thread_share(const std::vector<std::size_t>& ranges,
                                                 std::size_t n) {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    const auto team = static_cast<std::size_t>(omp_get_num_threads());
    if (ranges.size() == team + 1 && ranges.back() == n) return {ranges[t], ranges[t + 1]};
    return {n * t / team, n * (t + 1) / team};
}

double work_clock_seconds() {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::vector<std::size_t> LoadSplit::next(const std::size_t* prefix, std::size_t n, int team) {
    // Where the last split's threads spent their time: cost per unit of weight of each old
    // range (particles of one kind and place cost alike from one step to the next; walls with
    // few terms cost less per pair than fluid). Without a measurement for this team, equal
    // shares of the weight.
    const auto T = static_cast<std::size_t>(team);
    std::vector<double> density, cost;  // per old range: cost per unit weight, and in all
    double cost_total = 0;
    if (ranges.size() == T + 1 && ranges.back() == n && busy.size() == T && weight.size() == T) {
        for (std::size_t t = 0; t < T; ++t)
            density.push_back(busy[t] / static_cast<double>(std::max<std::size_t>(1, weight[t])));
        if (!(*std::min_element(density.begin(), density.end()) > 0)) density.clear();
        for (std::size_t t = 0; t < density.size(); ++t) {
            cost.push_back(density[t] * static_cast<double>(prefix[ranges[t + 1]] - prefix[ranges[t]]));
            cost_total += cost.back();
        }
    }
    const std::size_t base = prefix[0], total = prefix[n] - prefix[0];
    std::vector<std::size_t> out(T + 1, n);
    out[0] = 0;
    for (std::size_t k = 1; k < T; ++k) {
        std::size_t target = base + total / T * k + total % T * k / T;
        if (!density.empty()) {
            // the weight at which the predicted cost reaches k/team of the total (cost linear
            // in the weight within each old range), moved half way from the old bound so that
            // one noisy measurement cannot swing it
            double left = cost_total * static_cast<double>(k) / static_cast<double>(T);
            std::size_t want = prefix[n];
            for (std::size_t s = 0; s < T; ++s) {
                if (left <= cost[s]) {
                    want = prefix[ranges[s]] + static_cast<std::size_t>(left / density[s]);
                    break;
                }
                left -= cost[s];
            }
            target = (prefix[ranges[k]] + std::min(want, prefix[n])) / 2;
        }
        out[k] = static_cast<std::size_t>(std::lower_bound(prefix, prefix + n, target) - prefix);
        out[k] = std::max(out[k], out[k - 1]);
    }
    ranges = out;
    busy.assign(T, 0.0);
    weight.assign(T, 0);
    for (std::size_t t = 0; t < T; ++t) weight[t] = prefix[out[t + 1]] - prefix[out[t]];
    return out;
}

template <int Dim>
void CellList<Dim>::build(const std::vector<Vec>& x, const Domain<Dim>& domain, double radius) {
    domain_ = domain;
    radius_ = radius;
    std::size_t cells = 1;
    min_cell_ = std::numeric_limits<double>::infinity();
    for (int d = 0; d < Dim; ++d) {
        const double L = domain.hi[d] - domain.lo[d];
        n_[d] = std::max(1, static_cast<int>(std::floor(L / radius)));
        if (domain.periodic[d] && n_[d] < 3)
            throw NumericalError("neighbour search", "a periodic axis needs at least 3 cells",
                                 "axis " + std::to_string(d) + " of length " +
                                     std::to_string(L) + " m with support " +
                                     std::to_string(radius) + " m");
        cell_[d] = L / n_[d];
        min_cell_ = std::min(min_cell_, cell_[d]);
        cells *= static_cast<std::size_t>(n_[d]);
    }
    const std::size_t n = x.size();
    cell_of_.resize(n);
    std::uint32_t* cell_of = cell_of_.data();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
        cell_of[i] = static_cast<std::uint32_t>(linear(cell_coords(x[i])));
    start_.assign(cells + 1, 0);
    for (std::size_t i = 0; i < n; ++i) ++start_[cell_of[i] + 1];
    for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
    sorted_.resize(n);
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) sorted_[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
    // the occupied cells, from the particles in cell order (a drop in a large domain leaves
    // most cells empty: 7000 particles in 186 000 cells in the 3D drop benchmark)
    occupied_.clear();
    for (std::size_t s = 0; s < n; ++s) {
        const std::uint32_t c = cell_of[sorted_[s]];
        if (occupied_.empty() || occupied_.back() != c) occupied_.push_back(c);
    }
}

template <int Dim>
std::array<int, Dim> CellList<Dim>::cell_coords(const Vec& x) const {
    std::array<int, Dim> c{};
    for (int d = 0; d < Dim; ++d) {
        const int k = static_cast<int>(std::floor((x[d] - domain_.lo[d]) / cell_[d]));
        c[d] = std::clamp(k, 0, n_[d] - 1);
    }
    return c;
}

template <int Dim>
std::size_t CellList<Dim>::linear(const std::array<int, Dim>& c) const {
    std::size_t k = 0;
    for (int d = Dim - 1; d >= 0; --d) k = k * static_cast<std::size_t>(n_[d]) + c[d];
    return k;
}

template <int Dim>
int CellList<Dim>::neighbour_cells(std::size_t lc, std::array<std::uint32_t, 27>& nb) const {
    std::array<int, Dim> c{};
    for (int d = 0; d < Dim; ++d) {
        c[d] = static_cast<int>(lc % static_cast<std::size_t>(n_[d]));
        lc /= static_cast<std::size_t>(n_[d]);
    }
    int count = 0;
    std::array<int, Dim> o{};
    o.fill(-1);
    while (true) {
        std::array<int, Dim> nc{};
        bool inside = true;
        for (int d = 0; d < Dim; ++d) {
            int k = c[d] + o[d];
            if (k < 0 || k >= n_[d]) {
                if (!domain_.periodic[d]) {
                    inside = false;
                    break;
                }
                k = (k + n_[d]) % n_[d];
            }
            nc[d] = k;
        }
        if (inside) nb[count++] = static_cast<std::uint32_t>(linear(nc));
        int d = 0;
        while (d < Dim && ++o[d] > 1) o[d++] = -1;
        if (d == Dim) break;
    }
    return count;
}

template <int Dim>
double CellList<Dim>::min_cell_size(const Domain<Dim>& domain, double radius) {
    double m = std::numeric_limits<double>::infinity();
    for (int d = 0; d < Dim; ++d) {
        const double L = domain.hi[d] - domain.lo[d];
        m = std::min(m, L / std::max(1, static_cast<int>(std::floor(L / radius))));
    }
    return m;
}

template <int Dim>
void CellList<Dim>::candidates(const std::vector<Vec>& x, CandidateList& out,
                               const std::vector<std::uint8_t>* fluid_only_for,
                               const std::vector<std::uint8_t>* near_fluid_for) const {
    const std::uint8_t* kind = fluid_only_for ? fluid_only_for->data() : nullptr;
    const std::uint8_t* near_kind =
        !kind && near_fluid_for ? near_fluid_for->data() : nullptr;
    constexpr auto fluid = static_cast<std::uint8_t>(0);  // ParticleKind::fluid
    const std::size_t n = x.size();
    const double r2max = radius_ * radius_;
    const bool periodic = domain_.any_periodic();
    out.offset.assign(n + 1, 0);
    // One distance pass, cell by cell. For each cell the particles of its 3^Dim neighbour cells
    // are gathered once, in increasing index, with their positions next to each other; every
    // particle of the cell then runs over that short array, so its accepted neighbours come out
    // in increasing index without a sort of their own. Each thread appends them to its own
    // buffer and records their number; after the prefix sum over the counts, the same thread
    // moves its buffer into place. The accept test is done without branches (it is
    // unpredictable: about one candidate in three passes in 2D, one in six in 3D).
    const int threads = omp_get_max_threads();
    if (static_cast<int>(scratch_.size()) < threads) scratch_.resize(threads);
    int team = 1;
#pragma omp parallel num_threads(threads)
    {
#pragma omp single
        team = omp_get_num_threads();
        ThreadScratch& buf = scratch_[omp_get_thread_num()];
        buf.cells.clear();
        std::size_t used = 0;
        // the particles of cell c against the gathered neighbours (m of them), with or without
        // the minimum image
        auto scan = [&](std::size_t c, std::size_t m, auto periodic_axes) {
            const std::uint32_t* nj = buf.nj.data();
            const Vec* nx = buf.nx.data();
            const std::uint8_t* nf = buf.nf.data();
            std::uint32_t* near = buf.near.data();
            for (std::uint32_t s = start_[c]; s < start_[c + 1]; ++s) {
                const std::uint32_t i = sorted_[s];
                const Vec xi = x[i];
                // a boundary particle i keeps only fluid neighbours when `kind` is given
                const std::uint8_t all_j = !kind || kind[i] == fluid;
                const std::size_t first = used;
                std::uint8_t fluid_seen = 0;
                for (std::size_t k = 0; k < m; ++k) {
                    const std::uint32_t j = nj[k];
                    Vec d = xi - nx[k];
                    if constexpr (decltype(periodic_axes)::value) domain_.min_image(d);
                    near[used] = j;
                    const std::uint8_t take =
                        (d.squaredNorm() < r2max) & (j != i) & ((all_j | nf[k]) != 0);
                    fluid_seen |= take & nf[k];
                    used += take;
                }
                // `near_kind`: a boundary particle with no fluid candidate keeps no row
                if (near_kind && near_kind[i] != fluid && !fluid_seen) used = first;
                out.offset[i + 1] = used - first;
            }
        };
        const auto occupied = static_cast<std::ptrdiff_t>(occupied_.size());
#pragma omp for schedule(dynamic, 16)
        for (std::ptrdiff_t q = 0; q < occupied; ++q) {
            const std::size_t c = occupied_[static_cast<std::size_t>(q)];
            buf.cells.push_back(static_cast<std::uint32_t>(c));
            std::array<std::uint32_t, 27> nb{};
            const int q = neighbour_cells(c, nb);
            std::size_t m = 0;
            for (int k = 0; k < q; ++k) m += start_[nb[k] + 1] - start_[nb[k]];
            resize_buffer(buf.nj, m);
            resize_buffer(buf.nx, m);
            resize_buffer(buf.nf, m);
            std::uint32_t* nj = buf.nj.data();
            for (int k = 0; k < q; ++k)
                nj = std::copy(sorted_.begin() + start_[nb[k]], sorted_.begin() + start_[nb[k] + 1],
                               nj);
            std::sort(buf.nj.begin(), buf.nj.end());
            for (std::size_t k = 0; k < m; ++k) {
                const std::uint32_t j = buf.nj[k];
                buf.nx[k] = x[j];
                buf.nf[k] = kind ? kind[j] == fluid : near_kind ? near_kind[j] == fluid : 1;
            }
            const std::size_t cell_particles = start_[c + 1] - start_[c];
            if (buf.near.size() < used + m * cell_particles + 1)
                buf.near.resize(2 * (used + m * cell_particles) + 1);
            if (periodic)
                scan(c, m, std::true_type{});
            else
                scan(c, m, std::false_type{});
        }
        buf.used = used;
    }
    for (std::size_t i = 0; i < n; ++i) out.offset[i + 1] += out.offset[i];
    resize_buffer(out.j, out.offset[n]);
#pragma omp parallel for num_threads(team) schedule(static, 1)
    for (int t = 0; t < team; ++t) {
        const ThreadScratch& buf = scratch_[t];
        std::size_t a = 0;
        for (const std::uint32_t c : buf.cells)
            for (std::uint32_t s = start_[c]; s < start_[c + 1]; ++s) {
                const std::uint32_t i = sorted_[s];
                const std::size_t b = out.offset[i], e = out.offset[i + 1];
                std::copy(buf.near.begin() + a, buf.near.begin() + (a + e - b), out.j.begin() + b);
                a += e - b;
            }
    }
}

template <int Dim>
void CellList<Dim>::pairs_from(const CandidateList& cand, const std::vector<Vec>& x,
                               const Kernel<Dim>& kernel, PairList<Dim>& out) const {
    const std::size_t n = x.size();
    const double r2max = kernel.support() * kernel.support();
    const bool periodic = domain_.any_periodic();
    const std::size_t total = cand.offset[n];
    out.offset.resize(n + 1);
    out.offset[0] = 0;
    // Room for every candidate: the first two threads write their rows straight into the pair
    // list, which then never moves (no copy on growth); the size is cut to offset[n] at the end.
    resize_buffer(out.j, total);
    resize_buffer(out.dx, total);
    resize_buffer(out.r, total);
    resize_buffer(out.w, total);
    resize_buffer(out.f, total);
    const int threads = omp_get_max_threads();
    if (static_cast<int>(scratch_.size()) < threads) scratch_.resize(threads);
    // the distance pass's own split: equal shares of its measured cost (LoadSplit)
    const std::vector<std::size_t> split = out.build.next(cand.offset.data(), n, threads);
    int team_size = 1;
    // One distance pass. Each thread takes a contiguous range of particles holding an equal
    // share of the predicted work (above; of the candidates without a measurement) and writes
    // every candidate's j, x_ij and r² into the next free slot of its rows, advancing the slot
    // when the candidate is inside the support (no branch on the unpredictable test), then
    // finishes each row with r and the kernel while it is in cache (where the rows go: below).
#pragma omp parallel num_threads(threads)
    {
        const int t = omp_get_thread_num(), team = omp_get_num_threads();
        // a smaller team than asked for (nested) gets an even split (thread_share)
        const bool planned = team == threads;
        const auto [lo, hi] = thread_share(split, n);
        if (t == 0) team_size = team;
        ThreadScratch& buf = scratch_[t];
        // Where the rows go. Alone, a thread writes them from slot 0 on. In a team, the first
        // two threads write theirs in place, meeting at the first candidate slot of the second
        // thread's range (every row is at most its candidates long): the first thread from its
        // last particle backwards, so that its rows end there, the second forwards from there.
        // The pair list then starts at offset[0] > 0, and no row is copied. Threads from the
        // third on write into their own buffers, which each moves into place once every
        // thread's count is known.
        const bool backwards = team > 1 && t == 0;
        const bool in_place = t < 2;
        const std::size_t meet = team > 1 ? cand.offset[planned ? split[1] : n / team] : 0;
        if (!in_place) {
            const std::size_t room = cand.offset[hi] - cand.offset[lo];
            resize_buffer(buf.pj, room);
            resize_buffer(buf.pdx, room);
            resize_buffer(buf.pr, room);
            resize_buffer(buf.pw, room);
            resize_buffer(buf.pf, room);
        }
        std::uint32_t* oj = in_place ? out.j.data() : buf.pj.data();
        Vec* odx = in_place ? out.dx.data() : buf.pdx.data();
        double* orr = in_place ? out.r.data() : buf.pr.data();
        double* ow = in_place ? out.w.data() : buf.pw.data();
        double* of = in_place ? out.f.data() : buf.pf.data();
        std::size_t* offset = out.offset.data();
        const Vec* px = x.data();
        const std::uint32_t* cj = cand.j.data();
        const std::size_t* co = cand.offset.data();
        // next free slot of this thread's rows (backwards: one past it)
        std::size_t pos = in_place ? meet : 0;
        if (t == 1) offset[lo] = meet;
        const double cpu0 = team > 1 ? work_clock_seconds() : 0.0;
        kernel.dispatch([&](auto type) {
            constexpr KernelType T = decltype(type)::value;
            if (backwards) {
                for (std::size_t i = hi; i-- > lo;) {
                    const Vec xi = px[i];
                    const std::size_t last = pos;
                    // candidates from the highest index down, each written below the last one
                    // kept: the row comes out in increasing index, as forwards
                    for (std::size_t k = co[i + 1]; k-- > co[i];) {
                        const std::uint32_t j = cj[k];
                        Vec d = xi - px[j];
                        if (periodic) domain_.min_image(d);
                        const double r2 = d.squaredNorm();
                        oj[pos - 1] = j;
                        odx[pos - 1] = d;
                        orr[pos - 1] = r2;
                        pos -= r2 < r2max;
                    }
                    offset[i] = pos;
                    kernel.template w_and_f_row<T>(orr + pos, ow + pos, of + pos, last - pos);
                }
                return 0;
            }
            for (std::size_t i = lo; i < hi; ++i) {
                const Vec xi = px[i];
                const std::size_t first = pos;
                for (std::size_t k = co[i]; k < co[i + 1]; ++k) {
                    const std::uint32_t j = cj[k];
                    Vec d = xi - px[j];
                    if (periodic) domain_.min_image(d);
                    const double r2 = d.squaredNorm();
                    oj[pos] = j;
                    odx[pos] = d;
                    orr[pos] = r2;
                    pos += r2 < r2max;
                }
                // the row's end (for a buffered range counted from the buffer's first slot
                // until the ranges are joined below)
                offset[i + 1] = pos;
                kernel.template w_and_f_row<T>(orr + first, ow + first, of + first, pos - first);
            }
            return 0;
        });
        buf.pairs = backwards ? meet - pos : in_place ? pos - meet : pos;
        if (planned && team > 1)
            out.build.busy[t] = work_clock_seconds() - cpu0;  // not the wait at the barrier
        if (team > 2) {
#pragma omp barrier
            const double cpu1 = work_clock_seconds();
            if (!in_place) {
                // where this thread's rows start: after the second thread's and those between
                std::size_t base = meet;
                for (int s = 1; s < t; ++s) base += scratch_[s].pairs;
                for (std::size_t i = lo; i < hi; ++i) offset[i + 1] += base;
                std::copy_n(buf.pj.data(), buf.pairs, out.j.data() + base);
                std::copy_n(buf.pdx.data(), buf.pairs, out.dx.data() + base);
                std::copy_n(buf.pr.data(), buf.pairs, out.r.data() + base);
                std::copy_n(buf.pw.data(), buf.pairs, out.w.data() + base);
                std::copy_n(buf.pf.data(), buf.pairs, out.f.data() + base);
            }
            // the move is this range's work too
            if (planned) out.build.busy[t] += work_clock_seconds() - cpu1;
        }
    }
    if (team_size != threads) out.build = LoadSplit{};  // no measurement for this team
    // the rows fill offset[0] .. offset[n]; below offset[0] the arrays hold no pair
    const std::size_t end = out.offset[n];
    out.j.resize(end);
    out.dx.resize(end);
    out.r.resize(end);
    out.w.resize(end);
    out.f.resize(end);
}

template <int Dim>
void CellList<Dim>::pairs(const std::vector<Vec>& x, const Kernel<Dim>& kernel,
                          PairList<Dim>& out, const std::vector<std::uint8_t>* fluid_only_for) const {
    CandidateList cand;
    candidates(x, cand, fluid_only_for);
    pairs_from(cand, x, kernel, out);
}

template class CellList<2>;
template class CellList<3>;

}  // namespace spsim::impact
