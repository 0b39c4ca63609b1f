// SPDX-License-Identifier: BSD-3-Clause
/** @file JointCompatibility.cpp
 * @brief Joint compatibility branch and bound with a sequential EKF on the correction.
 */
#include <acslam/filter/JointCompatibility.h>

#include <mrpt/math/distributions.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numeric>

namespace acslam
{
namespace
{
struct Node
{
    Vector3 delta;
    Matrix3 cov;
    double nis, logLik;
};

class Search
{
public:
    Search(const JointProblem& p, const JointOptions& o) : m_p(p), m_o(o)
    {
        const size_t n = p.candidates.size();
        m_order.resize(n);
        std::iota(m_order.begin(), m_order.end(), 0u);
        m_order.erase(std::remove_if(m_order.begin(), m_order.end(),
                                     [&](uint32_t j) { return p.candidates[j].empty(); }),
                      m_order.end());
        std::stable_sort(m_order.begin(), m_order.end(),
                         [&](uint32_t a, uint32_t b)
                         { return p.candidates[a].size() < p.candidates[b].size(); });
        m_chi2.assign(m_order.size() + 1, 0.0);
        for (size_t k = 1; k <= m_order.size(); k++)
            m_chi2[k] = mrpt::math::chi2inv(o.jointProbability, 2 * static_cast<unsigned>(k));
    }

    JointHypothesis run()
    {
        Node root{Vector3::Zero(), m_p.priorCov, 0, 0};
        visit(0, root);
        m_best.nodes = m_nodes;
        return m_best;
    }

private:
    void visit(size_t depth, const Node& node)
    {
        if (depth == m_order.size())
        {
            if (m_pairs.size() > m_best.pairs.size() || (m_pairs.size() == m_best.pairs.size() &&
                                                         !m_pairs.empty() && node.nis < m_best.nis))
            {
                m_best.pairs = m_pairs;
                m_best.delta = node.delta;
                m_best.cov = node.cov;
                m_best.nis = node.nis;
                m_best.logLik = node.logLik;
            }
            return;
        }
        const size_t remaining = m_order.size() - depth;
        const auto hopeless = [&](const Node& n)
        {
            const size_t most = m_pairs.size() + remaining;
            return most < m_best.pairs.size() ||
                   (most == m_best.pairs.size() && n.nis >= m_best.nis && !m_best.pairs.empty());
        };
        const uint32_t o = m_order[depth];
        for (const uint32_t l : m_p.candidates[o])
        {
            if (m_nodes >= m_o.maxNodes)
            {
                m_best.complete = false;
                return;
            }
            if (hopeless(node)) return;
            if (std::find(m_used.begin(), m_used.end(), l) != m_used.end()) continue;
            m_nodes++;
            Vector2 nu;
            Matrix23 H;
            Matrix2 Q;
            m_p.predict(o, l, node.delta, nu, H, Q);
            const Eigen::Matrix<double, 3, 2> PHt = node.cov * H.transpose();
            const Matrix2 S = H * PHt + Q;
            const Matrix2 Si = S.inverse();
            const double d2 = nu.dot(Si * nu);
            if (!(d2 <= m_o.individualGate2)) continue;
            const double nis = node.nis + d2;
            if (!(nis <= m_chi2[m_pairs.size() + 1])) continue;
            const Eigen::Matrix<double, 3, 2> K = PHt * Si;
            Node child;
            child.delta = node.delta + K * nu;
            child.delta[2] = wrapAngle(child.delta[2]);
            const Matrix3 P = node.cov - K * PHt.transpose();
            child.cov = 0.5 * (P + P.transpose());
            child.nis = nis;
            child.logLik =
                node.logLik - 0.5 * d2 - std::log(2 * M_PI) - 0.5 * std::log(S.determinant());
            m_pairs.emplace_back(o, l);
            m_used.push_back(l);
            visit(depth + 1, child);
            m_pairs.pop_back();
            m_used.pop_back();
        }
        if (m_nodes >= m_o.maxNodes)
        {
            m_best.complete = false;
            return;
        }
        m_nodes++;
        if (m_pairs.size() + remaining - 1 >= m_best.pairs.size())  // o left unpaired
            visit(depth + 1, node);
    }

    const JointProblem& m_p;
    const JointOptions& m_o;
    std::vector<uint32_t> m_order;
    std::vector<double> m_chi2;  //!< joint-test threshold for k pairs
    std::vector<std::pair<uint32_t, uint32_t>> m_pairs;
    std::vector<uint32_t> m_used;
    JointHypothesis m_best;
    size_t m_nodes = 0;
};
}  // namespace

JointHypothesis jointCompatibility(const JointProblem& problem, const JointOptions& options)
{
    return Search(problem, options).run();
}

}  // namespace acslam
