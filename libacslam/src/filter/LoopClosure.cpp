// SPDX-License-Identifier: BSD-3-Clause
/** @file LoopClosure.cpp
 * @brief The drift gate, the joint match, the relaxation of the loop and the merging of the
 * landmarks it makes coincide.
 */
#include "filter/detail/LoopCloser.h"

#include <mrpt/math/distributions.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

namespace acslam
{
namespace
{
/** The pose `x` moved rigidly with the correction delta of the pose at `pivot`: rotated by
 * delta_phi about the pivot's position, then shifted by (delta_x, delta_y). */
TPose2D moved(const TPose2D& x, const Vector2& pivot, const Vector3& delta)
{
    const double c = std::cos(delta[2]), s = std::sin(delta[2]);
    const double dx = x.x - pivot.x(), dy = x.y - pivot.y();
    return {pivot.x() + delta[0] + c * dx - s * dy, pivot.y() + delta[1] + s * dx + c * dy,
            wrapAngle(x.phi + delta[2])};
}

/** d moved(x, pivot, delta) / d delta. */
Matrix3 movedJacobian(const TPose2D& x, const Vector2& pivot, const Vector3& delta)
{
    const double c = std::cos(delta[2]), s = std::sin(delta[2]);
    const double dx = x.x - pivot.x(), dy = x.y - pivot.y();
    Matrix3 G = Matrix3::Identity();
    G(0, 2) = -s * dx - c * dy;
    G(1, 2) = c * dx - s * dy;
    return G;
}

/** Largest eigenvalue of S^-1 A for 2x2 symmetric S > 0, A >= 0. */
double largestRelativeEigenvalue(const Matrix2& S, const Matrix2& A)
{
    const Matrix2 M = S.inverse() * A;
    const double tr = M.trace(), det = M.determinant();
    return 0.5 * (tr + std::sqrt(std::max(0.0, tr * tr - 4 * det)));
}

}  // namespace

ClosureOutcome LoopCloser::detect(const SharedLandmarkMap& map, const SharedPath& path, size_t step,
                                  const PoseGaussian& prior,
                                  const std::vector<ClosureObservation>& window,
                                  const ClosureSync& sync,
                                  const std::function<int(int32_t)>* indexOfId) const
{
    ClosureOutcome out;
    // Known IDs pair each measurement with its own landmark (chance plays no part), but one
    // pairing would leave the correction to the drift prior: as many as unknown IDs need.
    const size_t minPairs = m_opt.min_pairs;
    if (m_opt.mode == LoopClosureMode::None || path.empty() || path.end() != step ||
        window.size() < minPairs || map.empty())
        return out;
    const bool knownIds = indexOfId != nullptr;
    const ObservationPoses poses = observationPoses(path, step, prior, window);
    out.verdict = ClosureVerdict::JustClosed;
    if (justClosed(path, step, sync, window)) return out;
    const OldLandmarks around =
        oldLandmarks(map, path, step, prior, window, sync, indexOfId, poses.reach);
    out.verdict = ClosureVerdict::NoOld;
    if (around.old.empty()) return out;
    const DriftGate gate = driftGate(map, prior, window, poses, around.old, knownIds);
    out.verdict = ClosureVerdict::FewCandidates;
    if (gate.withCandidates < minPairs) return out;
    const JointMatch match = jointMatch(map, prior, window, poses, around.old, gate);
    const JointHypothesis& h = match.best;
    out.nodes = h.nodes;
    out.complete = h.complete;
    out.verdict = ClosureVerdict::FewPairs;
    if (h.pairs.size() < minPairs) return out;

    out.detected = true;
    out.step = step;
    out.delta = h.delta;
    out.driftCov = match.problem.priorCov;
    out.anchor = path.begin();
    for (const auto& [o, k] : h.pairs)
    {
        out.pairs.emplace_back(o, around.old[k].index);
        out.anchor = std::max<size_t>(out.anchor, map[around.old[k].index].seen);
    }
    out.chance = chance(match, gate, around.old.size(), poses.reach, window);
    out.verdict = judge(h, out.chance, knownIds,
                        [&] { return contradictions(map, around.near, out, prior, window); });
    out.accepted = out.verdict == ClosureVerdict::Accepted;
    if (out.accepted) out.logWeight = -0.5 * h.delta.dot(out.driftCov.inverse() * h.delta);
    return out;
}

ObservationPoses LoopCloser::observationPoses(const SharedPath& path, size_t step,
                                              const PoseGaussian& prior,
                                              const std::vector<ClosureObservation>& window) const
{
    ObservationPoses poses;
    poses.from.resize(window.size());
    const size_t last = step - 1;
    const Vector2 pt(prior.mean.x, prior.mean.y);
    for (size_t o = 0; o < window.size(); o++)
    {
        const size_t s = window[o].step;
        ObservationPose& f = poses.from[o];
        if (s == step)
        {
            f = {prior.mean, Matrix3::Zero(), true};
        }
        else if (path.has(s) && s < step)
        {
            f = {path[s].pose, path.drift(s, last, pt, m_opt.drift_noise) + prior.cov, true};
        }
        if (!f.usable) continue;
        poses.reach = std::max(poses.reach, std::hypot(f.pose.x - pt.x(), f.pose.y - pt.y()) +
                                                window[o].z[0] +
                                                std::hypot(window[o].sensor.x, window[o].sensor.y));
    }
    return poses;
}

namespace
{
/** Twice the window's largest sensor range (0 if all are unlimited). */
double sensorTravelOf(const std::vector<ClosureObservation>& window)
{
    double sensorTravel = 0;
    for (const auto& w : window) sensorTravel = std::max(sensorTravel, 2 * w.maxRange);
    return sensorTravel;
}
}  // namespace

bool LoopCloser::justClosed(const SharedPath& path, size_t step, const ClosureSync& sync,
                            const std::vector<ClosureObservation>& window) const
{
    const double minTravel = m_opt.min_travel > 0 ? m_opt.min_travel : sensorTravelOf(window);
    const size_t last = step - 1;
    return sync.closed != UINT32_MAX && path.has(sync.closed) && path.has(last) &&
           path[last].travelled - path[sync.closed].travelled < minTravel / 2;
}

OldLandmarks LoopCloser::oldLandmarks(const SharedLandmarkMap& map, const SharedPath& path,
                                      size_t step, const PoseGaussian& prior,
                                      const std::vector<ClosureObservation>& window,
                                      const ClosureSync& sync,
                                      const std::function<int(int32_t)>* indexOfId,
                                      double reach) const
{
    OldLandmarks around;
    std::vector<uint32_t>& near = around.near;
    if (indexOfId)
    {
        for (const auto& w : window)
        {
            const int i = (*indexOfId)(w.id);
            if (i >= 0 && static_cast<size_t>(i) < map.size()) near.push_back(uint32_t(i));
        }
        std::sort(near.begin(), near.end());
        near.erase(std::unique(near.begin(), near.end()), near.end());
    }
    else
    {
        std::array<double, SharedLandmarkMap::kTiers> radius;
        radius.fill(reach + m_opt.max_jump);
        map.candidatesNear(prior.mean.x, prior.mean.y, radius, near);
    }
    const double sensorTravel = sensorTravelOf(window);
    for (const uint32_t i : near)
    {
        const Landmark& lm = map[i];
        if (static_cast<size_t>(lm.seen) + 1 >= step) continue;  // seen last step: not old
        if (!leftBehind(path, lm.seen, sensorTravel)) continue;
        around.old.push_back(
            {i, capped(driftSince(path, step, prior, lm.seen, sync, m_opt.drift_noise))});
    }
    return around;
}

DriftGate LoopCloser::driftGate(const SharedLandmarkMap& map, const PoseGaussian& prior,
                                const std::vector<ClosureObservation>& window,
                                const ObservationPoses& poses, const std::vector<OldLandmark>& old,
                                bool knownIds) const
{
    DriftGate gate;
    gate.candidates.resize(window.size());
    const Vector2 pt(prior.mean.x, prior.mean.y);
    size_t& widest = gate.widest;
    // A radius about each measured point beyond which no old landmark can pass its drift gate
    // (a Cartesian bound of the gate below, with a margin), so that most pairs cost no
    // prediction: per landmark, its drift's position and heading deviations.
    std::vector<std::pair<double, double>> spread(old.size());
    for (size_t k = 0; k < old.size(); k++)
    {
        const Matrix3& D = old[k].D;
        spread[k] = {std::sqrt(std::max(D(0, 0), D(1, 1)) + std::abs(D(0, 1))) +
                         std::sqrt(eigenvalueBound(map[old[k].index].cov)),
                     std::sqrt(std::max(D(2, 2), 0.0))};
    }
    const double g = std::sqrt(m_gate2);
    for (size_t o = 0; o < window.size(); o++)
    {
        const ObservationPose& from = poses.from[o];
        if (!from.usable) continue;
        const auto& w = window[o];
        const TPose2D sw = compose(from.pose, w.sensor);
        const Vector2 c(sw.x + w.z[0] * std::cos(sw.phi + w.z[1]),
                        sw.y + w.z[0] * std::sin(sw.phi + w.z[1]));
        const double lever = (c - pt).norm();
        const Matrix3& rel = from.relative;
        const double own = std::sqrt(w.R(0, 0)) + w.z[0] * std::sqrt(w.R(1, 1)) +
                           std::sqrt(std::max(rel(0, 0), rel(1, 1)) + std::abs(rel(0, 1))) +
                           (lever + w.z[0]) * std::sqrt(std::max(rel(2, 2), 0.0));
        std::vector<GateCandidate>& cands = gate.candidates[o];
        for (size_t k = 0; k < old.size(); k++)
        {
            const Landmark& lm = map[old[k].index];
            if (knownIds && lm.id != w.id) continue;
            const double reachable =
                2 * g * (spread[k].first + lever * spread[k].second + own) + 1e-6;
            if (!knownIds && (lm.mean - c).squaredNorm() > reachable * reachable) continue;
            const RangeBearingPrediction pred = predictMeasurement(from.pose, w.sensor, lm.mean);
            const Matrix23 H = pred.H_x * movedJacobian(from.pose, pt, Vector3::Zero());
            const Matrix2 Q = innovationCovariance(lm, pred, w.R) +
                              pred.H_x * from.relative * pred.H_x.transpose();
            const Matrix2 usual = Q + H * prior.cov * H.transpose();
            const Matrix2 A = H * (old[k].D - prior.cov) * H.transpose();
            if (!(largestRelativeEigenvalue(usual, A) > m_opt.drift_ratio)) continue;
            const Vector2 nu = innovation(w.z, pred.z);
            const double d2 = nu.dot((usual + A).inverse() * nu);
            if (!(d2 <= m_gate2)) continue;
            cands.push_back({d2, static_cast<uint32_t>(k)});
            if (widest == DriftGate::kNone || old[k].D.trace() > old[widest].D.trace()) widest = k;
        }
        if (!cands.empty()) gate.withCandidates++;
        std::sort(cands.begin(), cands.end(),
                  [](const GateCandidate& a, const GateCandidate& b) { return a.d2 < b.d2; });
    }
    return gate;
}

JointMatch LoopCloser::jointMatch(const SharedLandmarkMap& map, const PoseGaussian& prior,
                                  const std::vector<ClosureObservation>& window,
                                  const ObservationPoses& poses,
                                  const std::vector<OldLandmark>& old, const DriftGate& gate) const
{
    JointMatch match;
    JointProblem& problem = match.problem;
    if (gate.widest != DriftGate::kNone) problem.priorCov = old[gate.widest].D;
    problem.candidates.resize(window.size());
    for (size_t o = 0; o < window.size(); o++)
        for (const GateCandidate& c : gate.candidates[o]) problem.candidates[o].push_back(c.old);
    const Vector2 pt(prior.mean.x, prior.mean.y);
    problem.predict =
        [&map, &window, &from = poses.from, &old, pt](uint32_t o, uint32_t k, const Vector3& delta,
                                                      Vector2& nu, Matrix23& H, Matrix2& Q)
    {
        const auto& w = window[o];
        const Landmark& lm = map[old[k].index];
        const TPose2D x = moved(from[o].pose, pt, delta);
        const RangeBearingPrediction pred = predictMeasurement(x, w.sensor, lm.mean);
        H = pred.H_x * movedJacobian(from[o].pose, pt, delta);
        Q = innovationCovariance(lm, pred, w.R) +
            pred.H_x * from[o].relative * pred.H_x.transpose();
        nu = innovation(w.z, pred.z);
    };
    JointOptions jo;
    jo.individualGate2 = m_gate2;
    jo.jointProbability = m_opt.joint_probability;
    jo.maxNodes = m_opt.max_nodes;
    match.best = jointCompatibility(problem, jo);
    return match;
}

/* How many matches as large as this one chance would give: the seeds (two pairings fix a
 * correction) times, for each further pairing, the chance that some old landmark falls in
 * its gate (the landmarks' density times the gate's area in the plane). */
double LoopCloser::chance(const JointMatch& match, const DriftGate& gate, size_t oldCount,
                          double reach, const std::vector<ClosureObservation>& window) const
{
    const JointHypothesis& h = match.best;
    size_t seeds = 0;
    for (const auto& c : gate.candidates) seeds += c.size();
    std::vector<double> area;
    for (const auto& [o, k] : h.pairs)
    {
        Vector2 nu;
        Matrix23 H;
        Matrix2 Q;
        match.problem.predict(o, k, h.delta, nu, H, Q);
        const Matrix2 S = H * h.cov * H.transpose() + Q;
        area.push_back(M_PI * m_gate2 * window[o].z[0] * std::sqrt(std::max(0.0, S.determinant())));
    }
    return expectedChanceMatches(oldCount, reach + m_opt.max_jump, seeds, gate.withCandidates,
                                 std::move(area));
}

double LoopCloser::expectedChanceMatches(size_t oldCount, double radius, size_t seeds,
                                         size_t withCandidates, std::vector<double> areas)
{
    const double density = static_cast<double>(oldCount) / (M_PI * radius * radius);
    std::sort(areas.begin(), areas.end());
    const double s = static_cast<double>(seeds);
    double chance = 0.5 * s * s;
    for (size_t j = 0; j + 2 < areas.size(); j++) chance *= std::min(1.0, density * areas[j]);
    const double others = static_cast<double>(withCandidates) - 2;
    for (size_t j = 0; j + 2 < areas.size(); j++)
        chance *= (others - static_cast<double>(j)) / static_cast<double>(j + 1);
    return chance;
}

// Applied only if the match asks for a correction that its own uncertainty cannot explain.
ClosureVerdict LoopCloser::judge(const JointHypothesis& h, double chance, bool knownIds,
                                 const std::function<size_t()>& contradictions) const
{
    const double significance = h.delta.dot(h.cov.inverse() * h.delta);
    if (!(significance > mrpt::math::chi2inv(m_opt.joint_probability, 3)))
        return ClosureVerdict::Insignificant;
    if (!(std::hypot(h.delta[0], h.delta[1]) <= m_opt.max_jump) ||
        !(std::abs(h.delta[2]) <= m_opt.max_turn))
        return ClosureVerdict::TooLarge;
    if (!knownIds && !(chance <= m_opt.max_chance)) return ClosureVerdict::Chance;
    if (contradictions() >= 2) return ClosureVerdict::Contradicted;
    return ClosureVerdict::Accepted;
}

/* A correction moves the pose away from the landmarks it is tracking now. Those created since
 * the loop began move with it (the relaxation takes them along); one created before, that
 * this step's measurement finds at the prior pose but no longer at the corrected one, is
 * evidence against the closure: the pose is tied to an older part of the map than the one the
 * match chose. */
size_t LoopCloser::contradictions(const SharedLandmarkMap& map, const std::vector<uint32_t>& near,
                                  const ClosureOutcome& out, const PoseGaussian& prior,
                                  const std::vector<ClosureObservation>& window) const
{
    const Vector2 pt(prior.mean.x, prior.mean.y);
    const TPose2D corrected = moved(prior.mean, pt, out.delta);
    size_t count = 0;
    for (uint32_t o = 0; o < window.size(); o++)
    {
        const ClosureObservation& w = window[o];
        if (w.step != out.step) continue;
        const bool paired = std::any_of(out.pairs.begin(), out.pairs.end(),
                                        [&](const auto& q) { return q.first == o; });
        if (paired) continue;
        bool before = false, after = false;
        for (const uint32_t i : near)
        {
            const Landmark& lm = map[i];
            if (lm.born > out.anchor) continue;  // moves with the loop
            const auto fits = [&](const TPose2D& x)
            {
                const RangeBearingPrediction pred = predictMeasurement(x, w.sensor, lm.mean);
                const Matrix2 S = innovationCovariance(lm, pred, w.R) +
                                  pred.H_x * prior.cov * pred.H_x.transpose();
                const Vector2 nu = innovation(w.z, pred.z);
                return nu.dot(S.inverse() * nu) <= m_gate2;
            };
            before = before || fits(prior.mean);
            after = after || fits(corrected);
        }
        count += before && !after;
    }
    return count;
}

/* The drift the path allows can be far wider than a filter that sees landmarks drifts (it is
 * dead reckoning's, and a rawlog's odometry noise is often inflated for the proposal's sake):
 * its position and heading standard deviations are capped at a third of max_jump and
 * max_turn, the largest correction a closure may make, keeping its correlations. */
Matrix3 LoopCloser::capped(const Matrix3& D) const
{
    const double sxy = std::sqrt(std::max({D(0, 0), D(1, 1), 0.0}));
    const double sphi = std::sqrt(std::max(D(2, 2), 0.0));
    const double kxy = sxy > m_opt.max_jump / 3 ? m_opt.max_jump / 3 / sxy : 1.0;
    const double kphi = sphi > m_opt.max_turn / 3 ? m_opt.max_turn / 3 / sphi : 1.0;
    const Eigen::DiagonalMatrix<double, 3> T(kxy, kxy, kphi);
    return T * D * T;
}

bool LoopCloser::leftBehind(const SharedPath& path, size_t seen, double sensorTravel) const
{
    if (path.empty()) return false;
    const double minTravel = m_opt.min_travel > 0 ? m_opt.min_travel : sensorTravel;
    const size_t s = std::min(std::max(seen, path.begin()), path.end() - 1);
    return path[path.end() - 1].travelled - path[s].travelled >= minTravel;
}

Matrix3 LoopCloser::driftSince(const SharedPath& path, size_t step, const PoseGaussian& prior,
                               size_t seen, const ClosureSync& sync, PathNoise w)
{
    const size_t last = step - 1;
    const Vector2 pt(prior.mean.x, prior.mean.y);
    const size_t a = std::min(std::max<size_t>(seen, path.begin()), last);
    Matrix3 D = path.drift(a, last, pt, w);
    if (sync.step != UINT32_MAX && path.has(sync.step) && sync.step <= last)
    {
        const size_t lo = std::max<size_t>(std::min<size_t>(sync.seen, a), path.begin());
        const size_t hi = std::min(std::max<size_t>(sync.seen, a), last);
        const auto& far = path[hi].pose;
        const Matrix3 via =
            path.drift(sync.step, last, pt, w) + path.drift(lo, hi, Vector2(far.x, far.y), w);
        if (via.trace() < D.trace()) D = via;
    }
    return D + prior.cov;
}

void LoopCloser::apply(ClosureOutcome& out, SharedLandmarkMap& map, SharedPath& path, size_t step,
                       PoseGaussian& prior, bool knownIds) const
{
    if (!out.accepted) return;
    if (m_opt.mode == LoopClosureMode::CorrectMap)
    {
        relax(out, map, path, step, prior);
        if (!knownIds && m_opt.merge_sigma > 0)
        {
            std::vector<uint32_t> movedList;
            movedList.swap(out.merged);  // relax() leaves the moved landmarks there
            merge(out, map, movedList);
        }
        else
            out.merged.clear();
    }
    prior.mean = moved(prior.mean, Vector2(prior.mean.x, prior.mean.y), out.delta);
}

/* The relaxation is the linear smoother of the odometry chain since the loop began (the
 * anchor's pose held fixed) given the closing correction delta of the current pose: with C_kt
 * the odometry-only covariance of step k's pose with the current one and C the current pose's
 * own (SharedPath::cross(), drift()), step k moves by C_kt C^-1 delta, which is exactly what a
 * chain of odometry constraints closed by one constraint gives, linearized. A landmark created
 * at step k moves rigidly with that step's pose; with closure_inflate its covariance grows by
 * what the correction leaves uncertain about that pose (C_kk - C_kt C^-1 C_tk, scaled down when
 * the correction is smaller than the odometry-only drift expects). */
void LoopCloser::relax(ClosureOutcome& out, SharedLandmarkMap& map, SharedPath& path, size_t step,
                       const PoseGaussian& prior) const
{
    out.merged.clear();
    const size_t a = std::max(out.anchor, path.begin());
    if (a + 1 >= step) return;  // no step of the loop in the path
    const size_t last = step - 1, n = step - a;
    const Vector2 pt(prior.mean.x, prior.mean.y);
    const PathNoise w = m_opt.relax_noise;
    const Matrix3 C = path.drift(a, last, pt, w) + prior.cov;
    const Eigen::LDLT<Matrix3> Cf(C);
    if (Cf.info() != Eigen::Success) return;
    const Vector3 gain = Cf.solve(out.delta);
    const double scale = std::min(1.0, out.delta.dot(gain) / 3);  // realized drift vs expected

    std::vector<TPose2D> before(n);
    std::vector<Vector3> change(n, Vector3::Zero());
    std::vector<Matrix3> leftOver(n, Matrix3::Zero());
    for (size_t j = 0; j < n; j++) before[j] = path[a + j].pose;
    if (m_opt.relax == Relaxation::Split) splitCorrection(out, path, a, step, prior, change);
    for (size_t j = 1; j < n; j++)
    {
        const size_t k = a + j;
        const Vector2 pk(before[j].x, before[j].y);
        const Matrix3 Ckt = path.cross(a, k, pk, pt, w);
        if (m_opt.relax == Relaxation::Chain) change[j] = Ckt * gain;
        if (m_opt.inflate)
        {
            const Matrix3 rest = path.drift(a, k, pk, w) - Ckt * Cf.solve(Ckt.transpose());
            leftOver[j] = scale * 0.5 * (rest + rest.transpose());
        }
    }
    path.rewrite(a,
                 [&](size_t k, const TPose2D& x)
                 {
                     const Vector3& d = change[k - a];
                     return TPose2D{x.x + d[0], x.y + d[1], wrapAngle(x.phi + d[2])};
                 });

    // Each landmark created on the loop moves with the pose it was created from.
    for (size_t i = 0; i < map.size(); i++)
    {
        const size_t born = map[i].born;
        if (born <= a || born >= step) continue;
        const size_t j = born - a;
        const double c = std::cos(change[j][2]), s = std::sin(change[j][2]);
        Matrix2 Rot;
        Rot << c, -s, s, c;
        const Vector2 b0(before[j].x, before[j].y), d(change[j][0], change[j][1]);
        map.modify(i,
                   [&](Landmark& lm)
                   {
                       const Vector2 r = lm.mean - b0;
                       lm.mean = b0 + d + Rot * r;
                       lm.cov = Rot * lm.cov * Rot.transpose();
                       if (m_opt.inflate)
                       {  // the landmark's position as a function of its pose's error
                           Matrix23 J;
                           J << 1, 0, -r.y(), 0, 1, r.x();
                           lm.cov += J * leftOver[j] * J.transpose();
                       }
                   });
        out.merged.push_back(static_cast<uint32_t>(i));
        out.moved++;
    }
}

/* Split: the heading correction spread in proportion to each step's heading noise, each
 * step's displacement turned by the heading correction at its start, then the position error
 * left at the current pose spread in proportion to each step's position noise. */
void LoopCloser::splitCorrection(const ClosureOutcome& out, const SharedPath& path, size_t a,
                                 size_t step, const PoseGaussian& prior,
                                 std::vector<Vector3>& change) const
{
    const size_t last = step - 1, n = step - a;
    const size_t w = static_cast<size_t>(m_opt.relax_noise);
    const auto sums = [&](size_t k) -> const NoiseSums& { return path[k].sums[w]; };
    const auto heading = [&](size_t k)
    { return (k == step ? sums(last).n[5] + prior.cov(2, 2) : sums(k).n[5]) - sums(a).n[5]; };
    const auto position = [&](size_t k)
    {
        const NoiseSums& e = sums(std::min(k, last));
        const double extra = k == step ? prior.cov(0, 0) + prior.cov(1, 1) : 0;
        return e.n[0] + e.n[3] + extra - sums(a).n[0] - sums(a).n[3];
    };
    const double totalHeading = heading(step), totalPosition = position(step);
    const auto fraction = [&](double part, double total, size_t k)
    { return total > 0 ? part / total : static_cast<double>(k - a) / static_cast<double>(n); };
    const auto poseAt = [&](size_t k) { return k == step ? prior.mean : path[k].pose; };
    // Heading first: the positions each turned step's displacement leads to.
    std::vector<Vector2> p(n + 1);
    std::vector<double> turn(n + 1, 0.0);
    p[0] = Vector2(path[a].pose.x, path[a].pose.y);
    for (size_t j = 1; j <= n; j++)
    {
        const TPose2D x0 = poseAt(a + j - 1), x1 = poseAt(a + j);
        turn[j] = fraction(heading(a + j), totalHeading, a + j) * out.delta[2];
        const double c = std::cos(turn[j - 1]), s = std::sin(turn[j - 1]);
        const double dx = x1.x - x0.x, dy = x1.y - x0.y;
        p[j] = p[j - 1] + Vector2(c * dx - s * dy, s * dx + c * dy);
    }
    const Vector2 target = Vector2(prior.mean.x + out.delta[0], prior.mean.y + out.delta[1]);
    const Vector2 rest = target - p[n];
    for (size_t j = 1; j < n; j++)
    {
        const TPose2D x = poseAt(a + j);
        const Vector2 q = p[j] + fraction(position(a + j), totalPosition, a + j) * rest;
        change[j] = Vector3(q.x() - x.x, q.y() - x.y, turn[j]);
    }
}

void LoopCloser::merge(ClosureOutcome& out, SharedLandmarkMap& map,
                       const std::vector<uint32_t>& movedList) const
{
    out.merged.clear();
    std::vector<char> gone(map.size(), 0);
    std::vector<uint32_t> near;
    const double g2 = m_opt.merge_sigma * m_opt.merge_sigma;
    for (const uint32_t i : movedList)
    {
        const Landmark& lm = map[i];
        std::array<double, SharedLandmarkMap::kTiers> radius;
        for (int t = 0; t < SharedLandmarkMap::kTiers; t++)
            radius[t] = m_opt.merge_sigma *
                        std::sqrt(eigenvalueBound(lm.cov) + std::max(0.0, map.tierBound(t))) *
                        (1 + 1e-6);
        map.candidatesNear(lm.mean.x(), lm.mean.y(), radius, near);
        double best = std::numeric_limits<double>::infinity();
        uint32_t into = 0;
        for (const uint32_t k : near)
        {
            if (k == i || gone[k] || map[k].born > out.anchor) continue;  // old ones only
            const Vector2 d = map[k].mean - lm.mean;
            const double d2 = d.dot((map[k].cov + lm.cov).inverse() * d);
            if (d2 <= g2 && d2 < best) best = d2, into = k;
        }
        if (!std::isfinite(best)) continue;
        const Matrix2 Ii = lm.cov.inverse(), Ik = map[into].cov.inverse();
        const Matrix2 P = (Ii + Ik).inverse();
        const Vector2 m = P * (Ii * lm.mean + Ik * map[into].mean);
        const Landmark young = lm;
        map.modify(into,
                   [&](Landmark& o)
                   {
                       o.mean = m;
                       o.cov = 0.5 * (P + P.transpose());
                       o.seen = std::max(o.seen, young.seen);
                       o.existence = std::max(o.existence, young.existence);
                       o.hits = static_cast<uint16_t>(
                           std::min<unsigned>(0xffff, unsigned(o.hits) + young.hits));
                       o.observations += young.observations;
                   });
        gone[i] = 1;
        out.merged.push_back(i);
    }
    std::sort(out.merged.rbegin(), out.merged.rend());
}

}  // namespace acslam
