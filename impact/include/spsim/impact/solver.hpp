#pragma once
//! The weakly compressible SPH flow solver (thesis chapter 2), one template for 2D and 3D.
//!
//! One step (advance) reads as its algorithm:
//!   choose_dt()      step limits, thesis eqs. 2.31-2.33, plus the neighbour-cell limit
//!   kick + drift     leapfrog half kick and drift (eq. 2.30)
//!   compute_rates()  neighbour search, per-step state of the terms, gathered rates
//!   kick             second half kick with the new rates
//!   check()          NaN, exploding speed, particle leaving the box -> NumericalError
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "spsim/impact/kernels.hpp"
#include "spsim/impact/neighbours.hpp"
#include "spsim/impact/particles.hpp"
#include "spsim/impact/terms.hpp"

namespace spsim::impact {

//! Coefficients of the step limits (thesis eqs. 2.31-2.33 give the defaults).
struct StepLimits {
    double cfl = 0.25;          //!< Δt ≤ cfl·h/c (eq. 2.31)
    double viscous = 0.125;     //!< Δt ≤ viscous·h²/ν_max (eq. 2.32)
    double force = 0.125;       //!< Δt ≤ force·(h/|a|_max)^½ (eq. 2.33, force per unit mass)
    double cell_fraction = 0.25;  //!< Δt ≤ cell_fraction·(cell side)/|v|_max
    double max_dt = std::numeric_limits<double>::infinity();  //!< [s]
};

template <int Dim>
struct SolverSetup {
    KernelType kernel = KernelType::wendland_c2;
    double h = 1.0;        //!< smoothing length [m]
    double spacing = 1.0;  //!< initial particle spacing Δx [m]
    Domain<Dim> domain;
    StepLimits limits;
    //! a fluid particle faster than this is a numerical failure [m/s]
    double max_speed = std::numeric_limits<double>::infinity();
    //! particles are reordered by cell every this many steps (0: never)
    int reorder_interval = 25;
    //! Verlet skin of the neighbour candidates, as a fraction of the kernel support (0: search
    //! the cells every step). The candidates are searched again when a particle has moved half
    //! the skin; a speed setting only, the pair list and so the results do not depend on it.
    double neighbour_skin = 0.2;
    //! Boxes [lo, hi] inside the walls, beyond their first row of particles: a fluid particle
    //! in one has passed through a wall (numerical failure).
    std::vector<std::pair<Eigen::Matrix<double, Dim, 1>, Eigen::Matrix<double, Dim, 1>>>
        wall_regions;
};

//! One row of the diagnostics CSV.
struct Diagnostics {
    double time = 0;               //!< [s]
    std::int64_t step = 0;
    double dt = 0;                 //!< last step [s]
    double kinetic_energy = 0;     //!< of the fluid [J] (per metre depth in 2D)
    double max_speed = 0;          //!< [m/s]
    double max_density_error = 0;  //!< max |ρ−ρ0|/ρ0 over the fluid [1]
    double mass = 0;               //!< fluid mass [kg] (per metre in 2D)
};

//! Extra physics run inside every step, e.g. a thermal model (heat conduction with
//! solidification). It keeps its per-particle state in ParticleStore::extra (reordered and
//! written with the other fields) and may freeze particles (kind fluid -> solid). Off (no hook)
//! by default, and then the solver does exactly what it does without this interface.
template <int Dim>
class StepHook {
public:
    virtual ~StepHook() = default;
    //! Whether it reads pairs of two boundary (wall / solid) particles.
    [[nodiscard]] virtual bool needs_boundary_pairs() const { return false; }
    //! The largest step it allows [s] (inf: no limit).
    [[nodiscard]] virtual double max_dt(const ParticleStore<Dim>& p) const {
        return std::numeric_limits<double>::infinity();
    }
    //! Once in initialise(), after the first rates.
    virtual void initialise(StepContext<Dim>& ctx) {}
    //! At the end of every step of length dt, with the pair list of the new positions.
    virtual void end_of_step(StepContext<Dim>& ctx, double dt) = 0;
};

//! Wall time of advance() by phase, summed over the steps since the solver was made [s]: what the
//! SPH benchmarks print, to show which part of a step does not scale with the threads.
struct PhaseTimes {
    double reorder = 0;  //!< particles sorted by cell (every SolverSetup::reorder_interval steps)
    double drift = 0;    //!< step limits, first half kick and drift
    double search = 0;   //!< candidate check and, when due, the cell search for candidates
    double pairs = 0;    //!< pair list from the candidates (distance pass, kernel values)
    double prepare = 0;  //!< the terms' per-step preparation (equation of state, walls, ...)
    double rates = 0;    //!< rates of every particle and the second half kick
};

template <int Dim>
class Solver {
public:
    using Vec = Eigen::Matrix<double, Dim, 1>;

    Solver(SolverSetup<Dim> setup, std::vector<SphMaterial> materials,
           ParticleStore<Dim> particles, std::vector<std::unique_ptr<Term<Dim>>> terms);

    //! Rates at the initial state (call once before the first advance, not after a restart).
    void initialise();
    //! One leapfrog step; returns its Δt [s].
    double advance();

    [[nodiscard]] Diagnostics diagnostics() const;
    [[nodiscard]] const ParticleStore<Dim>& particles() const noexcept { return p_; }
    [[nodiscard]] const PairList<Dim>& pairs() const noexcept { return pairs_; }
    [[nodiscard]] const std::vector<SphMaterial>& materials() const noexcept { return mat_; }
    [[nodiscard]] const SolverSetup<Dim>& setup() const noexcept { return setup_; }
    [[nodiscard]] double time() const noexcept { return time_; }
    [[nodiscard]] std::int64_t step() const noexcept { return step_; }
    [[nodiscard]] double last_dt() const noexcept { return dt_; }
    //! Runs `hook` (not owned; nullptr: none) inside every step from now on.
    void set_hook(StepHook<Dim>* hook);
    //! Mutable particles for a hook's driver between steps (e.g. to start a delayed droplet);
    //! changing positions invalidates the pair list until the next compute_rates().
    [[nodiscard]] ParticleStore<Dim>& particles_mutable() noexcept { return p_; }
    //! How many times the neighbour candidates were searched in the cells.
    [[nodiscard]] std::int64_t candidate_searches() const noexcept { return searches_; }
    //! Where advance() spent its time so far.
    [[nodiscard]] const PhaseTimes& phase_times() const noexcept { return phases_; }
    //! Names of the active terms in order.
    [[nodiscard]] std::vector<std::string> term_names() const;

    //! Recomputes neighbours and rates at the current state (tests, restarts).
    void compute_rates();
    //! Force on particle i from entry k of its neighbour list, summed over the terms [N] (per
    //! metre depth in 2D), at the state of the last compute_rates() (virial pressure, thesis
    //! eq. 3.1).
    [[nodiscard]] Vec pair_force(std::size_t i, std::size_t k) const;
    //! The largest Δt the limits allow now [s].
    [[nodiscard]] double choose_dt() const;

    //! HDF5 snapshot of the full state (particles, time, step); atomic.
    void write_checkpoint(const std::filesystem::path& path) const;
    //! Replaces the state by a snapshot written by write_checkpoint.
    void read_checkpoint(const std::filesystem::path& path);

private:
    //! The second half kick of a step, done in the rates loop: its Δt, and what the pass found
    //! (largest fluid |a|², |v|², whether a particle broke a limit).
    struct Kick {
        double dt = 0;
        double a2 = 0, v2 = 0;
        bool bad = false;
    };
    //! compute_rates(), with `kick` (nullptr: none) applied to each particle after its rates,
    //! the kicked v and ρ written to v_half_ and rho_half_.
    void compute_rates(Kick* kick);
    void reorder();
    //! The pair list at the current positions, from the Verlet candidates (searched again in
    //! the cells when they may miss a pair).
    void update_pairs();
    //! Whether the candidates still hold every pair within the support.
    [[nodiscard]] bool candidates_valid(bool fluid_only) const;
    //! Square of the displacement since the candidate search up to which they hold every pair.
    [[nodiscard]] double displacement_limit2() const;
    //! Whether particle i moved that far since the candidate search.
    [[nodiscard]] bool moved_from_candidates(std::size_t i, double limit2) const;
    //! Throws a NumericalError naming the first particle that breaks a limit.
    void check() const;
    //! Whether particle i breaks a limit (NaN, speed, domain).
    [[nodiscard]] bool broken(std::size_t i) const;
    //! The same with velocity v and density ρ in place of the particle's.
    [[nodiscard]] bool broken(std::size_t i, const Vec& v, double rho) const;
    //! Index of the wall region particle i is in, or -1.
    [[nodiscard]] int in_wall(std::size_t i) const;
    //! Largest |a|² and |v|² of the fluid, for the step limits.
    void update_extremes() const;

    SolverSetup<Dim> setup_;
    std::vector<SphMaterial> mat_;
    ParticleStore<Dim> p_;
    std::vector<std::unique_ptr<Term<Dim>>> terms_;
    std::vector<Term<Dim>*> rate_terms_;
    Kernel<Dim> kernel_;
    CellList<Dim> cells_;
    PairList<Dim> pairs_;
    LoadSplit loop_split_;     // the particle loops' split (PairList::ranges)
    LoadSplit prepare_split_;  // the split of the terms' per-particle preparation
    CandidateList cand_;
    std::vector<Vec> x_cand_;              // positions at the candidate search
    std::vector<std::uint8_t> kind_cand_;  // kinds at the candidate search
    bool cand_valid_ = false;
    bool cand_fluid_only_ = false;         // the search left boundary-boundary pairs out
    double skin_ = 0;                      // [m]
    double step_cell_ = 0;                 // support-wide cell side of the step limit [m]
    std::int64_t searches_ = 0;
    // the step's drift checked the displacements since the search (and found one too far)
    bool drift_checked_ = false, drift_moved_ = false;
    std::vector<Vec> v_half_;
    std::vector<double> rho_half_;
    double time_ = 0;
    double dt_ = 0;
    std::int64_t step_ = 0;
    double nu_max_ = 0;
    bool boundary_pairs_ = false;  // some term reads wall-wall pairs
    bool wall_distance_ = false;   // StepContext::has_wall_distance after the last prepare
    double wall_ratio_max_ = 1.5;  // StepContext::wall_ratio_max after the last prepare
    StepHook<Dim>* hook_ = nullptr;
    bool hook_pairs_ = false;      // the hook reads wall-wall pairs
    PhaseTimes phases_;
    mutable double a2_max_ = 0, v2_max_ = 0;
    mutable bool extremes_valid_ = false;
};

extern template class Solver<2>;
extern template class Solver<3>;

}  // namespace spsim::impact
