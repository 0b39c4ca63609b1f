// SPDX-License-Identifier: BSD-3-Clause
/** @file main.cpp
 * @brief acslam-cli: replay rawlogs with FastSLAM 1.0/2.0, CESLAM and ACSLAM.
 */
#include <acslam/app/SlamApp.h>

#include <iostream>

int main(int argc, char** argv)
{
    return acslam::cliMain(argc, argv, std::cout, std::cerr);
}
