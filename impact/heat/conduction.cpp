// SPH heat conduction with phase change: Cleary & Monaghan (1999) conduction sum, enthalpy
// (Cao et al. 1989) and effective-heat-capacity methods (thesis 2.65–2.76), explicit and
// implicit (backward Euler + enthalpy iterations) steps. See conduction.hpp.
#include "spsim/impact/heat/conduction.hpp"

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <Eigen/IterativeLinearSolvers>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <unordered_map>

#include "spsim/core/errors.hpp"
#include "spsim/impact/kernels.hpp"

namespace spsim::impact::heat {

namespace {
// Loops shorter than this run serially: an OpenMP region costs more than it saves there
// (and far more when another process holds a core and the threads spin at the barrier).
constexpr std::ptrdiff_t kParallelMin = 8192;
}  // namespace

// ------------------------------------------------------------------------------- particles
void HeatParticles::add(const std::array<double, 3>& pos, double m, double rho, int mat, Kind k,
                        double t) {
    x.insert(x.end(), pos.begin(), pos.end());
    mass.push_back(m);
    density.push_back(rho);
    material.push_back(mat);
    kind.push_back(k);
    temperature.push_back(t);
    enthalpy.push_back(0.0);
    liquid_fraction.push_back(0.0);
    frozen.push_back(0);
}

std::size_t HeatParticles::bytes() const {
    return x.capacity() * sizeof(double) + mass.capacity() * sizeof(double) +
           density.capacity() * sizeof(double) + material.capacity() * sizeof(int) +
           kind.capacity() * sizeof(Kind) + temperature.capacity() * sizeof(double) +
           enthalpy.capacity() * sizeof(double) + liquid_fraction.capacity() * sizeof(double) +
           frozen.capacity();
}

void add_lattice(HeatParticles& p, const std::array<double, 3>& lo,
                 const std::array<double, 3>& hi, double dx, double density, int material,
                 Kind kind, double temperature) {
    std::array<int, 3> n{1, 1, 1};
    for (int d = 0; d < p.dim; ++d)
        n[d] = std::max(0, static_cast<int>(std::lround((hi[d] - lo[d]) / dx)));
    const double vol = std::pow(dx, p.dim);
    for (int k = 0; k < n[2]; ++k)
        for (int j = 0; j < n[1]; ++j)
            for (int i = 0; i < n[0]; ++i) {
                std::array<double, 3> pos{0, 0, 0};
                const int idx[3] = {i, j, k};
                for (int d = 0; d < p.dim; ++d) pos[d] = lo[d] + (idx[d] + 0.5) * dx;
                p.add(pos, density * vol, density, material, kind, temperature);
            }
}

std::string ConductionDiagnostics::summary(JumpPolicy policy) const {
    std::ostringstream s;
    if (policy == JumpPolicy::correct)
        s << "jump-across policy: correct (enthalpy correction); " << interval_crossings
          << " interval crossings corrected, " << interval_jumps << " full jumps";
    else
        s << "jump-across policy: limit (step reduction); " << limited_steps
          << " steps shortened, " << interval_jumps << " full jumps detected";
    if (enthalpy_iterations > 0)
        s << "; implicit enthalpy iterations " << enthalpy_iterations << " (max "
          << max_iterations_in_step << " in a step)";
    return s.str();
}

// ------------------------------------------------------------------------------- kernels
// Cubic B-spline (Monaghan & Lattanzio 1985) and Wendland C2 (Wendland 1995; the "Meng et al."
// kernel of thesis table 3.1), both with support 2h.
// Johnson quadratic (Johnson, Stryk & Beissel 1996) and the quintic spline (Morris 1996),
// support 2h and 3h, are the flow solver's (impact/kernels.hpp), used through flow_kernel.
namespace {
std::optional<KernelType> flow_type(const std::string& name) {
    if (name == "johnson-quadratic") return KernelType::johnson_quadratic;
    if (name == "quintic-spline") return KernelType::quintic_spline;
    return std::nullopt;
}
template <int D>
double flow_kernel(KernelType t, double h, double r, bool derivative) {
    const impact::Kernel<D> k(t, h);
    return derivative ? k.dw(r) : k.w(r);
}
double flow_kernel(KernelType t, int dim, double h, double r, bool derivative) {
    if (dim == 1) return flow_kernel<1>(t, h, r, derivative);
    if (dim == 2) return flow_kernel<2>(t, h, r, derivative);
    return flow_kernel<3>(t, h, r, derivative);
}
}  // namespace

Kernel Kernel::make(const std::string& name, int dim, double h) {
    if (name != "cubic-spline" && name != "wendland-c2" && !flow_type(name))
        throw ConfigError("<heat kernels>", 0, "kernel", name,
                          "must be one of cubic-spline, wendland-c2, johnson-quadratic, "
                          "quintic-spline");
    if (dim < 1 || dim > 3) throw ConfigError("<heat kernels>", 0, "dim", std::to_string(dim),
                                              "must be 1, 2 or 3");
    return Kernel{name, dim, h};
}

double Kernel::support() const { return (name == "quintic-spline" ? 3.0 : 2.0) * h; }

double Kernel::w(double r) const {
    if (const auto t = flow_type(name)) return flow_kernel(*t, dim, h, r, false);
    const double q = r / h;
    const double pi = std::numbers::pi;
    if (name == "cubic-spline") {
        const double s = dim == 1 ? 2.0 / (3.0 * h)
                         : dim == 2 ? 10.0 / (7.0 * pi * h * h)
                                    : 1.0 / (pi * h * h * h);
        if (q < 1.0) return s * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
        if (q < 2.0) return s * 0.25 * std::pow(2.0 - q, 3);
        return 0.0;
    }
    if (q >= 2.0) return 0.0;
    const double u = 1.0 - 0.5 * q;
    if (dim == 1) return 5.0 / (8.0 * h) * u * u * u * (1.5 * q + 1.0);
    const double s = dim == 2 ? 7.0 / (4.0 * pi * h * h) : 21.0 / (16.0 * pi * h * h * h);
    return s * u * u * u * u * (2.0 * q + 1.0);
}

double Kernel::dwdr(double r) const {
    if (const auto t = flow_type(name)) return flow_kernel(*t, dim, h, r, true);
    const double q = r / h;
    const double pi = std::numbers::pi;
    if (name == "cubic-spline") {
        const double s = dim == 1 ? 2.0 / (3.0 * h)
                         : dim == 2 ? 10.0 / (7.0 * pi * h * h)
                                    : 1.0 / (pi * h * h * h);
        if (q < 1.0) return s / h * (-3.0 * q + 2.25 * q * q);
        if (q < 2.0) return -s / h * 0.75 * (2.0 - q) * (2.0 - q);
        return 0.0;
    }
    if (q >= 2.0) return 0.0;
    const double u = 1.0 - 0.5 * q;
    if (dim == 1) return 5.0 / (8.0 * h) / h * (-3.0 * q * u * u);
    const double s = dim == 2 ? 7.0 / (4.0 * pi * h * h) : 21.0 / (16.0 * pi * h * h * h);
    return s / h * (-5.0 * q * u * u * u);
}

// ------------------------------------------------------------------------------- solver
struct ConductionSolver::Implicit {
    using Matrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;
    std::vector<int> unknown;   // particle -> row, −1 for fixed walls
    std::vector<int> particle;  // row -> particle
    // The matrix pattern, built at the first step (the particles do not move): the value index
    // of every diagonal entry, of (ri, rj) and (rj, ri) for every pair of unknowns, and of every
    // mirrored-wall entry in the order the assembly meets them. Row-major, so that Eigen's
    // products with a vector (the Krylov solvers' work) run on the OpenMP threads.
    bool pattern = false;
    Matrix a, kdt, jac;
    std::vector<int> diag, off_ij, off_ji, mirror_pos;
    // For the assembly in gather form: the pairs of each particle in increasing pair index
    // (pairs_of[pairs_start[i] ..]), where pair k's mirrored-wall entries start in mirror_pos,
    // and the pairs' weights w_ij dt of the step.
    std::vector<int> pairs_start, pairs_of, mirror_first;
    std::vector<double> w;
};

ConductionSolver::ConductionSolver(HeatParticles& particles, std::vector<PhaseProperties> materials,
                                   std::unique_ptr<LatentHeatMethod> method,
                                   ConductionOptions options)
    : p_(particles), materials_(std::move(materials)), method_(std::move(method)),
      opt_(std::move(options)) {
    if (!(opt_.smoothing_length > 0.0))
        throw ConfigError("<heat solver>", 0, "smoothing_length",
                          std::to_string(opt_.smoothing_length), "must be > 0");
    kernel_ = Kernel::make(opt_.kernel, p_.dim, opt_.smoothing_length);
    eta2_ = opt_.eta2_factor * opt_.smoothing_length * opt_.smoothing_length;
    const std::size_t n = p_.size();
    volume_.resize(n);
    latent_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        if (p_.material[i] < 0 || static_cast<std::size_t>(p_.material[i]) >= materials_.size())
            throw ConfigError("<heat solver>", 0, "material", std::to_string(p_.material[i]),
                              "must index the solver's materials");
        volume_[i] = p_.mass[i] / p_.density[i];
        latent_[i] = materials_[static_cast<std::size_t>(p_.material[i])].has_phase_change() &&
                     p_.kind[i] != Kind::wall_fixed;
    }
    for (std::size_t i = 0; i < n; ++i) set_temperature(i, p_.temperature[i]);
    if (opt_.lattice_correction && n > 0) {
        // L = −Σ_j V_j x_1² F(r) over a perfect lattice is the sum's value for T = x_1²/2
        // (∇²T = 1); the factor 1/L makes it exact there.
        const double dx = std::pow(volume_[0], 1.0 / p_.dim);
        const int m = static_cast<int>(std::ceil(kernel_.support() / dx)) + 1;
        const int my = p_.dim >= 2 ? m : 0, mz = p_.dim >= 3 ? m : 0;
        double l = 0.0;
        for (int c = -mz; c <= mz; ++c)
            for (int b = -my; b <= my; ++b)
                for (int a = -m; a <= m; ++a) {
                    if (a == 0 && b == 0 && c == 0) continue;
                    const double x1 = a * dx, r = dx * std::sqrt(double(a * a + b * b + c * c));
                    if (r >= kernel_.support()) continue;
                    l -= std::pow(dx, p_.dim) * x1 * x1 * kernel_.dwdr(r) * r / (r * r + eta2_);
                }
        if (l > 0) lattice_factor_ = 1.0 / l;
    }
    build_pairs();
    // Neighbour lists over the pairs (gather form: each particle sums its own pairs, in a
    // fixed order, so the sums do not depend on the number of threads).
    nb_start_.assign(n + 1, 0);
    for (std::size_t k = 0; k < pi_.size(); ++k) {
        ++nb_start_[static_cast<std::size_t>(pi_[k]) + 1];
        ++nb_start_[static_cast<std::size_t>(pj_[k]) + 1];
    }
    for (std::size_t i = 0; i < n; ++i) nb_start_[i + 1] += nb_start_[i];
    nb_pair_.resize(2 * pi_.size());
    {
        std::vector<int> fill(nb_start_.begin(), nb_start_.end() - 1);
        for (std::size_t k = 0; k < pi_.size(); ++k) {
            nb_pair_[static_cast<std::size_t>(fill[static_cast<std::size_t>(pi_[k])]++)] = static_cast<int>(k);
            nb_pair_[static_cast<std::size_t>(fill[static_cast<std::size_t>(pj_[k])]++)] = static_cast<int>(k);
        }
    }
    for (const auto& m : materials_)
        if (m.k_temperature_coefficient != 0.0) kirchhoff_ = true;
    if (kirchhoff_) {
        pair_kirchhoff_.resize(pi_.size());
        for (std::size_t k = 0; k < pi_.size(); ++k) {
            const int a = p_.material[static_cast<std::size_t>(pi_[k])];
            const int b = p_.material[static_cast<std::size_t>(pj_[k])];
            pair_kirchhoff_[k] =
                a == b && materials_[static_cast<std::size_t>(a)].k_temperature_coefficient != 0.0;
        }
    }
    update_conductivity();
    imp_ = std::make_unique<Implicit>();
}

ConductionSolver::~ConductionSolver() = default;

bool ConductionSolver::has_latent(std::size_t i) const { return latent_[i] != 0; }

void ConductionSolver::set_temperature(std::size_t i, double t) {
    const auto& m = materials_[static_cast<std::size_t>(p_.material[i])];
    p_.temperature[i] = t;
    p_.enthalpy[i] = method_->enthalpy(m, t);
    p_.liquid_fraction[i] = method_->liquid_fraction(m, p_.enthalpy[i]);
    p_.frozen[i] = m.has_phase_change() && p_.liquid_fraction[i] <= 0.0;
}

void ConductionSolver::set_enthalpy(std::size_t i, double h) {
    p_.enthalpy[i] = h;
    sync_from_enthalpy(i);
}

void ConductionSolver::sync_from_enthalpy(std::size_t i) {
    const auto& m = materials_[static_cast<std::size_t>(p_.material[i])];
    p_.temperature[i] = method_->temperature(m, p_.enthalpy[i]);
    p_.liquid_fraction[i] = method_->liquid_fraction(m, p_.enthalpy[i]);
    p_.frozen[i] = m.has_phase_change() && p_.liquid_fraction[i] <= 0.0;
}

void ConductionSolver::build_pairs() {
    // Cell-linked list with cells of the kernel support; the lattice is static, so once.
    const std::size_t n = p_.size();
    const double cell = kernel_.support();
    const int dim = p_.dim;
    std::array<double, 3> lo{std::numeric_limits<double>::infinity(),
                             std::numeric_limits<double>::infinity(),
                             std::numeric_limits<double>::infinity()};
    for (std::size_t i = 0; i < n; ++i)
        for (int d = 0; d < 3; ++d) lo[d] = std::min(lo[d], p_.x[3 * i + d]);
    auto key = [&](std::size_t i) {
        std::array<std::int64_t, 3> c{0, 0, 0};
        for (int d = 0; d < dim; ++d)
            c[d] = static_cast<std::int64_t>(std::floor((p_.x[3 * i + d] - lo[d]) / cell));
        return c;
    };
    auto pack = [](std::int64_t a, std::int64_t b, std::int64_t c) {
        return (a * 2097152 + b) * 2097152 + c;
    };
    std::unordered_map<std::int64_t, std::vector<int>> cells;
    for (std::size_t i = 0; i < n; ++i) {
        const auto c = key(i);
        cells[pack(c[0], c[1], c[2])].push_back(static_cast<int>(i));
    }
    const double rc2 = cell * cell;
    const int ry = dim >= 2 ? 1 : 0, rz = dim >= 3 ? 1 : 0;
    for (std::size_t i = 0; i < n; ++i) {
        const auto c = key(i);
        for (int dz = -rz; dz <= rz; ++dz)
            for (int dy = -ry; dy <= ry; ++dy)
                for (int dxc = -1; dxc <= 1; ++dxc) {
                    const auto it = cells.find(pack(c[0] + dxc, c[1] + dy, c[2] + dz));
                    if (it == cells.end()) continue;
                    for (const int j : it->second) {
                        if (j <= static_cast<int>(i)) continue;
                        double xij[3], r2 = 0;
                        for (int d = 0; d < 3; ++d) {
                            xij[d] = p_.x[3 * i + d] - p_.x[3 * static_cast<std::size_t>(j) + d];
                            r2 += xij[d] * xij[d];
                        }
                        if (r2 >= rc2 || r2 <= 0.0) continue;
                        // Pairs between two fixed walls never matter.
                        if (p_.kind[i] == Kind::wall_fixed &&
                            p_.kind[static_cast<std::size_t>(j)] == Kind::wall_fixed)
                            continue;
                        const double r = std::sqrt(r2);
                        const double dw = kernel_.dwdr(r);
                        pi_.push_back(static_cast<int>(i));
                        pj_.push_back(j);
                        pw_.push_back(kernel_.w(r));
                        for (int d = 0; d < 3; ++d) pg_.push_back(dw * xij[d] / r);
                        // x_ij·∇_iW_ij/(r² + η²), times the lattice factor
                        pf_.push_back(lattice_factor_ * dw * r / (r2 + eta2_));
                    }
                }
    }
}

std::size_t ConductionSolver::set_mirror_walls(const std::array<double, 3>& lo,
                                              const std::array<double, 3>& hi, double dx) {
    const std::size_t n = p_.size();
    auto cell = [&](const double* x) {
        std::array<std::int64_t, 3> c{0, 0, 0};
        for (int d = 0; d < p_.dim; ++d) c[d] = std::llround(x[d] / (0.5 * dx));
        return (c[0] * 4194304 + c[1]) * 4194304 + c[2];
    };
    std::unordered_map<std::int64_t, int> index;
    for (std::size_t i = 0; i < n; ++i)
        if (p_.kind[i] != Kind::wall_fixed) index[cell(&p_.x[3 * i])] = static_cast<int>(i);
    mirror_start_.assign(n + 1, 0);
    mirror_idx_.clear();
    mirror_w_.clear();
    wall_base_.assign(p_.temperature.begin(), p_.temperature.end());
    std::size_t count = 0;
    for (std::size_t i = 0; i < n; ++i) {
        mirror_start_[i] = static_cast<int>(mirror_idx_.size());
        if (p_.kind[i] != Kind::wall_fixed) continue;
        double y[3] = {p_.x[3 * i], p_.x[3 * i + 1], p_.x[3 * i + 2]};
        double s = 1.0;
        for (int d = 0; d < p_.dim; ++d) {
            if (y[d] < lo[d]) { y[d] = 2 * lo[d] - y[d]; s = -s; }
            else if (y[d] > hi[d]) { y[d] = 2 * hi[d] - y[d]; s = -s; }
        }
        const auto it = index.find(cell(y));
        if (it == index.end()) continue;
        mirror_idx_.push_back(it->second);
        mirror_w_.push_back(s);
        ++count;
    }
    mirror_start_[n] = static_cast<int>(mirror_idx_.size());
    imp_->pattern = false;  // the implicit matrix gains the mirror entries
    update_mirrors();
    return count;
}

std::size_t ConductionSolver::set_sphere_mirror_walls(const std::array<double, 3>& centre,
                                                     double radius) {
    const std::size_t n = p_.size();
    const int dim = p_.dim;
    // Conducting particles in a hash of cells of the kernel support.
    const double cell = kernel_.support();
    auto key = [&](const double* x) {
        std::array<std::int64_t, 3> c{0, 0, 0};
        for (int d = 0; d < dim; ++d) c[d] = static_cast<std::int64_t>(std::floor(x[d] / cell));
        return c;
    };
    auto pack = [](std::int64_t a, std::int64_t b, std::int64_t c) {
        return ((a + 1048576) * 2097152 + (b + 1048576)) * 2097152 + (c + 1048576);
    };
    std::unordered_map<std::int64_t, std::vector<int>> cells;
    for (std::size_t i = 0; i < n; ++i)
        if (p_.kind[i] != Kind::wall_fixed) {
            const auto c = key(&p_.x[3 * i]);
            cells[pack(c[0], c[1], c[2])].push_back(static_cast<int>(i));
        }
    mirror_start_.assign(n + 1, 0);
    mirror_idx_.clear();
    mirror_w_.clear();
    wall_base_.assign(p_.temperature.begin(), p_.temperature.end());
    std::size_t count = 0;
    const int np = dim + 1;
    for (std::size_t i = 0; i < n; ++i) {
        mirror_start_[i] = static_cast<int>(mirror_idx_.size());
        if (p_.kind[i] != Kind::wall_fixed) continue;
        double r = 0.0;
        for (int d = 0; d < dim; ++d) r += std::pow(p_.x[3 * i + d] - centre[d], 2);
        r = std::sqrt(r);
        if (!(r > radius) || r >= 2.0 * radius) continue;
        double y[3] = {0, 0, 0};
        for (int d = 0; d < dim; ++d)
            y[d] = centre[d] + (p_.x[3 * i + d] - centre[d]) * (2.0 * radius - r) / r;
        // Linear MLS: weights w_k = W_k p_kᵀ M⁻¹ e_0 with p_k = (1, x_k − y), M = Σ W_k p_k p_kᵀ.
        const auto c = key(y);
        std::vector<int> nb;
        std::vector<double> wk;
        Eigen::Matrix4d mm = Eigen::Matrix4d::Zero();
        const int rz = dim >= 3 ? 1 : 0, ry = dim >= 2 ? 1 : 0;
        for (int dz = -rz; dz <= rz; ++dz)
            for (int dy = -ry; dy <= ry; ++dy)
                for (int dxc = -1; dxc <= 1; ++dxc) {
                    const auto it = cells.find(pack(c[0] + dxc, c[1] + dy, c[2] + dz));
                    if (it == cells.end()) continue;
                    for (const int k : it->second) {
                        Eigen::Vector4d pk = Eigen::Vector4d::Zero();
                        pk[0] = 1.0;
                        double rk = 0.0;
                        for (int d = 0; d < dim; ++d) {
                            pk[d + 1] = p_.x[3 * static_cast<std::size_t>(k) + d] - y[d];
                            rk += pk[d + 1] * pk[d + 1];
                        }
                        const double w = kernel_.w(std::sqrt(rk));
                        if (w <= 0.0) continue;
                        nb.push_back(k);
                        wk.push_back(w);
                        mm += w * pk * pk.transpose();
                    }
                }
        if (nb.size() < static_cast<std::size_t>(np) + 1) continue;
        Eigen::MatrixXd msub = mm.topLeftCorner(np, np);
        Eigen::VectorXd e0 = Eigen::VectorXd::Zero(np);
        e0[0] = 1.0;
        const Eigen::VectorXd a = msub.ldlt().solve(e0);
        for (std::size_t q = 0; q < nb.size(); ++q) {
            Eigen::VectorXd pk = Eigen::VectorXd::Zero(np);
            pk[0] = 1.0;
            for (int d = 0; d < dim; ++d) pk[d + 1] = p_.x[3 * static_cast<std::size_t>(nb[q]) + d] - y[d];
            mirror_idx_.push_back(nb[q]);
            mirror_w_.push_back(-wk[q] * pk.dot(a));  // antisymmetric: sign −1
        }
        ++count;
    }
    mirror_start_[n] = static_cast<int>(mirror_idx_.size());
    imp_->pattern = false;  // the implicit matrix gains the mirror entries
    update_mirrors();
    return count;
}

void ConductionSolver::update_mirrors() {
    if (mirror_start_.empty()) return;
    const auto n = static_cast<std::ptrdiff_t>(p_.size());
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
    for (std::ptrdiff_t ii = 0; ii < n; ++ii) {
        const auto i = static_cast<std::size_t>(ii);
        const int e0 = mirror_start_[i], e1 = mirror_start_[i + 1];
        if (e0 == e1) continue;
        const double tb = wall_base_[i];
        double t = tb;
        for (int e = e0; e < e1; ++e)
            t += mirror_w_[static_cast<std::size_t>(e)] *
                 (p_.temperature[static_cast<std::size_t>(mirror_idx_[static_cast<std::size_t>(e)])] - tb);
        p_.temperature[i] = t;
    }
}

void ConductionSolver::update_conductivity() {
    const std::size_t n = p_.size();
    k_.resize(n);
    if (kirchhoff_) {
        kp_.resize(n);
        g_.resize(n);
    }
    const auto nn = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static) if (nn >= kParallelMin)
    for (std::ptrdiff_t ii = 0; ii < nn; ++ii) {
        const auto i = static_cast<std::size_t>(ii);
        const auto& m = materials_[static_cast<std::size_t>(p_.material[i])];
        if (!kirchhoff_) {
            k_[i] = m.conductivity(p_.liquid_fraction[i]);
            continue;
        }
        kp_[i] = m.conductivity(p_.liquid_fraction[i]);
        k_[i] = m.conductivity(p_.liquid_fraction[i], p_.temperature[i]);
        g_[i] = m.kirchhoff(p_.temperature[i]);
    }
}

void ConductionSolver::conduction_rate(std::vector<double>& rate) const {
    const std::size_t n = p_.size();
    rate.assign(n, 0.0);
    const auto& T = p_.temperature;
    // Pass 1, over pairs: the common factor f_ij = 4 kij (Ti − Tj) F_ij/(ρi ρj), once per pair
    // (Kirchhoff pairs: 4 kij (G_i − G_j) F_ij/(ρi ρj) with the phase conductivities).
    // Pass 2, gather: rate_i = Σ_j m_j f_ij (f_ji = −f_ij): every particle sums its own pairs in
    // a fixed order, so there are no races and any number of threads gives the same numbers;
    // m_i rate_i + m_j rate_j = 0 pair by pair.
    const auto np = static_cast<std::ptrdiff_t>(pi_.size());
    const auto pair_flux = [&](std::size_t k, std::size_t i, std::size_t j) {
        double kij, d;
        if (kirchhoff_ && pair_kirchhoff_[k]) {
            kij = kp_[i] * kp_[j] / (kp_[i] + kp_[j]);
            d = g_[i] - g_[j];
        } else {
            kij = k_[i] * k_[j] / (k_[i] + k_[j]);
            d = T[i] - T[j];
        }
        return 4.0 * kij * d * pf_[k] / (p_.density[i] * p_.density[j]);
    };
    if (np < kParallelMin) {
        // Small sets run serially: one scatter pass over the pairs (the choice depends on the
        // size only, never on the thread count).
        for (std::size_t k = 0; k < pi_.size(); ++k) {
            const auto i = static_cast<std::size_t>(pi_[k]);
            const auto j = static_cast<std::size_t>(pj_[k]);
            const double f = pair_flux(k, i, j);
            rate[i] += p_.mass[j] * f;
            rate[j] -= p_.mass[i] * f;
        }
        return;
    }
    auto& flux = const_cast<std::vector<double>&>(flux_);
    flux.resize(pi_.size());
#pragma omp parallel for schedule(static) if (np >= kParallelMin)
    for (std::ptrdiff_t kk = 0; kk < np; ++kk) {
        const auto k = static_cast<std::size_t>(kk);
        const auto i = static_cast<std::size_t>(pi_[k]);
        const auto j = static_cast<std::size_t>(pj_[k]);
        flux[k] = pair_flux(k, i, j);
    }
    const auto nn = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static) if (nn >= kParallelMin)
    for (std::ptrdiff_t ii = 0; ii < nn; ++ii) {
        const auto i = static_cast<std::size_t>(ii);
        double sum = 0.0;
        for (int e = nb_start_[i]; e < nb_start_[i + 1]; ++e) {
            const auto k = static_cast<std::size_t>(nb_pair_[static_cast<std::size_t>(e)]);
            const auto a = static_cast<std::size_t>(pi_[k]);
            if (a == i) sum += p_.mass[static_cast<std::size_t>(pj_[k])] * flux[k];
            else sum -= p_.mass[a] * flux[k];
        }
        rate[i] = sum;
    }
}

double ConductionSolver::stable_dt() const {
    // Δt ≤ cfl ρ C h²/k per particle (C the smallest sensible capacity of its material).
    double dt = std::numeric_limits<double>::infinity();
    const double h2 = opt_.smoothing_length * opt_.smoothing_length;
    for (std::size_t i = 0; i < p_.size(); ++i) {
        if (p_.kind[i] == Kind::wall_fixed) continue;
        const auto& m = materials_[static_cast<std::size_t>(p_.material[i])];
        const double c = std::min(m.cs, m.cl);
        double k = std::max(m.ks, m.kl);
        if (m.k_temperature_coefficient != 0.0) {
            // k(T) over the temperatures present (walls included: the range the run can reach).
            double du = 0.0;
            for (std::size_t q = 0; q < p_.size(); ++q)
                du = std::max(du, std::abs(p_.temperature[q] - m.k_reference_temperature));
            k *= 1.0 + std::abs(m.k_temperature_coefficient) * du;
        }
        dt = std::min(dt, opt_.cfl * p_.density[i] * c * h2 / k);
    }
    return dt;
}

double ConductionSolver::step_size() const {
    if (opt_.integration == Integration::implicit_euler)
        return opt_.implicit_dt > 0 ? opt_.implicit_dt : 100.0 * stable_dt();
    return stable_dt();
}

void ConductionSolver::step(double dt) {
    if (opt_.integration == Integration::implicit_euler) implicit_step(dt);
    else explicit_step(dt);
    time_ += dt;
    ++diag_.steps;
}

void ConductionSolver::advance_to(double t) {
    const double h = step_size();
    while (time_ < t * (1.0 - 1e-12)) {
        const double dt = std::min(h, t - time_);
        step(dt);
    }
}

double ConductionSolver::total_energy() const {
    double e = 0.0;
    for (std::size_t i = 0; i < p_.size(); ++i)
        if (p_.kind[i] != Kind::wall_fixed) e += p_.mass[i] * p_.enthalpy[i];
    return e;
}

std::size_t ConductionSolver::reconstruct_front() {
    // A mushy particle i of a pure substance (0 < α < 1, T = Tm) holds the front inside its
    // volume: solid fraction β = 1 − α on the cold side, so the front plane lies at
    // x_f = x_i − s n with s = (α − ½) Δx and n = ∇T/|∇T| (solid → liquid). Its temperature at
    // x_i is then not Tm but Tm + G s, G the slope of T on the side x_i lies on (liquid for
    // s > 0, solid for s < 0), fitted through (x_f, Tm) to the neighbours of that phase:
    // G = Σ W_ij (T_j − Tm) d_j / Σ W_ij d_j², d_j = (x_j − x_f)·n.
    const std::size_t n = p_.size();
    front_idx_.clear();
    front_t_.clear();
    front_n_.clear();
    front_x_.clear();
    const double dx_scale = 1.0 / p_.dim;
    for (std::size_t i = 0; i < n; ++i) {
        if (!latent_[i]) continue;
        const double a = p_.liquid_fraction[i];
        if (!(a > 0.0 && a < 1.0)) continue;
        const auto& m = materials_[static_cast<std::size_t>(p_.material[i])];
        if (method_->interval_high(m) > method_->interval_low(m)) continue;  // not pinned
        const double tm = p_.temperature[i];
        double g[3] = {0, 0, 0};
        for (int e = nb_start_[i]; e < nb_start_[i + 1]; ++e) {
            const auto k = static_cast<std::size_t>(nb_pair_[static_cast<std::size_t>(e)]);
            const bool first = static_cast<std::size_t>(pi_[k]) == i;
            const auto j = first ? static_cast<std::size_t>(pj_[k]) : static_cast<std::size_t>(pi_[k]);
            const double sg = first ? 1.0 : -1.0;
            for (int d = 0; d < 3; ++d)
                g[d] += volume_[j] * (p_.temperature[j] - tm) * sg * pg_[3 * k + d];
        }
        const double gn = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
        if (!(gn > 0.0)) continue;
        for (double& c : g) c /= gn;
        const double s = (a - 0.5) * std::pow(volume_[i], dx_scale);
        double num = 0.0, den = 0.0;
        for (int e = nb_start_[i]; e < nb_start_[i + 1]; ++e) {
            const auto k = static_cast<std::size_t>(nb_pair_[static_cast<std::size_t>(e)]);
            const auto j = static_cast<std::size_t>(pi_[k]) == i ? static_cast<std::size_t>(pj_[k])
                                                                  : static_cast<std::size_t>(pi_[k]);
            const double tj = p_.temperature[j];
            // the neighbours of the phase x_i lies in: liquid (T > Tm) for s > 0, else solid
            if (s > 0 ? !(tj > tm) : !(tj < tm)) continue;
            double d = s;
            for (int c = 0; c < 3; ++c) d += (p_.x[3 * j + c] - p_.x[3 * i + c]) * g[c];
            if (s > 0 ? !(d > 0) : !(d < 0)) continue;
            num += pw_[k] * (tj - tm) * d;
            den += pw_[k] * d * d;
        }
        if (!(den > 0.0)) continue;
        front_idx_.push_back(i);
        front_t_.push_back(tm + num / den * s);
        for (int c = 0; c < 3; ++c) {
            front_n_.push_back(g[c]);
            front_x_.push_back(p_.x[3 * i + c] - s * g[c]);
        }
    }
    return front_idx_.size();
}

void ConductionSolver::split_front_pairs(std::vector<double>& rate) {
    // The conduction sum smooths the slope discontinuity of T at the front over the kernel
    // support: a liquid particle within 2h of the front exchanges heat directly with a solid
    // one across it, so part of the front's latent-heat sink, (k∇T)_s − (k∇T)_l, is taken
    // from the sensible heat of the particles beside the front (measured: the 1D two-phase
    // front lags by ≈ 0.11 h). Every pair (i, j) whose segment crosses the front plane of a
    // mushy particle m, at x_i + θ (x_j − x_i), conducts instead on each side to the front at
    // Tm: i gets 4 m_j (k_i/2)(T_i − Tm)/θ F_ij/(ρ_i ρ_j), j the same with (1 − θ), and m the
    // difference, so energy stays conserved and the front's heat goes to the particle that
    // holds it. (For a profile without a kink the split equals the plain pair term.)
    const std::size_t nf = front_idx_.size();
    if (nf == 0) return;
    const std::size_t n = p_.size();
    front_of_.resize(n, -1);
    for (std::size_t q = 0; q < nf; ++q) front_of_[front_idx_[q]] = static_cast<int>(q);
    const auto& T = p_.temperature;  // holds the reconstructed temperatures here
    const double dx = std::pow(volume_[front_idx_[0]], 1.0 / p_.dim);
    // Candidate pairs: those of the front particles and of their neighbours (a crossing pair
    // has an end within the support of the front), each once.
    pair_stamp_.resize(pi_.size(), 0);
    ++stamp_;
    front_pairs_.clear();
    auto other = [&](std::size_t a, std::size_t kk) {
        return static_cast<std::size_t>(pi_[kk]) == a ? static_cast<std::size_t>(pj_[kk])
                                                      : static_cast<std::size_t>(pi_[kk]);
    };
    auto collect = [&](std::size_t a) {
        for (int e = nb_start_[a]; e < nb_start_[a + 1]; ++e) {
            const auto kk = static_cast<std::size_t>(nb_pair_[static_cast<std::size_t>(e)]);
            if (pair_stamp_[kk] == stamp_) continue;
            pair_stamp_[kk] = stamp_;
            front_pairs_.push_back(kk);
        }
    };
    for (std::size_t q = 0; q < nf; ++q) {
        const std::size_t m = front_idx_[q];
        collect(m);
        for (int e = nb_start_[m]; e < nb_start_[m + 1]; ++e)
            collect(other(m, static_cast<std::size_t>(nb_pair_[static_cast<std::size_t>(e)])));
    }
    std::sort(front_pairs_.begin(), front_pairs_.end());  // the same order for any front
    for (const std::size_t k : front_pairs_) {
        const auto i = static_cast<std::size_t>(pi_[k]);
        const auto j = static_cast<std::size_t>(pj_[k]);
        if (kirchhoff_ && pair_kirchhoff_[k]) continue;
        if (p_.material[i] != p_.material[j]) continue;
        const auto& mat = materials_[static_cast<std::size_t>(p_.material[i])];
        if (!mat.has_phase_change() || !mat.pure()) continue;
        const double tm = mat.t_melt;
        const double di = T[i] - tm, dj = T[j] - tm;
        if (!(di * dj < 0.0)) continue;
        // the front holder: i or j if mushy, else the mushy neighbour of i whose front point
        // is nearest the middle of the pair
        int best = front_of_[i] >= 0 ? front_of_[i] : front_of_[j];
        if (best < 0) {
            double bd = std::numeric_limits<double>::infinity();
            for (const std::size_t a : {i, j})
                for (int e = nb_start_[a]; e < nb_start_[a + 1]; ++e) {
                    const auto kk = static_cast<std::size_t>(nb_pair_[static_cast<std::size_t>(e)]);
                    const int q = front_of_[other(a, kk)];
                    if (q < 0) continue;
                    double d2 = 0.0;
                    for (int c = 0; c < 3; ++c) {
                        const double mid = 0.5 * (p_.x[3 * i + c] + p_.x[3 * j + c]);
                        d2 += std::pow(front_x_[3 * static_cast<std::size_t>(q) + c] - mid, 2);
                    }
                    if (d2 < bd) { bd = d2; best = q; }
                }
        }
        if (best < 0) continue;
        const auto q = static_cast<std::size_t>(best);
        double num = 0.0, den = 0.0;
        for (int c = 0; c < 3; ++c) {
            num += (front_x_[3 * q + c] - p_.x[3 * i + c]) * front_n_[3 * q + c];
            den += (p_.x[3 * j + c] - p_.x[3 * i + c]) * front_n_[3 * q + c];
        }
        const double r = std::sqrt(std::pow(p_.x[3 * i] - p_.x[3 * j], 2) +
                                   std::pow(p_.x[3 * i + 1] - p_.x[3 * j + 1], 2) +
                                   std::pow(p_.x[3 * i + 2] - p_.x[3 * j + 2], 2));
        if (!(std::abs(den) > 0.25 * r)) continue;  // nearly parallel to the front
        // distances to the front at least a quarter spacing (a particle that is not mushy lies
        // outside the front particle's volume; keeps the explicit step stable)
        const double dmin = 0.25 * dx / r;
        double theta = std::clamp(num / den, 0.0, 1.0);
        const double lo = front_of_[i] >= 0 ? 1e-3 : dmin, hi = front_of_[j] >= 0 ? 1e-3 : dmin;
        theta = std::clamp(theta, lo, 1.0 - hi);
        const double c = 4.0 * pf_[k] / (p_.density[i] * p_.density[j]);
        const double kij = k_[i] * k_[j] / (k_[i] + k_[j]);
        const double f = c * kij * (T[i] - T[j]);
        const double ri = p_.mass[j] * (c * 0.5 * k_[i] * di / theta - f);
        const double rj = p_.mass[i] * (c * 0.5 * k_[j] * dj / (1.0 - theta) + f);
        rate[i] += ri;
        rate[j] += rj;
        const std::size_t m = front_idx_[q];
        rate[m] -= (p_.mass[i] * ri + p_.mass[j] * rj) / p_.mass[m];
    }
    for (const std::size_t m : front_idx_) front_of_[m] = -1;
}

void ConductionSolver::explicit_step(double dt) {
    update_mirrors();
    update_conductivity();
    if (opt_.front_reconstruction && p_.dim == 1 && method_->primary() == Primary::enthalpy &&
        reconstruct_front() > 0) {
        // conduct with the reconstructed temperatures, then restore T = Tm
        for (std::size_t q = 0; q < front_idx_.size(); ++q) {
            const std::size_t i = front_idx_[q];
            std::swap(p_.temperature[i], front_t_[q]);
            // its centre lies in one phase: that phase's conductivity
            const auto& m = materials_[static_cast<std::size_t>(p_.material[i])];
            k_[i] = m.conductivity(p_.liquid_fraction[i] > 0.5 ? 1.0 : 0.0);
        }
        update_mirrors();
        conduction_rate(rate_);
        split_front_pairs(rate_);
        for (std::size_t q = 0; q < front_idx_.size(); ++q)
            std::swap(p_.temperature[front_idx_[q]], front_t_[q]);
        update_mirrors();
    } else {
        conduction_rate(rate_);
    }
    const std::size_t n = p_.size();
    double wall = 0.0;
    for (std::size_t i = 0; i < n; ++i)
        if (p_.kind[i] == Kind::wall_fixed) wall -= p_.mass[i] * rate_[i];
    const auto nn = static_cast<std::ptrdiff_t>(n);
    if (method_->primary() == Primary::enthalpy) {
#pragma omp parallel for schedule(static) if (nn >= kParallelMin)
        for (std::ptrdiff_t ii = 0; ii < nn; ++ii) {
            const auto i = static_cast<std::size_t>(ii);
            if (p_.kind[i] == Kind::wall_fixed) continue;
            p_.enthalpy[i] += dt * rate_[i];
            sync_from_enthalpy(i);
        }
        diag_.heat_in += dt * wall;
        return;
    }
    if (method_->budgeted()) {
        budgeted_step(dt);
        diag_.heat_in += dt * wall;
        return;
    }
    // Temperature-primary: effective capacities of the latent-heat particles.
    cap_.assign(n, 0.0);
    const PhaseProperties* lm = nullptr;
    for (std::size_t i = 0; i < n; ++i)
        if (latent_[i]) { lm = &materials_[static_cast<std::size_t>(p_.material[i])]; break; }
    if (lm) {
        SmoothingContext ctx{p_.temperature, volume_, latent_, pi_, pj_, pw_, pg_, kernel_.w(0.0),
                             nb_start_, nb_pair_};
        method_->capacities(*lm, ctx, cap_);
    }
    auto region = [&](const PhaseProperties& m, double t) {
        if (t < method_->interval_low(m)) return 0;
        if (t > method_->interval_high(m)) return 2;
        return 1;
    };
    double done = 0.0;
    while (done < dt * (1.0 - 1e-12)) {
        double sub = dt - done;
        if (opt_.jump_policy == JumpPolicy::limit) {
            // Shorten the step so that no latent particle changes by more than ΔT (half-width):
            // it then cannot skip the interval.
            double scale = 1.0;
            bool jump = false;
            for (std::size_t i = 0; i < n; ++i) {
                if (!latent_[i]) continue;
                const auto& m = materials_[static_cast<std::size_t>(p_.material[i])];
                const double dT = sub * rate_[i] / cap_[i];
                const double t = p_.temperature[i];
                const int r0 = region(m, t), r1 = region(m, t + dT);
                if (std::abs(r1 - r0) == 2) { jump = true; ++diag_.interval_jumps; }
                if (r0 != r1 || r0 == 1) {
                    const double w = 0.5 * (method_->interval_high(m) - method_->interval_low(m));
                    if (std::abs(dT) > w) scale = std::min(scale, w / std::abs(dT));
                }
            }
            if (jump && scale < 1.0) {
                sub *= scale;
                ++diag_.limited_steps;
            }
        }
        std::int64_t crossings = 0, jumps = 0;
#pragma omp parallel for schedule(static) reduction(+ : crossings, jumps) if (nn >= kParallelMin)
        for (std::ptrdiff_t ii = 0; ii < nn; ++ii) {
            const auto i = static_cast<std::size_t>(ii);
            if (p_.kind[i] == Kind::wall_fixed) continue;
            const auto& m = materials_[static_cast<std::size_t>(p_.material[i])];
            if (!latent_[i]) {
                // No latent heat: H linear in T.
                p_.enthalpy[i] += sub * rate_[i];
                sync_from_enthalpy(i);
                continue;
            }
            const double t0 = p_.temperature[i];
            const double t1 = t0 + sub * rate_[i] / cap_[i];
            const int r0 = region(m, t0), r1 = region(m, t1);
            if (r0 != r1 && opt_.jump_policy == JumpPolicy::correct) {
                // The step leaves or enters (or skips) the interval: deliver exactly the heat
                // sub·rate through the implied enthalpy, so no latent heat is lost.
                ++crossings;
                if (std::abs(r1 - r0) == 2) ++jumps;
                p_.enthalpy[i] += sub * rate_[i];
                sync_from_enthalpy(i);
            } else {
                p_.temperature[i] = t1;
                p_.enthalpy[i] = method_->enthalpy(m, t1);
                p_.liquid_fraction[i] = method_->liquid_fraction(m, p_.enthalpy[i]);
                p_.frozen[i] = p_.liquid_fraction[i] <= 0.0;
            }
        }
        diag_.interval_crossings += crossings;
        diag_.interval_jumps += jumps;
        diag_.heat_in += sub * wall;
        done += sub;
        if (done < dt * (1.0 - 1e-12)) {
            // Remaining part of a limited step: new rates and capacities.
            update_mirrors();
            update_conductivity();
            conduction_rate(rate_);
            wall = 0.0;
            for (std::size_t i = 0; i < n; ++i)
                if (p_.kind[i] == Kind::wall_fixed) wall -= p_.mass[i] * rate_[i];
            if (lm) {
                SmoothingContext ctx{p_.temperature, volume_, latent_, pi_, pj_, pw_, pg_,
                                     kernel_.w(0.0), nb_start_, nb_pair_};
                method_->capacities(*lm, ctx, cap_);
            }
        }
    }
}

void ConductionSolver::budgeted_step(double dt) {
    // Latent budget per particle (LatentHeatMethod::budgeted, smoothed gradual release): H_i =
    // S(T_i) + L α_i with S the sensible enthalpy of the implied map (Cs below the interval
    // [a, b], Cm inside, Cl above, S = 0 at its centre). Of the heat dQ = dt rate_i the part
    // L^s_i/(C_i + L^s_i) changes α_i (0 ≤ α ≤ 1), the rest T_i; a particle that is cooled
    // below a with α_i > 0 (heated above b with α_i < 1) is held at a (b) until its budget is
    // released. Energy: m_i H_i changes by exactly m_i dQ.
    const std::size_t n = p_.size();
    const PhaseProperties* lm = nullptr;
    for (std::size_t i = 0; i < n; ++i)
        if (latent_[i]) { lm = &materials_[static_cast<std::size_t>(p_.material[i])]; break; }
    cap_.assign(n, 0.0);
    if (lm) {
        SmoothingContext ctx{p_.temperature, volume_, latent_, pi_, pj_, pw_, pg_, kernel_.w(0.0),
                             nb_start_, nb_pair_};
        method_->smoothed_latent(*lm, ctx, cap_);
    }
    std::int64_t holds = 0;
    const auto nn = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static) reduction(+ : holds) if (nn >= kParallelMin)
    for (std::ptrdiff_t ii = 0; ii < nn; ++ii) {
        const auto i = static_cast<std::size_t>(ii);
        if (p_.kind[i] == Kind::wall_fixed) continue;
        const double dq = dt * rate_[i];
        if (!latent_[i]) {
            p_.enthalpy[i] += dq;
            sync_from_enthalpy(i);
            continue;
        }
        const auto& m = materials_[static_cast<std::size_t>(p_.material[i])];
        const double a = method_->interval_low(m), b = method_->interval_high(m);
        const double c = 0.5 * (a + b), cm = m.cm(), lat = m.latent;
        const double sa = cm * (a - c), sb = cm * (b - c);  // S(a), S(b)
        auto s_inv = [&](double h) {
            if (h < sa) return a + (h - sa) / m.cs;
            if (h > sb) return b + (h - sb) / m.cl;
            return c + h / cm;
        };
        const double t0 = p_.temperature[i];
        const double ci = t0 < a ? m.cs : t0 > b ? m.cl : cm;
        const double ls = std::max(0.0, cap_[i]);
        const double h1 = p_.enthalpy[i] + dq;
        double al = std::clamp(p_.liquid_fraction[i] + ls / (ci + ls) * dq / lat, 0.0, 1.0);
        double t1 = s_inv(h1 - lat * al);
        if (dq < 0 && t1 < a && al > 0) {
            al = std::clamp((h1 - sa) / lat, 0.0, 1.0);
            t1 = s_inv(h1 - lat * al);
            ++holds;
        } else if (dq > 0 && t1 > b && al < 1) {
            al = std::clamp((h1 - sb) / lat, 0.0, 1.0);
            t1 = s_inv(h1 - lat * al);
            ++holds;
        }
        p_.enthalpy[i] = h1;
        p_.temperature[i] = t1;
        p_.liquid_fraction[i] = al;
        p_.frozen[i] = al <= 0.0;
    }
    diag_.interval_crossings += holds;
}

void ConductionSolver::implicit_step(double dt) {
    // Backward Euler: m_i (H_i^{n+1} − H_i^n) = −dt Σ_j w_ij (T_i^{n+1} − T_j^{n+1}),
    // w_ij = 4 m_i m_j k_ij (−F_ij)/(ρ_i ρ_j) ≥ 0 (symmetric), fixed walls on the right.
    // Enthalpy iteration (Chernoff-type, Voller & Swaminathan, Numer. Heat Transfer B 19 (1991)
    // 175): (M C̃ + dt K) T* = M (H^n − H^k + C̃ T^k) + dt b, H^{k+1} = H^k + C̃ (T* − T^k),
    // T^{k+1} = T(H^{k+1}); converges for C̃ ≤ min dH/dT; preceded by semi-smooth Newton
    // iterations (below). Conductivities lagged at t^n.
    update_mirrors();
    update_conductivity();
    const std::size_t n = p_.size();
    auto& im = *imp_;
    if (im.unknown.size() != n) {
        im.unknown.assign(n, -1);
        im.particle.clear();
        im.pattern = false;
        for (std::size_t i = 0; i < n; ++i)
            if (p_.kind[i] != Kind::wall_fixed) {
                im.unknown[i] = static_cast<int>(im.particle.size());
                im.particle.push_back(static_cast<int>(i));
            }
    }
    const auto nu = static_cast<Eigen::Index>(im.particle.size());
    using Matrix = Implicit::Matrix;
    auto value_index = [](const Matrix& m, int row, int col) {
        const int* b = m.innerIndexPtr() + m.outerIndexPtr()[row];
        const int* e = m.innerIndexPtr() + m.outerIndexPtr()[row + 1];
        return static_cast<int>(std::lower_bound(b, e, col) - m.innerIndexPtr());
    };
    auto has_mirror = [&](std::size_t wall) {
        return !mirror_start_.empty() && mirror_start_[wall + 1] > mirror_start_[wall];
    };
    if (!im.pattern) {
        std::vector<Eigen::Triplet<double>> trip;
        trip.reserve(static_cast<std::size_t>(nu) + 2 * pi_.size());
        for (Eigen::Index r = 0; r < nu; ++r) trip.emplace_back(r, r, 0.0);
        auto mirror_entries = [&](int r, std::size_t wall) {
            for (int e = mirror_start_[wall]; e < mirror_start_[wall + 1]; ++e)
                trip.emplace_back(r, im.unknown[static_cast<std::size_t>(mirror_idx_[static_cast<std::size_t>(e)])], 0.0);
        };
        for (std::size_t k = 0; k < pi_.size(); ++k) {
            const auto i = static_cast<std::size_t>(pi_[k]);
            const auto j = static_cast<std::size_t>(pj_[k]);
            const int ri = im.unknown[i], rj = im.unknown[j];
            if (ri >= 0 && rj >= 0) {
                trip.emplace_back(ri, rj, 0.0);
                trip.emplace_back(rj, ri, 0.0);
            } else if (ri >= 0 && has_mirror(j)) {
                mirror_entries(ri, j);
            } else if (rj >= 0 && has_mirror(i)) {
                mirror_entries(rj, i);
            }
        }
        im.a.resize(nu, nu);
        im.a.setFromTriplets(trip.begin(), trip.end());
        im.a.makeCompressed();
        im.diag.resize(static_cast<std::size_t>(nu));
        for (Eigen::Index r = 0; r < nu; ++r)
            im.diag[static_cast<std::size_t>(r)] = value_index(im.a, static_cast<int>(r), static_cast<int>(r));
        im.off_ij.assign(pi_.size(), -1);
        im.off_ji.assign(pi_.size(), -1);
        im.mirror_pos.clear();
        auto mirror_positions = [&](int r, std::size_t wall) {
            for (int e = mirror_start_[wall]; e < mirror_start_[wall + 1]; ++e)
                im.mirror_pos.push_back(value_index(
                    im.a, r, im.unknown[static_cast<std::size_t>(mirror_idx_[static_cast<std::size_t>(e)])]));
        };
        for (std::size_t k = 0; k < pi_.size(); ++k) {
            const int ri = im.unknown[static_cast<std::size_t>(pi_[k])];
            const int rj = im.unknown[static_cast<std::size_t>(pj_[k])];
            if (ri >= 0 && rj >= 0) {
                im.off_ij[k] = value_index(im.a, ri, rj);
                im.off_ji[k] = value_index(im.a, rj, ri);
            } else if (ri >= 0 && has_mirror(static_cast<std::size_t>(pj_[k]))) {
                mirror_positions(ri, static_cast<std::size_t>(pj_[k]));
            } else if (rj >= 0 && has_mirror(static_cast<std::size_t>(pi_[k]))) {
                mirror_positions(rj, static_cast<std::size_t>(pi_[k]));
            }
        }
        im.kdt = im.a;
        im.jac = im.a;
        // each particle's pairs in increasing k (a counting sort by particle, filled in k
        // order), and the first mirror entry of every pair in the order of the pattern above
        const std::size_t np = pi_.size();
        im.pairs_start.assign(n + 1, 0);
        for (std::size_t k = 0; k < np; ++k) {
            ++im.pairs_start[static_cast<std::size_t>(pi_[k]) + 1];
            ++im.pairs_start[static_cast<std::size_t>(pj_[k]) + 1];
        }
        for (std::size_t i = 0; i < n; ++i) im.pairs_start[i + 1] += im.pairs_start[i];
        im.pairs_of.resize(static_cast<std::size_t>(im.pairs_start[n]));
        std::vector<int> fill(im.pairs_start.begin(), im.pairs_start.end() - 1);
        im.mirror_first.assign(np + 1, 0);
        for (std::size_t k = 0; k < np; ++k) {
            const auto i = static_cast<std::size_t>(pi_[k]);
            const auto j = static_cast<std::size_t>(pj_[k]);
            im.pairs_of[static_cast<std::size_t>(fill[i]++)] = static_cast<int>(k);
            im.pairs_of[static_cast<std::size_t>(fill[j]++)] = static_cast<int>(k);
            const int ri = im.unknown[i], rj = im.unknown[j];
            int used = 0;
            if (ri >= 0 && rj < 0 && has_mirror(j))
                used = mirror_start_[j + 1] - mirror_start_[j];
            else if (rj >= 0 && ri < 0 && has_mirror(i))
                used = mirror_start_[i + 1] - mirror_start_[i];
            im.mirror_first[k + 1] = im.mirror_first[k] + used;
        }
        im.pattern = true;
    }
    Eigen::VectorXd b(nu), ct(nu), mass(nu);
    double* av = im.a.valuePtr();
    // The pairs' weights, then every row by itself (gather form, in parallel): row r's
    // entries receive their terms in increasing pair index, the order of a loop over the
    // pairs that adds each pair's terms to both rows, so the sums do not depend on the threads.
    const auto npairs = static_cast<std::ptrdiff_t>(pi_.size());
    im.w.resize(pi_.size());
#pragma omp parallel for schedule(static) if (npairs >= kParallelMin)
    for (std::ptrdiff_t q = 0; q < npairs; ++q) {
        const auto k = static_cast<std::size_t>(q);
        const auto i = static_cast<std::size_t>(pi_[k]);
        const auto j = static_cast<std::size_t>(pj_[k]);
        const double kij = k_[i] * k_[j] / (k_[i] + k_[j]);
        im.w[k] = -4.0 * p_.mass[i] * p_.mass[j] * kij * pf_[k] /
                  (p_.density[i] * p_.density[j]) * dt;
    }
    const int* outer = im.a.outerIndexPtr();
#pragma omp parallel for schedule(static) if (nu >= kParallelMin)
    for (Eigen::Index r = 0; r < nu; ++r) {
        const auto i = static_cast<std::size_t>(im.particle[static_cast<std::size_t>(r)]);
        const auto& m = materials_[static_cast<std::size_t>(p_.material[i])];
        std::fill(av + outer[r], av + outer[r + 1], 0.0);
        ct[r] = std::min(m.cs, m.cl);
        mass[r] = p_.mass[i];
        double& d = av[im.diag[static_cast<std::size_t>(r)]];
        d += mass[r] * ct[r];
        double br = 0.0;
        for (int q = im.pairs_start[i]; q < im.pairs_start[i + 1]; ++q) {
            const auto k = static_cast<std::size_t>(im.pairs_of[static_cast<std::size_t>(q)]);
            const double w = im.w[k];
            d += w;
            const bool first = static_cast<std::size_t>(pi_[k]) == i;
            const auto other = static_cast<std::size_t>(first ? pj_[k] : pi_[k]);
            if (im.unknown[other] >= 0) {
                av[first ? im.off_ij[k] : im.off_ji[k]] -= w;
            } else if (has_mirror(other)) {
                // a fixed wall mirrored from the interior: T_w = Tb (1 − Σ w_e) + Σ w_e T_e
                double sw = 0.0;
                int pos = im.mirror_first[k];
                for (int e = mirror_start_[other]; e < mirror_start_[other + 1]; ++e) {
                    av[im.mirror_pos[static_cast<std::size_t>(pos++)]] -=
                        w * mirror_w_[static_cast<std::size_t>(e)];
                    sw += mirror_w_[static_cast<std::size_t>(e)];
                }
                br += w * wall_base_[other] * (1.0 - sw);
            } else {
                br += w * p_.temperature[other];  // a fixed wall at its own temperature
            }
        }
        b[r] = br;
    }
    const Matrix& a = im.a;
    // Symmetric positive definite without mirrored walls (SimplicialLDLT); the mirror terms
    // make it unsymmetric (SparseLU).
    const bool symmetric = mirror_idx_.empty();
    // The Chernoff matrix is factorised only if the Newton iterations do not converge.
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
    Eigen::BiCGSTAB<Matrix, Eigen::DiagonalPreconditioner<double>> krylov;
    bool factorised = false;
    auto factorise_chernoff = [&] {
        if (factorised) return;
        if (symmetric) ldlt.compute(Eigen::SparseMatrix<double>(a));
        else {
            krylov.setTolerance(1e-11);
            krylov.compute(a);
        }
        if ((symmetric ? ldlt.info() : krylov.info()) != Eigen::Success)
            throw NumericalError("implicit conduction matrix", "factorisation",
                                 "factorisation failed", diag_.steps);
        factorised = true;
    };
    Eigen::VectorXd hn(nu), hk(nu), tk(nu), rhs(nu);
    for (Eigen::Index r = 0; r < nu; ++r) {
        const auto i = static_cast<std::size_t>(im.particle[static_cast<std::size_t>(r)]);
        hn[r] = p_.enthalpy[i];
        tk[r] = p_.temperature[i];
    }
    hk = hn;
    double tscale = 0.0;
    for (const auto& m : materials_)
        tscale = std::max(tscale, std::abs(m.t_melt) + 1.0);
    int it = 0;
    // First, semi-smooth Newton on R(H) = M (H − H^n) + dt K T(H) − b with the Jacobian
    // M + dt K diag(dT/dH) (dT/dH = 0 on the plateau of a pure substance); piecewise-linear
    // T(H) makes it converge in a few iterations. If it has not converged after 30 iterations
    // (cycling at a kink), the Chernoff iteration below finishes from where it stopped.
    bool converged = false;
    {
        Matrix& kdt = im.kdt;
        std::copy(av, av + a.nonZeros(), kdt.valuePtr());
        for (Eigen::Index r = 0; r < nu; ++r)
            kdt.valuePtr()[im.diag[static_cast<std::size_t>(r)]] -= mass[r] * ct[r];
        auto dtdh = [&](std::size_t i, double h) {
            const auto& m = materials_[static_cast<std::size_t>(p_.material[i])];
            if (!m.has_phase_change()) return 1.0 / m.cs;
            if (method_->interval_high(m) <= method_->interval_low(m) && h > 0.0 && h < m.latent)
                return 0.0;  // plateau of the exact pure map
            return 1.0 / method_->local_capacity(m, method_->temperature(m, h));
        };
        // Unsymmetric Jacobian: BiCGSTAB with a diagonal preconditioner (the matrix is
        // diagonally dominant: M + dt K D with K a graph Laplacian, D ≥ 0); far cheaper than a
        // sparse LU on 2D/3D particle sets.
        Eigen::BiCGSTAB<Matrix, Eigen::DiagonalPreconditioner<double>> newton;
        newton.setTolerance(1e-11);
        newton.setMaxIterations(2000);
        Eigen::VectorXd d(nu);
        for (int nit = 0; nit < 30 && it < opt_.max_enthalpy_iterations; ++nit, ++it) {
#pragma omp parallel for schedule(static) if (nu >= kParallelMin)
            for (Eigen::Index r = 0; r < nu; ++r)
                d[r] = dtdh(static_cast<std::size_t>(im.particle[static_cast<std::size_t>(r)]),
                            hk[r]);
            const Eigen::VectorXd res = mass.cwiseProduct(hk - hn) + kdt * tk - b;
            // J = K dt diag(d) + M on the fixed pattern, row by row
            Matrix& jac = im.jac;
            const int* col = kdt.innerIndexPtr();
            const int* rows = kdt.outerIndexPtr();
            const double* kv = kdt.valuePtr();
            double* jv = jac.valuePtr();
#pragma omp parallel for schedule(static) if (nu >= kParallelMin)
            for (Eigen::Index r = 0; r < nu; ++r) {
                for (int q = rows[r]; q < rows[r + 1]; ++q) jv[q] = kv[q] * d[col[q]];
                jv[im.diag[static_cast<std::size_t>(r)]] += mass[r];
            }
            newton.compute(jac);
            const Eigen::VectorXd dh = newton.solve(-res);
            if (newton.info() != Eigen::Success) break;
            double change = 0.0;
#pragma omp parallel for schedule(static) reduction(max : change) if (nu >= kParallelMin)
            for (Eigen::Index r = 0; r < nu; ++r) {
                const auto i = static_cast<std::size_t>(im.particle[static_cast<std::size_t>(r)]);
                const auto& m = materials_[static_cast<std::size_t>(p_.material[i])];
                hk[r] += dh[r];
                const double tn = method_->temperature(m, hk[r]);
                change = std::max(change, std::abs(tn - tk[r]));
                tk[r] = tn;
            }
            // Converged when the residual, as a temperature (R_i/(m_i C̃_i)), is below the
            // tolerance: a linear step converges in one iteration; a particle that crossed a
            // kink of T(H) leaves a residual and iterates on.
            (void)change;
            const Eigen::VectorXd r2 = mass.cwiseProduct(hk - hn) + kdt * tk - b;
            double worst = 0.0;
            for (Eigen::Index r = 0; r < nu; ++r)
                worst = std::max(worst, std::abs(r2[r]) / (mass[r] * ct[r]));
            if (worst <= opt_.enthalpy_tolerance * tscale) {
                converged = true;
                ++it;
                break;
            }
        }
    }
    for (; !converged && it < opt_.max_enthalpy_iterations; ++it) {
        factorise_chernoff();
        rhs = mass.cwiseProduct(hn - hk + ct.cwiseProduct(tk)) + b;
        const Eigen::VectorXd ts = symmetric ? Eigen::VectorXd(ldlt.solve(rhs))
                                             : Eigen::VectorXd(krylov.solveWithGuess(rhs, tk));
        double change = 0.0;
        for (Eigen::Index r = 0; r < nu; ++r) {
            const auto i = static_cast<std::size_t>(im.particle[static_cast<std::size_t>(r)]);
            const auto& m = materials_[static_cast<std::size_t>(p_.material[i])];
            change = std::max(change, std::abs(ts[r] - tk[r]));
            hk[r] += ct[r] * (ts[r] - tk[r]);
            tk[r] = method_->temperature(m, hk[r]);
        }
        if (change <= opt_.enthalpy_tolerance * tscale) { ++it; break; }
    }
    diag_.enthalpy_iterations += it;
    diag_.max_iterations_in_step = std::max(diag_.max_iterations_in_step, it);
    for (Eigen::Index r = 0; r < nu; ++r) {
        const auto i = static_cast<std::size_t>(im.particle[static_cast<std::size_t>(r)]);
        set_enthalpy(i, hk[r]);
    }
    update_mirrors();
    // Heat from the fixed walls over the step, at the new temperatures.
    double wall = 0.0;
    for (std::size_t k = 0; k < pi_.size(); ++k) {
        const auto i = static_cast<std::size_t>(pi_[k]);
        const auto j = static_cast<std::size_t>(pj_[k]);
        const int ri = im.unknown[i], rj = im.unknown[j];
        if ((ri >= 0) == (rj >= 0)) continue;
        const double kij = k_[i] * k_[j] / (k_[i] + k_[j]);
        const double w = -4.0 * p_.mass[i] * p_.mass[j] * kij * pf_[k] /
                         (p_.density[i] * p_.density[j]);
        wall += ri >= 0 ? w * (p_.temperature[j] - p_.temperature[i])
                        : w * (p_.temperature[i] - p_.temperature[j]);
    }
    diag_.heat_in += dt * wall;
}

}  // namespace spsim::impact::heat
