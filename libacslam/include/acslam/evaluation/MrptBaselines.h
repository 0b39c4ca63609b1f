// SPDX-License-Identifier: BSD-3-Clause
/** @file MrptBaselines.h
 * @brief MRPT's own SLAM driven in-process on the same steps as acslam's filters: the
 * range-bearing EKF (CRangeBearingKFSLAM2D) and the grid-map RBPF (CMetricMapBuilderRBPF).
 */
#pragma once

#include <acslam/data/RawlogReader.h>
#include <acslam/filter/LandmarkEKF.h>
#include <acslam/filter/range_bearing.h>
#include <mrpt/bayes/CParticleFilter.h>
#include <mrpt/core/bits_math.h>
#include <mrpt/typemeta/TEnumType.h>

#include <cstdint>
#include <vector>

namespace acslam
{
/** Options of the MRPT EKF-SLAM baseline, INI section [MRPT_EKF]. */
struct EkfSlamOptions
{
    bool hide_landmark_ids = true;  //!< landmarkID = -1: the EKF associates by itself
    bool use_jcbb = false;          //!< data association: JCBB instead of nearest neighbour
    double std_range = 0;           //!< [m]; 0: from the first observation
    double std_bearing = 0;         //!< [rad]; 0: from the first observation
};

/** Result of a baseline run. */
struct BaselineRun
{
    std::vector<TPose2D> path;       //!< estimate after each step
    std::vector<Matrix3> path_cov;   //!< covariance of each estimate [m^2, rad^2]
    std::vector<double> step_cpu_s;  //!< filter CPU time of each step [s]
    double filter_cpu_s = 0;         //!< CPU time of the filter alone [s]
    LandmarkMap landmarks;           //!< final map (means and 2x2 covariances); RBPF: empty
    bool used_laser = false;         //!< RBPF: some frame held a CObservation2DRangeScan
};

/** mrpt::slam::CRangeBearingKFSLAM2D over every step of `rawlog` (or until `onStep` returns
 * false: the path is then shorter). A step without odometry
 * (the first of an SF-first rawlog) is given a zero motion with a tiny covariance. path_cov is
 * the robot block of the EKF's covariance after each step. */
BaselineRun runMrptEkfSlam(const Rawlog& rawlog, const EkfSlamOptions& options = {},
                           const StepObserver& onStep = {});

/** Options of the MRPT grid-map RBPF-SLAM baseline. Defaults follow MRPT's
 * config_files/rbpf-slam/gridmapping_optimal_sampling.ini (optimal sampling, likelihood field)
 * except where noted. */
struct RbpfSlamOptions
{
    unsigned particles = 20;  //!< fixed sample size (the INI: 25)
    /** Particle filter algorithm; pfAuxiliaryPFOptimal is MRPT's optimal sampling for grids. */
    mrpt::bayes::CParticleFilter::TParticleFilterAlgorithm pf_algorithm =
        mrpt::bayes::CParticleFilter::pfAuxiliaryPFOptimal;
    mrpt::bayes::CParticleFilter::TParticleResamplingAlgorithm resampling_method =
        mrpt::bayes::CParticleFilter::prMultinomial;
    double beta = 0.5;                    //!< resample when ESS < beta * particles
    double pow_factor = 0.01;             //!< exponent that flattens scan likelihoods
    unsigned max_search_samples = 400;    //!< optimal sampling: draws per particle, at most
    double insertion_lin_distance = 1.0;  //!< map update after this much motion [m]
    double insertion_ang_distance = mrpt::DEG2RAD(30.0);  //!< ... or this much turn [rad]
    /** The filter runs after this much motion (MRPT's class default; the INI: 1 m). Between
     * runs the estimate is the last one composed with the odometry since. */
    double localize_lin_distance = 0.4;                  //!< [m]
    double localize_ang_distance = mrpt::DEG2RAD(10.0);  //!< [rad] (the INI: 40 deg)
    double grid_resolution = 0.1;     //!< occupancy grid cell [m] (the INI: 0.07)
    double max_insertion_range = 35;  //!< scan ranges beyond are not mapped [m]
    // Likelihood field (Thrun) of a scan in the grid:
    unsigned likelihood_decimation = 5;           //!< use every n-th beam
    double likelihood_std_hit = 0.20;             //!< [m]
    double likelihood_max_corrs_distance = 0.30;  //!< [m]
    double likelihood_max_range = 30;             //!< beams beyond are ignored [m]
    /** A rawlog without any CObservation2DRangeScan runs pfStandardProposal instead of
     * pf_algorithm. MRPT's auxiliary algorithms (pfAuxiliaryPF*) hold the odometry back until a
     * frame has an observation the grid can weigh, so without laser their estimate stays at
     * the start for the whole run; the standard proposal samples the motion model and follows
     * odometry. */
    bool standard_proposal_without_laser = true;
    uint32_t random_seed = 1;  //!< MRPT's global generator is reseeded with it (fresh state)
};

/** mrpt::slam::CMetricMapBuilderRBPF with one COccupancyGridMap2D over every step of `rawlog`
 * (or until `onStep` returns false),
 * in this thread (MRPT's random generator is thread_local and is replaced by a fresh one
 * seeded with random_seed, so that a run is reproducible; MRPT's logging is silenced).
 *
 * `used_laser` in the result tells whether any CObservation2DRangeScan was present: without
 * laser scans MRPT's RBPF sees nothing it can use (bearing-range observations are ignored) and
 * follows odometry (see standard_proposal_without_laser). A step without odometry is given a
 * zero motion with a tiny covariance.
 * The estimate of each step is the weighted mean of the particles of
 * getCurrentPoseEstimation() (heading: circular mean), path_cov their weighted covariance
 * about it (heading deviations wrapped), as FastSlamPdf::weightedMeanPose() and
 * weightedPoseCovariance() do; CPU time covers processActionObservation() alone. */
BaselineRun runMrptRbpfSlam(const Rawlog& rawlog, const RbpfSlamOptions& options = {},
                            const StepObserver& onStep = {});

}  // namespace acslam
