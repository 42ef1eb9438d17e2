#pragma once
//! Registries of validation cases and benchmarks. Each stage registers its cases; `spsim validate`
//! / `spsim bench` and the ctest validation tests run the same functions, so they never disagree.
#include <functional>
#include <string>
#include <vector>

#include "spsim/core/plot.hpp"

namespace spsim {

//! The comparison as a picture in the validation report: spsim's curve(s) against the
//! reference's (validation/<case>.png). No series: the case has no curve to show (its figures
//! are still on the report's summary chart).
struct ValidationPlot {
    std::string title;  //!< empty: the case's description
    std::string x_label, y_label;
    std::vector<plot::Series> series;
    plot::ChartOptions options;
};

//! Outcome of one validation case (the JSON object of `spsim validate --case NAME --json`).
struct ValidationResult {
    std::string metric;      //!< what `value` measures
    double value = 0.0;      //!< spsim's figure
    double reference = 0.0;  //!< the reference figure
    double error = 0.0;      //!< the error the tolerance applies to
    double tolerance = 0.0;  //!< passes when error <= tolerance
    bool passed = false;
    double wall_s = 0.0;     //!< [s], filled by the runner
    std::string details;     //!< extra lines for the report (tables of errors...)
    ValidationPlot plot;     //!< spsim against the reference, drawn into the report
};

struct ValidationCase {
    std::string name;
    std::string stage;        //!< flight, impact, deposit, core
    std::string description;  //!< one line
    std::string source;       //!< the reference and where it comes from
    std::function<ValidationResult()> run;
    //! Takes minutes to an hour (its ctest carries the label slow); `spsim validate --quick`
    //! leaves it out.
    bool slow = false;
};

//! One benchmark row (`spsim bench NAME --json` prints one object per row).
struct BenchResult {
    std::string bench;
    int threads = 1;
    double wall_s = 0.0;  //!< median wall time over the repeats [s]
    double items = 0.0;   //!< work items per run
    std::string item;     //!< what an item is (particle-step, splat, droplet...)
    double us_per_item = 0.0;
    std::string variant;  //!< method / resolution, where one bench has several rows
    double error = -1.0;  //!< where a bench trades run time against error; < 0: none
    int repeats = 0;
};

struct BenchCase {
    std::string name;
    std::string description;
    //! Runs the benchmark with `threads` OpenMP threads and `repeats` repetitions.
    std::function<std::vector<BenchResult>(int threads, int repeats)> run;
};

//! Registry filled once by the stages (see pipelines/registry.cpp).
class CaseRegistry {
public:
    void add(ValidationCase c) { validation_.push_back(std::move(c)); }
    void add(BenchCase b) { bench_.push_back(std::move(b)); }
    [[nodiscard]] const std::vector<ValidationCase>& validation() const { return validation_; }
    [[nodiscard]] const std::vector<BenchCase>& bench() const { return bench_; }
    //! The named case, or a ConfigError listing the known names (exit code 2).
    [[nodiscard]] const ValidationCase& validation(const std::string& name) const;
    [[nodiscard]] const BenchCase& bench(const std::string& name) const;

private:
    std::vector<ValidationCase> validation_;
    std::vector<BenchCase> bench_;
};

//! Times `fn` `repeats` times and returns the median wall time [s].
double median_wall_time(int repeats, const std::function<void()>& fn);

}  // namespace spsim
