// SPDX-License-Identifier: BSD-3-Clause
/** @file evaluation.h
 * @brief The evaluation layer of acslam, all of its public headers: runs, metrics, MRPT's
 * baselines, comparisons, figures. Its target is acslam::evaluation (find_package(acslam
 * COMPONENTS evaluation)), which brings acslam::data.
 */
#pragma once

#include <acslam/evaluation/Compare.h>
#include <acslam/evaluation/Figures.h>
#include <acslam/evaluation/Floor.h>
#include <acslam/evaluation/Interrupt.h>
#include <acslam/evaluation/Metrics.h>
#include <acslam/evaluation/MrptBaselines.h>
#include <acslam/evaluation/RunMap.h>
#include <acslam/evaluation/SlamRun.h>
#include <acslam/evaluation/Soak.h>
