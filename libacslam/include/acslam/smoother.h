// SPDX-License-Identifier: BSD-3-Clause
/** @file smoother.h
 * @brief The smoother layer of acslam, all of its public headers: nonlinear least squares over
 * a path and a landmark map (Smoother.h). Its target is acslam::smoother (find_package(acslam
 * COMPONENTS smoother)): the filter layer and, to link, Ceres Solver.
 */
#pragma once

#include <acslam/smoother/Smoother.h>
