#include "spsim/deposit/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace spsim::deposit {

CoverageSample measure(const Coating& c, double time, std::int64_t splats, double area_sum) {
    CoverageSample s;
    s.time = time;
    s.splats = splats;
    s.covered_fraction = c.covered_fraction();
    const double area = c.area();
    s.expected_covered_fraction = 1.0 - std::exp(-area_sum / area);
    const auto& cnt = c.count();
    double sum = 0;
#pragma omp parallel for reduction(+ : sum) schedule(static)
    for (std::size_t n = 0; n < cnt.size(); ++n) sum += cnt[n];
    // Splats laid on saturated counts added back: the mean stays exact.
    s.mean_count =
        (sum + static_cast<double>(c.count_saturated())) / static_cast<double>(cnt.size());
    const double total = c.solid_volume() + c.void_volume();
    s.mean_thickness = total / area;
    s.porosity = total > 0 ? c.void_volume() / total : 0.0;
    const Roughness r = roughness(c.surface());
    s.ra = r.ra;
    s.rq = r.rq;
    s.fill_fraction = c.fill_fraction();
    return s;
}

std::vector<double> count_distribution(const Coating& c) {
    const auto& cnt = c.count();
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(cnt.size());
    // Histogram on the threads, each its own, added up (integer counts: the same for any
    // thread count, and the same doubles as counting one by one).
    std::uint32_t kmax = 0;
#pragma omp parallel for reduction(max : kmax) schedule(static)
    for (std::ptrdiff_t q = 0; q < n; ++q) kmax = std::max<std::uint32_t>(kmax, cnt[q]);
    std::vector<std::uint64_t> hist(kmax + 1, 0);
#pragma omp parallel
    {
        std::vector<std::uint64_t> mine(kmax + 1, 0);
#pragma omp for schedule(static)
        for (std::ptrdiff_t q = 0; q < n; ++q) ++mine[cnt[q]];
#pragma omp critical(spsim_deposit_count_distribution)
        for (std::size_t k = 0; k <= kmax; ++k) hist[k] += mine[k];
    }
    std::vector<double> p(kmax + 1, 0.0);
    for (std::size_t k = 0; k <= kmax; ++k)
        p[k] = static_cast<double>(hist[k]) / static_cast<double>(cnt.size());
    return p;
}

double binomial_pmf(std::int64_t n, std::int64_t k, double p) {
    if (k < 0 || k > n) return 0.0;
    if (p <= 0) return k == 0 ? 1.0 : 0.0;
    if (p >= 1) return k == n ? 1.0 : 0.0;
    const double dn = static_cast<double>(n), dk = static_cast<double>(k);
    const double lg = std::lgamma(dn + 1) - std::lgamma(dk + 1) - std::lgamma(dn - dk + 1);
    return std::exp(lg + dk * std::log(p) + (dn - dk) * std::log1p(-p));
}

}  // namespace spsim::deposit
