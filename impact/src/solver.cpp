#include "spsim/impact/solver.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <omp.h>

#include "spsim/core/errors.hpp"
#include "spsim/core/hdf5.hpp"


namespace spsim::impact {
namespace {

//! Wall clock for the phase times [s] (omp_get_wtime: a monotonic clock, ~20 ns a call).
double wall_now() { return omp_get_wtime(); }

}  // namespace


template <int Dim>
Solver<Dim>::Solver(SolverSetup<Dim> setup, std::vector<SphMaterial> materials,
                    ParticleStore<Dim> particles, std::vector<std::unique_ptr<Term<Dim>>> terms)
    : setup_(std::move(setup)), mat_(std::move(materials)), p_(std::move(particles)),
      terms_(std::move(terms)), kernel_(setup_.kernel, setup_.h) {
    for (auto& t : terms_) {
        if (t->adds_rates()) rate_terms_.push_back(t.get());
        if (t->needs_boundary_pairs()) boundary_pairs_ = true;
    }
    for (std::size_t i = 0; i < p_.size(); ++i)
        if (p_.material[i] >= mat_.size())
            throw ConfigError("", 0, "impact", std::to_string(p_.material[i]),
                              "particle material index out of range");
    // the skin must leave a periodic axis 3 cells of support + skin
    const double support = kernel_.support();
    skin_ = std::max(0.0, setup_.neighbour_skin) * support;
    for (int d = 0; d < Dim; ++d)
        if (setup_.domain.periodic[d])
            skin_ = std::min(skin_, (setup_.domain.hi[d] - setup_.domain.lo[d]) / 3.0 *
                                            (1 - 1e-12) - support);
    skin_ = std::max(skin_, 0.0);
    step_cell_ = CellList<Dim>::min_cell_size(setup_.domain, support);
}

template <int Dim>
std::vector<std::string> Solver<Dim>::term_names() const {
    std::vector<std::string> n;
    for (const auto& t : terms_) n.push_back(t->name());
    return n;
}

template <int Dim>
void Solver<Dim>::set_hook(StepHook<Dim>* hook) {
    hook_ = hook;
    hook_pairs_ = hook && hook->needs_boundary_pairs();
}

template <int Dim>
void Solver<Dim>::initialise() {
    compute_rates();
    check();
    if (hook_) {
        StepContext<Dim> ctx{p_, pairs_, kernel_, mat_, setup_.spacing, time_, step_};
        hook_->initialise(ctx);
    }
}

template <int Dim>
void Solver<Dim>::reorder() {
    // memory follows space: particles of one cell lie next to each other
    // support-wide cells whatever the skin, so the order (and with it every sum) does not
    // depend on the skin
    cells_.build(p_.x, setup_.domain, kernel_.support());
    p_.permute(cells_.sorted());
    cand_valid_ = false;  // indices changed
}

template <int Dim>
double Solver<Dim>::displacement_limit2() const {
    // a pair inside the support now was closer than support + 2 max|displacement| at the
    // search; 0.49 instead of 0.5 leaves room for rounding
    return 0.49 * 0.49 * skin_ * skin_;
}

template <int Dim>
bool Solver<Dim>::moved_from_candidates(std::size_t i, double limit2) const {
    Vec d = p_.x[i] - x_cand_[i];
    setup_.domain.min_image(d);
    return !(d.squaredNorm() < limit2);
}

template <int Dim>
bool Solver<Dim>::candidates_valid(bool fluid_only) const {
    if (!cand_valid_ || skin_ <= 0 || fluid_only != cand_fluid_only_ ||
        x_cand_.size() != p_.size() || kind_cand_ != p_.kind)
        return false;
    if (drift_checked_) return !drift_moved_;  // found by the step's drift
    const double limit2 = displacement_limit2();
    const std::size_t n = p_.size();
    bool moved = false;
#pragma omp parallel reduction(|| : moved)
    {
        const auto [lo, hi] = thread_share(pairs_.ranges, n);
        for (std::size_t i = lo; i < hi; ++i) moved = moved || moved_from_candidates(i, limit2);
    }
    return !moved;
}

template <int Dim>
void Solver<Dim>::update_pairs() {
    // wall-wall pairs: none unless a term or the hook reads them; a term reads them only for
    // walls next to fluid (Term::needs_boundary_pairs), the hook (heat in the substrate) for all
    const bool fluid_only = !(boundary_pairs_ || hook_pairs_);
    const bool near_fluid = boundary_pairs_ && !hook_pairs_;
    const double t0 = wall_now();
    const bool valid = candidates_valid(fluid_only);
    drift_checked_ = false;
    if (!valid) {
        cells_.build(p_.x, setup_.domain, kernel_.support() + skin_);
        cells_.candidates(p_.x, cand_, fluid_only ? &p_.kind : nullptr,
                          near_fluid ? &p_.kind : nullptr);
        x_cand_ = p_.x;
        kind_cand_ = p_.kind;
        cand_fluid_only_ = fluid_only;
        cand_valid_ = true;
        ++searches_;
    }
    const double t1 = wall_now();
    phases_.search += t1 - t0;
    cells_.pairs_from(cand_, p_.x, kernel_, pairs_);
    // the particle loops' own split: equal shares of the rates region's measured cost, with
    // the rows' pairs as weight
    pairs_.ranges = loop_split_.next(pairs_.offset.data(), p_.size(), omp_get_max_threads());
    phases_.pairs += wall_now() - t1;
}

template <int Dim>
void Solver<Dim>::compute_rates() {
    compute_rates(nullptr);
}

template <int Dim>
void Solver<Dim>::compute_rates(Kick* kick) {
    extremes_valid_ = false;
    update_pairs();
    StepContext<Dim> ctx{p_, pairs_, kernel_, mat_, setup_.spacing, time_, step_};
    const double t0 = wall_now();
    for (auto& t : terms_) t->prepare(ctx);
    wall_distance_ = ctx.has_wall_distance;
    wall_ratio_max_ = ctx.wall_ratio_max;
    const std::size_t n = p_.size();
    const auto& rt = rate_terms_;
    // One parallel region: the terms' per-particle preparation (Term::prepare_range), then the
    // rates. Each part splits the particles by its own measured cost (the preparation's falls
    // mostly on the walls, the rates' on the fluid; with one split for both, the barrier
    // between them would find each part unbalanced the other way): the rates by the loops'
    // ranges (PairList::ranges, which the kick and the drift take too), the preparation by
    // prepare_split_. Each rate is one particle's sum and each prepared value one particle's,
    // so the result does not depend on the splits.
    const int threads = omp_get_max_threads();
    const std::vector<std::size_t> prep = prepare_split_.next(pairs_.offset.data(), n, threads);
    double prepared = 0;  // wall time at the end of the preparation (thread 0)
#pragma omp parallel
    {
        const auto [lo, hi] = thread_share(pairs_.ranges, n);
        const auto [plo, phi] = thread_share(prep, n);
        const int t = omp_get_thread_num();
        const bool timed =
            loop_split_.busy.size() == static_cast<std::size_t>(omp_get_num_threads()) &&
            prepare_split_.busy.size() == loop_split_.busy.size() && omp_get_num_threads() > 1;
        double cpu0 = timed ? work_clock_seconds() : 0.0;
        // the time of this thread's range in the preparation, not the waits at the barriers
        auto barrier = [&] {
            if (timed) prepare_split_.busy[t] += work_clock_seconds() - cpu0;
#pragma omp barrier
            if (timed) cpu0 = work_clock_seconds();
        };
        for (auto& term : terms_) {
            if (term->prepare_reads_others()) barrier();
            term->prepare_range(ctx, plo, phi);
        }
        barrier();  // the rates read the prepared state of every particle
        if (t == 0) prepared = wall_now();
        for (std::size_t i = lo; i < hi; ++i) {
            Vec dv = Vec::Zero();
            double dr = 0;
            for (const Term<Dim>* term : rt) term->accumulate(ctx, i, dv, dr);
            p_.a[i] = is_fluid(p_.kind[i]) ? dv : Vec::Zero();
            p_.drho[i] = dr;
        }
        // With `kick`, the step's second half kick of this thread's particles follows in the
        // same parallel region, without a barrier: the other threads' rates still read the
        // predicted v and ρ, so the kicked ones go to the half-step arrays (read by no rate),
        // which are swapped in after the region.
        double a2 = 0, v2 = 0;
        bool bad = false;
        if (kick) {
            const double dt = kick->dt;
            for (std::size_t i = lo; i < hi; ++i) {
                rho_half_[i] = rho_half_[i] + 0.5 * dt * p_.drho[i];
                if (is_fluid(p_.kind[i])) {
                    v_half_[i] = v_half_[i] + 0.5 * dt * p_.a[i];
                    a2 = std::max(a2, p_.a[i].squaredNorm());
                    v2 = std::max(v2, v_half_[i].squaredNorm());
                } else {
                    v_half_[i] = p_.v[i];
                }
                bad = bad || broken(i, v_half_[i], rho_half_[i]);
            }
#pragma omp critical(spsim_solver_kick)
            {
                kick->a2 = std::max(kick->a2, a2);
                kick->v2 = std::max(kick->v2, v2);
                kick->bad = kick->bad || bad;
            }
        }
        // the rates loop's cost per particle differs most between kinds: it steers the next
        // split
        if (timed) loop_split_.busy[t] += work_clock_seconds() - cpu0;
    }
    phases_.prepare += prepared - t0;
    phases_.rates += wall_now() - prepared;
    // the viscous step limit reads what the preparation set (e.g. the mushy-zone viscosity)
    nu_max_ = 0;
    for (auto& term : terms_) nu_max_ = std::max(nu_max_, term->kinematic_viscosity(ctx));
}

template <int Dim>
typename Solver<Dim>::Vec Solver<Dim>::pair_force(std::size_t i, std::size_t k) const {
    // the terms only read the particles here; StepContext is the type prepare() writes through
    StepContext<Dim> ctx{const_cast<ParticleStore<Dim>&>(p_), pairs_, kernel_, mat_,
                         setup_.spacing, time_, step_, wall_distance_, wall_ratio_max_};
    Vec f = Vec::Zero();
    for (const Term<Dim>* t : rate_terms_) f += t->pair_force(ctx, i, k);
    return f;
}

template <int Dim>
void Solver<Dim>::update_extremes() const {
    double a2 = 0, v2 = 0;
    const std::size_t n = p_.size();
#pragma omp parallel for reduction(max : a2, v2) schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
        if (!is_fluid(p_.kind[i])) continue;
        a2 = std::max(a2, p_.a[i].squaredNorm());
        v2 = std::max(v2, p_.v[i].squaredNorm());
    }
    a2_max_ = a2;
    v2_max_ = v2;
    extremes_valid_ = true;
}

template <int Dim>
double Solver<Dim>::choose_dt() const {
    const double h = kernel_.h();
    double c_max = 0;
    for (const auto& m : mat_) c_max = std::max(c_max, m.sound_speed);
    if (!extremes_valid_) update_extremes();
    const double a2 = a2_max_, v2 = v2_max_;
    const StepLimits& L = setup_.limits;
    double dt = L.max_dt;
    if (c_max > 0) dt = std::min(dt, L.cfl * h / c_max);                    // eq. 2.31
    if (nu_max_ > 0) dt = std::min(dt, L.viscous * h * h / nu_max_);        // eq. 2.32
    if (a2 > 0) dt = std::min(dt, L.force * std::sqrt(h / std::sqrt(a2)));  // eq. 2.33
    if (v2 > 0) dt = std::min(dt, L.cell_fraction * step_cell_ / std::sqrt(v2));
    if (hook_) dt = std::min(dt, hook_->max_dt(p_));
    if (!(dt > 0) || !std::isfinite(dt))
        throw NumericalError("time step", "0 < dt < inf", std::to_string(dt), step_);
    return dt;
}

template <int Dim>
double Solver<Dim>::advance() {
    // reorder only here, between steps: the half-step arrays below must not be permuted under
    // their feet
    const double t0 = wall_now();
    if (setup_.reorder_interval > 0 && step_ % setup_.reorder_interval == 0) reorder();
    const double t1 = wall_now();
    phases_.reorder += t1 - t0;
    const double dt = choose_dt();
    const std::size_t n = p_.size();
    v_half_.resize(n);
    rho_half_.resize(n);
    // leapfrog (thesis eq. 2.30) as kick-drift-kick: half kick, drift, rates at the predicted
    // full-step state, second half kick
    // the drift also tells whether a particle moved far enough from its position at the
    // candidate search for the candidates to miss a pair (candidates_valid, in one pass)
    const bool check_drift = cand_valid_ && skin_ > 0 && x_cand_.size() == n;
    const double limit2 = check_drift ? displacement_limit2() : 0.0;
    bool moved = false;
#pragma omp parallel reduction(|| : moved)
    {
        const auto [lo, hi] = thread_share(pairs_.ranges, n);
        for (std::size_t i = lo; i < hi; ++i) {
            rho_half_[i] = p_.rho[i] + 0.5 * dt * p_.drho[i];
            p_.rho[i] = rho_half_[i] + 0.5 * dt * p_.drho[i];
            if (!is_fluid(p_.kind[i])) {
                v_half_[i] = Vec::Zero();
            } else {
                v_half_[i] = p_.v[i] + 0.5 * dt * p_.a[i];
                p_.x[i] += dt * v_half_[i];
                if (setup_.domain.any_periodic()) setup_.domain.wrap(p_.x[i]);
                p_.v[i] = v_half_[i] + 0.5 * dt * p_.a[i];
            }
            if (check_drift) moved = moved || moved_from_candidates(i, limit2);
        }
    }
    drift_checked_ = check_drift;
    drift_moved_ = moved;
    phases_.drift += wall_now() - t1;
    time_ += dt;
    dt_ = dt;
    ++step_;
    Kick kick;
    kick.dt = dt;
    compute_rates(&kick);
    // the kicked velocities and densities are the particles' now
    std::swap(p_.v, v_half_);
    std::swap(p_.rho, rho_half_);
    a2_max_ = kick.a2;
    v2_max_ = kick.v2;
    extremes_valid_ = true;
    if (kick.bad) check();
    if (hook_) {
        StepContext<Dim> ctx{p_, pairs_, kernel_, mat_, setup_.spacing, time_, step_};
        hook_->end_of_step(ctx, dt);
    }
    return dt;
}

template <int Dim>
bool Solver<Dim>::broken(std::size_t i) const {
    return broken(i, p_.v[i], p_.rho[i]);
}

template <int Dim>
bool Solver<Dim>::broken(std::size_t i, const Vec& v, double rho) const {
    const auto& dom = setup_.domain;
    if (!is_fluid(p_.kind[i])) return !std::isfinite(rho) || !(rho > 0);
    if (!p_.x[i].allFinite() || !v.allFinite() || !std::isfinite(rho) || !(rho > 0))
        return true;
    if (v.squaredNorm() > setup_.max_speed * setup_.max_speed) return true;
    for (int d = 0; d < Dim; ++d)
        if (!dom.periodic[d] && (p_.x[i][d] < dom.lo[d] || p_.x[i][d] > dom.hi[d])) return true;
    return in_wall(i) >= 0;
}

template <int Dim>
int Solver<Dim>::in_wall(std::size_t i) const {
    const auto& regions = setup_.wall_regions;
    for (std::size_t r = 0; r < regions.size(); ++r)
        if ((p_.x[i].array() > regions[r].first.array()).all() &&
            (p_.x[i].array() < regions[r].second.array()).all())
            return static_cast<int>(r);
    return -1;
}

template <int Dim>
void Solver<Dim>::check() const {
    const std::size_t n = p_.size();
    const auto& dom = setup_.domain;
    auto bad = [&](std::size_t i) { return broken(i); };
    bool any = false;
#pragma omp parallel for reduction(|| : any) schedule(static)
    for (std::size_t i = 0; i < n; ++i) any = any || bad(i);
    if (!any) return;
    for (std::size_t i = 0; i < n; ++i) {
        if (!bad(i)) continue;
        std::ostringstream who, limit, found;
        who.precision(6);
        who << "particle " << p_.id[i] << " ("
            << (is_fluid(p_.kind[i]) ? "fluid" : "boundary") << ") at (";
        for (int d = 0; d < Dim; ++d) who << (d ? ", " : "") << p_.x[i][d];
        who << ") m, t = " << time_ << " s";
        if (!p_.x[i].allFinite() || !p_.v[i].allFinite() || !std::isfinite(p_.rho[i])) {
            limit << "finite position, velocity and density";
            found << "v = (" << p_.v[i].transpose() << ") m/s, rho = " << p_.rho[i];
        } else if (!(p_.rho[i] > 0)) {
            limit << "density > 0";
            found << "rho = " << p_.rho[i] << " kg/m^3";
        } else if (p_.v[i].norm() > setup_.max_speed) {
            limit << "|v| <= " << setup_.max_speed << " m/s (exploding velocity)";
            found << "|v| = " << p_.v[i].norm() << " m/s";
        } else if (const int r = in_wall(i); r >= 0) {
            limit << "outside the wall region [" << setup_.wall_regions[r].first.transpose()
                  << "] - [" << setup_.wall_regions[r].second.transpose()
                  << "] m (particle passed through a wall)";
            found << "x = (" << p_.x[i].transpose() << ") m";
        } else {
            limit << "inside the domain [" << dom.lo.transpose() << "] - [" << dom.hi.transpose()
                  << "] m (particle left the domain)";
            found << "x = (" << p_.x[i].transpose() << ") m";
        }
        throw NumericalError(who.str(), limit.str(), found.str(), step_);
    }
}

template <int Dim>
Diagnostics Solver<Dim>::diagnostics() const {
    Diagnostics d;
    d.time = time_;
    d.step = step_;
    d.dt = dt_;
    double ke = 0, mass = 0, v2 = 0, err = 0;
    const std::size_t n = p_.size();
#pragma omp parallel for reduction(+ : ke, mass) reduction(max : v2, err) schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
        if (!is_fluid(p_.kind[i])) continue;
        const double s2 = p_.v[i].squaredNorm();
        ke += 0.5 * p_.mass[i] * s2;
        mass += p_.mass[i];
        v2 = std::max(v2, s2);
        const double r0 = mat_[p_.material[i]].rest_density;
        err = std::max(err, std::abs(p_.rho[i] - r0) / r0);
    }
    d.kinetic_energy = ke;
    d.mass = mass;
    d.max_speed = std::sqrt(v2);
    d.max_density_error = err;
    return d;
}

template <int Dim>
void Solver<Dim>::write_checkpoint(const std::filesystem::path& path) const {
    h5::File f = h5::File::create(path);
    const h5::Group root = f.root();
    root.set_attr("format", "spsim-sph-checkpoint");
    root.set_attr("dimension", static_cast<std::int64_t>(Dim));
    root.set_attr("time", time_);
    root.set_attr("step", static_cast<std::int64_t>(step_));
    root.set_attr("last_dt", dt_);
    p_.write_h5(root.create_group("particles"));
    f.commit();
}

template <int Dim>
void Solver<Dim>::read_checkpoint(const std::filesystem::path& path) {
    const h5::File f = h5::File::open(path);
    const h5::Group root = f.root();
    if (!root.has_attr("format") || root.attr_string("format") != "spsim-sph-checkpoint")
        throw IoError(path.string(), "an spsim SPH checkpoint", "another HDF5 file");
    if (root.attr_int("dimension") != Dim)
        throw IoError(path.string(), "a " + std::to_string(Dim) + "D checkpoint",
                      std::to_string(root.attr_int("dimension")) + "D");
    time_ = root.attr_double("time");
    step_ = root.attr_int("step");
    dt_ = root.attr_double("last_dt");
    p_.read_h5(root.group("particles"));
    extremes_valid_ = false;
    // the pair list and ν_max are not part of the state: rebuild them without touching the
    // stored rates (a, dρ/dt), which the next step's first kick needs exactly
    cand_valid_ = false;
    update_pairs();
    StepContext<Dim> ctx{p_, pairs_, kernel_, mat_, setup_.spacing, time_, step_};
    nu_max_ = 0;
    for (auto& t : terms_) nu_max_ = std::max(nu_max_, t->kinematic_viscosity(ctx));
}

template class Solver<2>;
template class Solver<3>;

}  // namespace spsim::impact
