// SPDX-License-Identifier: BSD-3-Clause
/** @file Compare.h
 * @brief Monte Carlo comparison of SLAM methods over datasets and seeds, shardable: every run's
 * metrics and per-step errors go to CSV files, from which the tables (the paper's Tables 1 and
 * 2) and figures (Figs. 2 and 3, particle count) are rebuilt, for one shard or many merged.
 */
#pragma once

#include <acslam/evaluation/SlamRun.h>

#include <acslam/filter/FastSlamPdf.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <array>
#include <iosfwd>
#include <map>

#include <optional>
#include <string>
#include <vector>

namespace acslam
{
/** One method of a comparison: `NAME`, optionally `:PRESET` (a [FastSLAM] preset, e.g.
 * `ACSLAM:Paper`), then optionally `@N` (N particles) or `@ACSLAM` / `@ACSLAM:PRESET` (the mean
 * particle count of that ACSLAM method's run on the same dataset and seed, rounded, as the
 * paper did; the method must be listed before). */
struct MethodSpec
{
    std::string label;  //!< as written, e.g. "FastSLAM2@ACSLAM"
    std::string name;   //!< FastSLAM1 | FastSLAM2 | CESLAM | ACSLAM | MRPT_EKF | MRPT_RBPF
    std::optional<Preset> preset;  //!< applied over the dataset INI's [FastSLAM] options
    unsigned particles = 0;        //!< 0: the dataset INI's count
    std::string particlesFrom;     //!< @ACSLAM...: the label of the ACSLAM method
};

/** One dataset of a comparison, from section [NAME] of the comparison INI. */
struct DatasetSpec
{
    std::string name;
    std::string ini;        //!< run INI ([SLAM_App], [PF_options], [FastSLAM], ...), resolved
    bool simulate = false;  //!< true: re-simulate its [Simulator] with noise seed = run seed
    /** Keys set over those of `ini`: INI "Section.key value, ..." (e.g. "Simulator.clutter_rate
     * 2, FastSLAM.landmark_existence true"), as {section, key, value}. */
    std::vector<std::array<std::string, 3>> set;
    /** The dataset's INI with `set` applied. */
    mrpt::config::CConfigFileMemory loadIni() const;
};

/** Section [Compare] of a comparison INI and the dataset sections it names. */
struct CompareOptions
{
    std::vector<DatasetSpec> datasets;
    std::vector<MethodSpec> methods;
    uint32_t first_seed = 1, last_seed = 1;
    std::string reference = "FastSLAM2";  //!< label of the method the ratio columns divide by
    uint32_t figure_seed = 0;             //!< seed whose maps Fig. 2 draws (0: the first)

    /** Reads [Compare] (`datasets`, `methods`, `seeds = A..B`, `reference`, `figure_seed`) and
     * one section per dataset (`ini`, `simulate`). Throws naming the section and key. */
    static CompareOptions fromIni(const mrpt::config::CConfigFileBase& ini,
                                  const std::string& baseDir);
};

/** A shard "K/N": runs whose job index i (datasets x seeds) has i mod N = K - 1. */
struct Shard
{
    unsigned index = 1, count = 1;
    static Shard parse(const std::string& text);  //!< throws std::invalid_argument
};

/** Runs every (dataset, seed) job of `shard`, every method on it, writing into `outDir`:
 * runs.csv, steps.csv and the Fig. 2 data of figure_seed (maps/), then the tables and
 * figures (see renderReport). With `progressBar`, a bar with the runs done and the ETA is
 * redrawn on `progress` (meant for a terminal). Returns the localization table (Markdown).
 *
 * A job's records are appended once all its methods have run (steps.csv, then runs.csv), and
 * compare-key.txt in `outDir` identifies the comparison (its methods, figure seed and each
 * dataset's INI with its settings). With `resume`, when that key matches, the jobs already
 * complete in runs.csv are kept and skipped (rows of unfinished jobs are dropped), so that a
 * comparison stopped at any point and run again ends with the same records as one that never
 * stopped; a line on `progress` says how many were kept. Otherwise, or when the key differs,
 * it starts afresh.
 *
 * Stops when interruptRequested() (SIGINT / SIGTERM once installInterruptHandlers() ran): the
 * run under way stops after its step and its job is dropped; then throws Interrupted, without
 * tables. */
std::string runComparison(const CompareOptions& options, const Shard& shard,
                          const std::string& outDir, std::ostream& progress, bool progressBar,
                          bool resume = true);

/** Rebuilds table_localization.{md,csv}, table_runtime.{md,csv} and the figures in `outDir`
 * (fig2_DATASET_METHOD.png, fig3_error_vs_step_DATASET.png, fig_particles_DATASET.png,
 * fig_accuracy_cpu_DATASET.png, and fig_consistency_DATASET.png when a method has a
 * covariance) from the runs.csv, steps.csv and maps/ of `inputDirs` (one or many shards). A
 * run (dataset, method, seed) found twice is an error; a steps.csv without the column
 * position_2sigma_m (an older version's) reads as NaN there. Returns the localization table as
 * Markdown. */
std::string renderReport(const std::vector<std::string>& inputDirs, const std::string& outDir,
                         const std::string& reference);

}  // namespace acslam
