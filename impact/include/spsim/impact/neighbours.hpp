#pragma once
//! Neighbour search: a cell-linked list (Hockney & Eastwood, "Computer simulation using
//! particles", 1988; Monaghan, Annu. Rev. Astron. Astrophys. 30 (1992) 543 §8) over a box with
//! periodic or closed axes, and the per-step pair list the physics terms read.
//!
//! The pair list is built in gather form: every particle i finds all its neighbours j itself
//! (each pair appears twice, once from each side), so the rate loop can run in parallel over i
//! with no two threads writing the same particle.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

#include "spsim/impact/kernels.hpp"

namespace spsim::impact {

//! The simulation box [m]. A periodic axis wraps positions and distances (minimum image); on a
//! closed axis a particle outside [lo, hi] is a numerical failure.
template <int Dim>
struct Domain {
    using Vec = Eigen::Matrix<double, Dim, 1>;
    Vec lo = Vec::Zero();
    Vec hi = Vec::Ones();
    std::array<bool, Dim> periodic{};

    [[nodiscard]] bool any_periodic() const {
        for (bool p : periodic)
            if (p) return true;
        return false;
    }
    //! Maps a position on the periodic axes back into [lo, hi).
    void wrap(Vec& x) const {
        for (int d = 0; d < Dim; ++d)
            if (periodic[d]) {
                const double L = hi[d] - lo[d];
                x[d] -= L * std::floor((x[d] - lo[d]) / L);
            }
    }
    //! The shortest periodic image of a separation.
    void min_image(Vec& dx) const {
        for (int d = 0; d < Dim; ++d)
            if (periodic[d]) {
                const double L = hi[d] - lo[d];
                dx[d] -= L * std::nearbyint(dx[d] / L);
            }
    }
};

//! An allocator that default-initialises where std::vector value-initialises: growing a buffer
//! of numbers does not zero it first. For buffers whose every entry is written before it is read
//! (the pair list is rewritten every step, often a little longer than the last).
template <class T>
struct NoInitAllocator : std::allocator<T> {
    template <class U>
    struct rebind {
        using other = NoInitAllocator<U>;
    };
    NoInitAllocator() noexcept = default;
    template <class U>
    NoInitAllocator(const NoInitAllocator<U>&) noexcept {}
    template <class U>
    void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
        ::new (static_cast<void*>(p)) U;
    }
    template <class U, class... A>
    void construct(U* p, A&&... a) {
        ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
    }
};

//! A vector whose resize leaves new entries uninitialised (see NoInitAllocator).
template <class T>
using Buffer = std::vector<T, NoInitAllocator<T>>;

//! Load balance of a loop over particles split into contiguous ranges, one a thread: the bounds
//! of the last split, the seconds each thread spent on its range since (the caller adds
//! them to `busy`), and each range's weight then (e.g. its candidate pairs). `next` returns the
//! bounds that give each thread an equal share of the work these predict, moved half way from
//! the old bounds, with the weights' prefix sums `prefix` (n + 1 entries, non-decreasing; equal
//! shares of the weight without a measurement for this team), and starts a new measurement.
struct LoadSplit {
    std::vector<std::size_t> ranges;
    std::vector<double> busy;
    std::vector<std::size_t> weight;
    std::vector<std::size_t> next(const std::size_t* prefix, std::size_t n, int team);
};

//! Pairs within the kernel support, in compressed rows: the neighbours of particle i are entries
//! offset[i] .. offset[i+1]-1. The rows need not start at entry 0 (offset[0] may be > 0; the
//! entries below it hold no pair): index the arrays only through `offset`.
template <int Dim>
struct PairList {
    using Vec = Eigen::Matrix<double, Dim, 1>;
    Buffer<std::size_t> offset;  //!< size N+1
    Buffer<std::uint32_t> j;     //!< neighbour index
    Buffer<Vec> dx;              //!< x_i − x_j, minimum image [m]
    Buffer<double> r;            //!< |x_ij| [m]
    Buffer<double> w;            //!< W(r) [1/m^Dim]
    Buffer<double> f;            //!< (dW/dr)/r, so that ∇_i W_ij = dx · f [1/m^(Dim+2)]
    //! The particle ranges of the loops over particles that take them (thread_share; team + 1
    //! bounds, thread t has [ranges[t], ranges[t + 1])), set by the solver: each thread then
    //! works on the particles whose data it wrote in the previous loop.
    std::vector<std::size_t> ranges;
    //! The split of the distance pass that builds the rows (CellList::pairs_from), balanced on
    //! its own measured cost; the rows, and so every result, do not depend on it.
    LoadSplit build;
    [[nodiscard]] std::size_t pairs() const {
        return offset.empty() ? 0 : offset.back() - offset.front();
    }
};

//! Thread t's share [first, second) of n particles, called inside a parallel region: the
//! pair list's `ranges` when they fit this team (each thread then reads the rows and particle
//! data it wrote itself; on a small problem moving cache lines between cores costs more than the
//! arithmetic), else an even split. A loop so split must compute each particle on its own, so
//! that its results do not depend on the split.
std::pair<std::size_t, std::size_t> thread_share(const std::vector<std::size_t>& ranges,
                                                 std::size_t n);

//! The clock of the load balance [s]: CLOCK_MONOTONIC (~30 ns a call). A thread's CPU clock
//! (CLOCK_THREAD_CPUTIME_ID) would leave out the time the thread was preempted on a loaded
//! machine, but costs ~1.3 us a call on the project's machines (a system call), 2 % of a
//! two-thread dam-break step at the four calls a step needs; and a thread that loses its core
//! for a while is then given less work, which is what the wall time wants.
double work_clock_seconds();

//! Verlet neighbour candidates (Verlet, Phys. Rev. 159 (1967) 98): for every particle, the
//! particles closer than a search radius (the kernel support plus a skin) at the positions of
//! the last build, in compressed rows like PairList and in increasing index order within each
//! row. While no particle has moved by half the skin, every pair inside the support is among
//! them, so the per-step pair list can be filtered from the candidates instead of the cells; the
//! increasing order makes that list independent of when the candidates were built.
struct CandidateList {
    Buffer<std::size_t> offset;  //!< size N+1
    Buffer<std::uint32_t> j;     //!< candidate index
    [[nodiscard]] std::size_t size() const { return j.size(); }
};

//! A cell-linked list with cells at least one support radius wide.
template <int Dim>
class CellList {
public:
    using Vec = Eigen::Matrix<double, Dim, 1>;

    //! Sorts the particles into cells of side >= `radius`. Throws NumericalError when a periodic
    //! axis holds fewer than 3 cells.
    void build(const std::vector<Vec>& x, const Domain<Dim>& domain, double radius);

    //! Particle indices in cell order (the permutation that makes memory follow space).
    [[nodiscard]] const std::vector<std::uint32_t>& sorted() const noexcept { return sorted_; }
    //! Smallest cell side [m].
    [[nodiscard]] double min_cell_size() const noexcept { return min_cell_; }

    //! Fills `out` with every pair closer than the kernel support (self excluded). With
    //! `fluid_only_for` (a ParticleKind per particle), pairs of two non-fluid particles are left
    //! out: walls at rest have nothing to exchange unless a term needs their mutual neighbours.
    //! The pairs within the kernel support come in increasing neighbour index for each particle.
    void pairs(const std::vector<Vec>& x, const Kernel<Dim>& kernel, PairList<Dim>& out,
               const std::vector<std::uint8_t>* fluid_only_for = nullptr) const;

    //! Fills `out` with every pair closer than the radius of the last build (self excluded),
    //! with the same `fluid_only_for` rule as pairs(). With `near_fluid_for` instead (a
    //! ParticleKind per particle), a non-fluid particle keeps its whole row (its pairs with other
    //! non-fluid particles too) when some fluid particle is among its candidates, and has an
    //! empty row otherwise: a wall far from any fluid exchanges nothing, and a term that reads
    //! wall-wall pairs only for walls next to fluid (the no-slip state ratio) sees the same rows.
    void candidates(const std::vector<Vec>& x, CandidateList& out,
                    const std::vector<std::uint8_t>* fluid_only_for = nullptr,
                    const std::vector<std::uint8_t>* near_fluid_for = nullptr) const;
    //! Fills `out` with the candidates closer than the kernel support at positions x, in the
    //! candidates' order, with the minimum image of the domain of the last build. Exact (the
    //! same pairs as pairs()) while the candidates cover every such pair.
    void pairs_from(const CandidateList& cand, const std::vector<Vec>& x,
                    const Kernel<Dim>& kernel, PairList<Dim>& out) const;

    //! The smallest cell side [m] of a build over `domain` with `radius`, without building.
    [[nodiscard]] static double min_cell_size(const Domain<Dim>& domain, double radius);

private:
    [[nodiscard]] std::array<int, Dim> cell_coords(const Vec& x) const;
    [[nodiscard]] std::size_t linear(const std::array<int, Dim>& c) const;
    //! Linear indices of the (up to 3^Dim) cells around cell lc; returns how many.
    int neighbour_cells(std::size_t lc, std::array<std::uint32_t, 27>& nb) const;

    Domain<Dim> domain_;
    std::array<int, Dim> n_{};
    Vec cell_ = Vec::Ones();
    double radius_ = 0;
    double min_cell_ = 0;
    //! Per-thread buffer of the pair search (kept between calls to avoid reallocation).
    struct ThreadScratch {
        std::vector<std::uint32_t> cells;  // the cells this thread searched, in order
        Buffer<std::uint32_t> near;  // candidates found cell by cell, particle by particle
        // candidates(): the particles of the current cell's neighbour cells in increasing
        // index, their positions and whether each is fluid (or no kind filter is asked for)
        Buffer<std::uint32_t> nj;
        Buffer<Vec> nx;
        Buffer<std::uint8_t> nf;
        std::size_t used = 0;
        // pairs_from: the pairs of this thread's rows when it is not the first thread (the first
        // writes into the pair list directly)
        Buffer<std::uint32_t> pj;
        Buffer<Vec> pdx;
        Buffer<double> pr, pw, pf;
        std::size_t pairs = 0;  // how many this thread found
    };
    mutable std::vector<ThreadScratch> scratch_;
    Buffer<std::uint32_t> cell_of_;      // cell of every particle at the last build
    std::vector<std::uint32_t> start_;   // size cells+1
    std::vector<std::uint32_t> sorted_;  // particle indices by cell
    std::vector<std::uint32_t> occupied_;  // the cells that hold a particle, increasing
};

extern template class CellList<2>;
extern template class CellList<3>;

}  // namespace spsim::impact
