// SPDX-License-Identifier: BSD-3-Clause
/** @file app.h
 * @brief The app layer of acslam, all of its public headers: the CLI as a class, its progress
 * line and live view. Its target is acslam::app (find_package(acslam COMPONENTS app)), which
 * brings acslam::evaluation.
 */
#pragma once

#include <acslam/app/LiveView.h>
#include <acslam/app/ProgressLine.h>
#include <acslam/app/SlamApp.h>
