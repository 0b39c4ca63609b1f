// SPDX-License-Identifier: BSD-3-Clause
/** @file Association.cpp
 * @brief Stage 3 of a particle's step, data association: the gate (accepted(), gateRadii()), one
 * landmark against a measurement (evaluateLandmark()), the best landmark of one measurement
 * (associate()) and the exclusive assignment of a whole scan (planScan(), associateInScan());
 * the weights of what is associated or not.
 */

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

#include <Eigen/LU>

#include "filter/detail/ParticleStep.h"

namespace acslam::step
{
bool ParticleStep::accepted(double logLik, double mahalanobis2) const
{
    if (m_opt.association_threshold_type == ThresholdType::Mahalanobis)
        return mahalanobis2 <= m_opt.association_threshold * m_opt.association_threshold;
    return logLik >= m_opt.association_threshold;
}

double ParticleStep::weightOf(const Association& a)
{
    m_scratch.nisSum += a.ll.mahalanobis2;
    m_scratch.nisCount++;
    return robustLogLik(a.ll, m_opt.likelihood_dof);
}

bool ParticleStep::notApplied(const Association& a, const Measurement& m, double& logLik) const
{
    if (a.outlier)
        logLik += robustLogLik(a.ll, m_opt.likelihood_dof);  // weighed all the same
    else if (a.ambiguous)
        logLik += newLandmarkLogWeight(m);  // as a measurement no landmark explains
    return a.outlier || a.ambiguous;
}

double ParticleStep::newLandmarkLogWeight(const Measurement& m) const
{
    if (m_opt.association_threshold_type == ThresholdType::LogLikelihood)
        return m_opt.association_threshold;
    // The likelihood of a measurement at the gate under the sensor noise alone:
    GaussianLogLik atGate =
        gaussianLogLik2({m_opt.association_threshold, 0.0}, Matrix2::Identity());
    atGate.logLik -= 0.5 * std::log(m.R.determinant());
    return robustLogLik(atGate, m_opt.likelihood_dof);
}

/* Why the radii are safe. Let p_s be the sensor position, z = (z_r, z_b) the measurement and
 * c = p_s + z_r (cos(theta_s + z_b), sin(theta_s + z_b)) the point it measures. A landmark at
 * range r and bearing b passes the gate only if nu^T S^-1 nu <= g^2 with nu = (z_r - r,
 * wrap(z_b - b)) (for LogLikelihood, log N >= T gives nu^T S^-1 nu <= -2 T - 2 log(2 pi) -
 * log det S, and det S >= det R), hence |nu_i| <= g sqrt(S_ii) (Cauchy-Schwarz), with
 * S = H_m P H_m^T + R + H_x Sigma H_x^T. Bounds: |P| <= L (the tier's bound), and from the
 * rows of predictMeasurement()'s Jacobians (|H_m range row| = 1, |H_m bearing row| = 1/r;
 * H_x rows = (a, h) with |a| = 1 and |h| <= s for the range, |a| = 1/r and |h| <= 1 + s/r for
 * the bearing, s = |sensor offset|), h_x Sigma h_x^T <= Lxy |a|^2 + 2 C |a| |h| + Spp h^2,
 * where Lxy bounds the xy block (Gershgorin), C the xy-phi cross terms and Spp = |Sigma_pp|:
 *   |z_r - r| <= dr = g sqrt(L + R_rr + Lxy + 2 C s + Spp s^2), so r <= rMax = z_r + dr;
 *   r |wrap(z_b - b)| <= g sqrt(L + r^2 R_bb + Lxy + 2 C (r + s) + Spp (r + s)^2), largest
 *   at r = rMax: lateral.
 * The landmark lies within |z_r - r| + 2 r |sin(delta/2)| <= dr + lateral of c. The visibility
 * check of CESLAM/ACSLAM only rejects more. A relative margin covers rounding. */
bool ParticleStep::gateRadii(const SharedLandmarkMap& map, const Matrix3* poseCov,
                             const Measurement& m,
                             std::array<double, SharedLandmarkMap::kTiers>& radius) const
{
    const double T = m_opt.association_threshold;
    double g2 = m_opt.association_threshold_type == ThresholdType::Mahalanobis
                    ? T * T
                    : -2 * T - 2 * std::log(2 * M_PI) - std::log(m.R.determinant());
    if (std::isnan(g2)) return false;
    g2 = std::max(g2, mrpt::square(m_opt.new_landmark_threshold));  // no-man's-land too
    const double g = std::sqrt(std::max(g2, 0.0));
    double Lxy = 0, C = 0, Spp = 0;
    if (poseCov)
    {
        const Matrix3& P = *poseCov;
        Lxy = std::max(std::abs(P(0, 0)), std::abs(P(1, 1))) +
              std::max(std::abs(P(0, 1)), std::abs(P(1, 0)));
        // sqrt of squares, not std::hypot (slow): an overflow to inf only widens the search
        C = std::sqrt(
            std::max(P(0, 2) * P(0, 2) + P(1, 2) * P(1, 2), P(2, 0) * P(2, 0) + P(2, 1) * P(2, 1)));
        Spp = std::abs(P(2, 2));
    }
    const double s = std::sqrt(m.sensor.x * m.sensor.x + m.sensor.y * m.sensor.y), zr = m.z[0];
    if (!(zr >= 0)) return false;
    // The lateral bound grows with rMax, so the widest tier's rMax serves every tier: each
    // tier's two square roots are then independent (no wait on the first for the second).
    int top = -1;
    for (int t = 0; t < SharedLandmarkMap::kTiers; t++)
        if (map.tierBound(t) >= 0) top = t;
    if (top < 0) return true;  // no landmark
    const double a = m.R(0, 0) + Lxy + 2 * C * s + Spp * s * s;
    const double rMax = zr + g * std::sqrt(map.tierBound(top) + a), rs = rMax + s;
    const double b = rMax * rMax * m.R(1, 1) + Lxy + 2 * C * rs + Spp * rs * rs;
    for (int t = 0; t <= top; t++)
    {
        const double L = map.tierBound(t);
        if (L < 0) continue;  // empty tier
        radius[t] = g * (std::sqrt(L + a) + std::sqrt(L + b)) * (1 + 1e-3);
        if (!std::isfinite(radius[t])) return false;
    }
    return true;
}

bool ParticleStep::evaluateLandmark(const FastSlamParticle& p, const SensorInWorld& sw,
                                    const Matrix3* poseCov, const Measurement& m, size_t i,
                                    bool checkVisibility, Association& out) const
{
    const Landmark& lm = p.landmarks[i];
    const RangeBearingPrediction pred = predictMeasurement(sw, lm.mean);
    const Matrix2 Q = innovationCovariance(lm, pred, m.R);
    Matrix2 S = Q;
    if (poseCov) S += pred.H_x * (*poseCov) * pred.H_x.transpose();
    if (checkVisibility && !m_opt.use_landmark_ids)  // a known ID is seen, wherever predicted
    {
        const double k = m_opt.visibility_margin_sigma;
        const double dr = k * std::sqrt(S(0, 0)), db = k * std::sqrt(S(1, 1));
        if (pred.z[0] + dr < m.minRange) return false;
        if (m.maxRange > 0 && pred.z[0] - dr > m.maxRange) return false;
        if (m.halfFov < M_PI && std::abs(pred.z[1]) - db > m.halfFov) return false;
    }
    out = {static_cast<int>(i), pred, Q, gaussianLogLik2(innovation(m.z, pred.z), S)};
    return true;
}

Association ParticleStep::associate(const FastSlamParticle& p, const TPose2D& x,
                                    const Matrix3* poseCov, const Measurement& m,
                                    uint32_t measurement)
{
    Association best;
    double nearest2 = std::numeric_limits<double>::infinity();  // smallest d^2 seen
    // Unknown IDs: no landmark accepted, but one within new_landmark_threshold: ambiguous.
    const auto finish = [&]
    {
        best.ambiguous = best.index < 0 && nearest2 < mrpt::square(m_opt.new_landmark_threshold);
        return best;
    };
    const SensorInWorld sw = sensorInWorld(x, m.sensor);  // once for every landmark
    const auto evaluate = [&](size_t i)
    {
        Association a;
        if (!evaluateLandmark(p, sw, poseCov, m, i, m_traits.checksVisibility, a)) return;
        nearest2 = std::min(nearest2, a.ll.mahalanobis2);
        if (!accepted(a.ll.logLik, a.ll.mahalanobis2)) return;
        if (measurement != kNoPairs)
            m_scratch.pairs.push_back({a.ll.logLik, measurement, static_cast<uint32_t>(i)});
        if (a.ll.logLik > best.ll.logLik) best = a;
    };
    if (m_opt.use_landmark_ids)
    {
        const int index = m_ctx.knownIds.find(m.id);
        if (index >= 0 && static_cast<size_t>(index) < p.landmarks.size())
        {
            evaluateLandmark(p, sw, poseCov, m, static_cast<size_t>(index), false, best);
            const double g = m_opt.known_id_gate;
            best.outlier = g > 0 && !(best.ll.mahalanobis2 <= g * g);
            m_scratch.outliers += best.outlier;
        }
        return best;
    }
    std::array<double, SharedLandmarkMap::kTiers> radius{};
    if (p.landmarks.cellSize() <= 0 || !gateRadii(p.landmarks, poseCov, m, radius))
    {
        for (size_t i = 0; i < p.landmarks.size(); i++) evaluate(i);
        return finish();
    }
    const double a = sw.theta + m.z[1];  // the measured point
    const double cx = sw.px + m.z[0] * std::cos(a), cy = sw.py + m.z[0] * std::sin(a);
    const double pad = 1e-9 * (1 + std::abs(cx) + std::abs(cy));  // rounding of c
    for (double& r : radius) r += pad;
    p.landmarks.candidatesNear(cx, cy, radius, m_scratch.candidates);
    for (const uint32_t i : m_scratch.candidates) evaluate(i);  // ascending: ties as before
    return finish();
}

void ParticleStep::planScan(const FastSlamParticle& p, const TPose2D& x, const Matrix3* poseCov)
{
    const std::vector<Measurement>& measurements = m_ctx.measurements;
    const auto n = static_cast<uint32_t>(measurements.size());
    m_scratch.order.resize(n);
    std::iota(m_scratch.order.begin(), m_scratch.order.end(), 0u);
    m_scratch.plan.clear();
    if (!m_opt.exclusive_association || m_opt.use_landmark_ids || n < 2) return;
    // Every gated (measurement, landmark) pair at the prior pose, then the most likely first:
    // each measurement and each landmark used at most once.
    m_scratch.pairs.clear();
    m_scratch.plan.assign(n, Association{});
    for (uint32_t j = 0; j < n; j++)
        m_scratch.plan[j] = associate(p, x, poseCov, measurements[j], j);
    std::stable_sort(m_scratch.pairs.begin(), m_scratch.pairs.end(),
                     [](const Pair& a, const Pair& b) { return a.logLik > b.logLik; });
    // plan[j].index: the landmark assigned (the rest of plan[j] is re-evaluated when applied);
    // -1: none left for it, a new landmark (or ambiguous, as associate() found).
    for (Association& a : m_scratch.plan) a.index = -1;
    m_scratch.assignedLogLik.assign(n, -std::numeric_limits<double>::infinity());
    m_scratch.taken.clear();
    for (const Pair& q : m_scratch.pairs)
    {
        if (m_scratch.plan[q.measurement].index >= 0 ||
            std::find(m_scratch.taken.begin(), m_scratch.taken.end(), q.landmark) !=
                m_scratch.taken.end())
            continue;
        m_scratch.plan[q.measurement].index = static_cast<int>(q.landmark);
        m_scratch.assignedLogLik[q.measurement] = q.logLik;
        m_scratch.taken.push_back(q.landmark);
    }
    // The most confident first: in FastSLAM 2.0 and CESLAM each one corrects the pose for the
    // next.
    std::stable_sort(m_scratch.order.begin(), m_scratch.order.end(),
                     [&](uint32_t a, uint32_t b)
                     { return m_scratch.assignedLogLik[a] > m_scratch.assignedLogLik[b]; });
}

Association ParticleStep::associateInScan(const FastSlamParticle& p, const TPose2D& x,
                                          const Matrix3* poseCov, const Measurement& m, uint32_t j)
{
    if (m_scratch.plan.empty()) return associate(p, x, poseCov, m);
    const Association& planned = m_scratch.plan[j];
    if (planned.index < 0) return planned;
    Association a;  // the planned landmark, predicted from the pose as corrected so far
    evaluateLandmark(p, sensorInWorld(x, m.sensor), poseCov, m, static_cast<size_t>(planned.index),
                     false, a);
    return a;
}

}  // namespace acslam::step
