// SPDX-License-Identifier: BSD-3-Clause
/** @file odometry.h
 * @brief Private helper: exact integration of piecewise-constant odometry (unicycle arcs and
 * the Victoria Park car model), shared by the importers and the calibrations.
 */
#pragma once

#include <acslam/filter/range_bearing.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace acslam::detail
{
/** Exact motion of a unicycle at speed v [m/s] and yaw rate w [rad/s] for dt [s]. */
inline TPose2D unicycleArc(double v, double w, double dt)
{
    const double d = v * dt, th = w * dt;
    if (std::abs(th) < 1e-6)  // series of sin(th)/th and (1 - cos th)/th
        return {d * (1 - th * th / 6), d * th / 2 * (1 - th * th / 12), th};
    return {d * std::sin(th) / th, d * (1 - std::cos(th)) / th, th};
}

/** Motion of the rear axle centre of the Victoria Park car (Guivant & Nebot) for dt [s]:
 * `speed` [m/s] of the rear left wheel, which sits H [m] left of that centre, `steering`
 * [rad], wheelbase L [m]: vc = speed / (1 - tan(steering) H / L), yaw rate vc tan(steering) / L. */
inline TPose2D carAxleArc(double speed, double steering, double H, double L, double dt)
{
    const double tanSteer = std::tan(steering);
    const double vc = speed / (1 - tanSteer * H / L);  // at the rear axle centre
    return unicycleArc(vc, vc * tanSteer / L, dt);
}

/** Motion of a point mounted at (a, b, 0) [m] on a frame that moved by `axle`:
 * S^-1 (+) axle (+) S, S = (a, b, 0). */
inline TPose2D mountedIncrement(const TPose2D& axle, double a, double b)
{
    const double c = std::cos(axle.phi), sn = std::sin(axle.phi);
    return TPose2D{axle.x + a * c - b * sn - a, axle.y + a * sn + b * c - b, axle.phi};
}

/** Integrates odometry held constant from each sample's time to the next one's (zero motion
 * before the first sample; the last one holds on). Times must not decrease; of equal times the
 * later sample wins. Calls must move forward in time. */
class PiecewiseOdometry
{
public:
    explicit PiecewiseOdometry(const std::vector<double>& times) : m_times(times) {}

    /** Increment from `from` to `to` in the frame at `from`; piece(k, dt) is the increment of
     * sample k held for dt. */
    template <typename Piece>
    TPose2D increment(double from, double to, Piece piece)
    {
        TPose2D acc{0, 0, 0};
        double t = from;
        while (t < to)
        {
            while (m_next < m_times.size() && m_times[m_next] <= t) m_next++;
            const double end = m_next < m_times.size() ? std::min(m_times[m_next], to) : to;
            if (m_next > 0) acc = compose(acc, piece(m_next - 1, end - t));
            t = end;
        }
        return acc;
    }

private:
    const std::vector<double>& m_times;
    size_t m_next = 0;  //!< first sample after the current time
};

}  // namespace acslam::detail
