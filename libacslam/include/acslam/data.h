// SPDX-License-Identifier: BSD-3-Clause
/** @file data.h
 * @brief The data layer of acslam, all of its public headers: rawlogs, datasets, ground truth,
 * importers, the simulator, calibration. Its target is acslam::data (find_package(acslam
 * COMPONENTS data)), which brings acslam::filter.
 */
#pragma once

#include <acslam/data/Calibration.h>
#include <acslam/data/Dataset.h>
#include <acslam/data/GroundTruth.h>
#include <acslam/data/Importers.h>
#include <acslam/data/RawlogReader.h>
#include <acslam/data/Simulator.h>
