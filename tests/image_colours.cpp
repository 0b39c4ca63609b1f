// SPDX-License-Identifier: BSD-3-Clause
/** @file image_colours.cpp
 * @brief Test helper: counts the pixels of a picture near given colours and fails when one
 * has too few, e.g. to check that a screenshot of the live view shows the scene's colours.
 *
 * Usage: acslam_image_colours IMAGE [X,Y,W,H] NAME=R,G,B:MIN [NAME=R,G,B:MIN ...]
 * A pixel counts for a colour when each of its channels is within 40 levels of it (lines are
 * anti-aliased and shaded). X,Y,W,H limits the count to a rectangle (e.g. the window).
 * Prints one line per colour; exit code 0 when every count reaches its MIN, 1 otherwise, 2 on
 * bad usage or an unreadable image.
 */
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv)
{
    if (argc < 3)
    {
        std::fprintf(stderr, "usage: %s IMAGE [X,Y,W,H] NAME=R,G,B:MIN ...\n", argv[0]);
        return 2;
    }
    cv::Mat img = cv::imread(argv[1], cv::IMREAD_COLOR);
    if (img.empty())
    {
        std::fprintf(stderr, "%s: cannot read the image\n", argv[1]);
        return 2;
    }
    int first = 2, x = 0, y = 0, w = 0, h = 0;
    if (std::sscanf(argv[2], "%d,%d,%d,%d", &x, &y, &w, &h) == 4 &&
        std::string(argv[2]).find('=') == std::string::npos)
    {
        img = img(cv::Rect(x, y, w, h) & cv::Rect(0, 0, img.cols, img.rows));
        first = 3;
    }
    bool ok = true;
    for (int i = first; i < argc; i++)
    {
        const std::string arg = argv[i];
        const auto eq = arg.find('=');
        int r = 0, g = 0, b = 0;
        long min = 0;
        if (eq == std::string::npos ||
            std::sscanf(arg.c_str() + eq + 1, "%d,%d,%d:%ld", &r, &g, &b, &min) != 4)
        {
            std::fprintf(stderr, "%s: expected NAME=R,G,B:MIN\n", arg.c_str());
            return 2;
        }
        long n = 0;
        for (int row = 0; row < img.rows; row++)
            for (int col = 0; col < img.cols; col++)
            {
                const cv::Vec3b& v = img.at<cv::Vec3b>(row, col);  // BGR
                n += std::abs(v[2] - r) <= 40 && std::abs(v[1] - g) <= 40 &&
                     std::abs(v[0] - b) <= 40;
            }
        const bool enough = n >= min;
        std::printf("%-20s %8ld pixels (at least %ld)%s\n", arg.substr(0, eq).c_str(), n, min,
                    enough ? "" : "  TOO FEW");
        ok = ok && enough;
    }
    return ok ? 0 : 1;
}
