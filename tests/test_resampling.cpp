// SPDX-License-Identifier: BSD-3-Clause
/** @file test_resampling.cpp
 * @brief ESS (eq. 9-10), the ESS-to-count rule, tournament selection and resampling to a new
 * particle count through FastSlamPdf.
 */
#include <acslam/filter/FastSlamPdf.h>
#include <acslam/filter/Resampling.h>
#include <mrpt/config/CConfigFileMemory.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "test_common.h"

using namespace acslam;
using mrpt::bayes::CParticleFilter;

TEST_CASE("ESS of known weight vectors", "[resampling]")
{
    CHECK(effectiveSampleSize(std::vector<double>(17, -3.0)) == Approx(17.0));
    std::vector<double> one(10, -std::numeric_limits<double>::infinity());
    one[4] = 0;
    CHECK(effectiveSampleSize(one) == Approx(1.0));
    // Two equal weights among four: ESS = 1 / sum w^2 = 2.
    CHECK(effectiveSampleSize({0.0, 0.0, -1e9, -1e9}) == Approx(2.0));
    // Offsets in log space do not matter, nor does underflow of exp(log_w).
    CHECK(effectiveSampleSize({-2000.0, -2000.0 + std::log(3.0)}) ==
          Approx(1.0 / (0.0625 + 0.5625)));
    CHECK(effectiveSampleSize({}) == 0);
}

TEST_CASE("ESS-to-count rule: bounds, ends and monotonicity", "[resampling]")
{
    const size_t M = 16, lo = 10, hi = 20;
    CHECK(particleCountFromEss(M, M, lo, hi) == lo);  // equal weights: fewest
    CHECK(particleCountFromEss(1, M, lo, hi) == hi);  // degenerate: most
    size_t prev = hi;
    for (double ess = 1; ess <= M; ess += 0.25)
    {
        const size_t n = particleCountFromEss(ess, M, lo, hi);
        CHECK(n >= lo);
        CHECK(n <= hi);
        CHECK(n <= prev);
        prev = n;
    }
    CHECK(particleCountFromEss(0.1, M, lo, hi) == hi);  // out-of-range ESS is clamped
    CHECK(particleCountFromEss(1e6, M, lo, hi) == lo);
}

TEST_CASE("tournament with k = M: the heaviest always wins", "[resampling]")
{
    mrpt::random::CRandomGenerator rng(3);
    const std::vector<double> logW{-5, -1, -7, -0.5, -2, -3};
    for (size_t count : {1u, 6u, 13u})
    {
        const auto idx = tournamentSelection(logW, count, logW.size(), rng);
        REQUIRE(idx.size() == count);
        for (size_t i : idx) CHECK(i == 3);
    }
}

TEST_CASE("tournament with k = 2: win frequency is 2 r / (M (M - 1)) by rank", "[resampling]")
{
    mrpt::random::CRandomGenerator rng(11);
    const size_t M = 8, N = 80000;
    std::vector<double> logW(M);
    for (size_t i = 0; i < M; i++) logW[i] = -double((i * 5) % M);  // distinct, shuffled ranks
    const auto idx = tournamentSelection(logW, N, 2, rng);
    std::vector<double> wins(M, 0);
    for (size_t i : idx) wins[i]++;
    for (size_t i = 0; i < M; i++)
    {
        // rank r = number of particles lighter than i
        size_t r = 0;
        for (size_t j = 0; j < M; j++) r += logW[j] < logW[i];
        const double p = 2.0 * r / (M * (M - 1.0));
        const double sigma = std::sqrt(N * p * (1 - p));
        INFO("particle " << i << " rank " << r);
        CHECK(std::abs(wins[i] - N * p) <= 4 * sigma + 1e-9);
    }
    CHECK(wins[3] == 0);  // the lightest (log_w = -7) never wins a tournament of two
}

TEST_CASE("systematic resampling: counts are floor/ceil of N w", "[resampling]")
{
    mrpt::random::CRandomGenerator rng(42);
    const size_t M = 50;
    std::vector<double> logW(M), w(M);
    for (size_t i = 0; i < M; i++) w[i] = (i + 1) / (M * (M + 1) / 2.0), logW[i] = std::log(w[i]);
    for (size_t count : {M, size_t(20), size_t(200)})
    {
        const auto idx = proportionalResampling(CParticleFilter::prSystematic, logW, count, rng);
        REQUIRE(idx.size() == count);
        std::vector<double> n(M, 0);
        for (size_t i : idx) n.at(i)++;
        for (size_t i = 0; i < M; i++) CHECK(std::abs(n[i] - count * w[i]) < 1.0 + 1e-9);
    }
    CHECK_THROWS(proportionalResampling(
        static_cast<CParticleFilter::TParticleResamplingAlgorithm>(99), logW, M, rng));
}

namespace
{
/** A PDF whose particles carry their index in pose.x, with the given log-weights. */
FastSlamPdf makePdf(Algorithm a, const std::vector<double>& logW)
{
    FastSlamPdf pdf(logW.size());
    pdf.options.algorithm = a;
    for (size_t i = 0; i < logW.size(); i++)
    {
        pdf.m_particles[i].log_w = logW[i];
        pdf.m_particles[i].d.pose.x = static_cast<double>(i);
    }
    return pdf;
}
}  // namespace

TEST_CASE("residual resampling: floor(N w) copies of each, the rest in proportion", "[resampling]")
{
    mrpt::random::CRandomGenerator rng(5);
    // Weights 0.5, 0.3, 0.2 to 10: exactly 5, 3 and 2 copies, nothing left to draw.
    const std::vector<double> exact = {std::log(0.5), std::log(0.3), std::log(0.2)};
    const auto out = proportionalResampling(CParticleFilter::prResidual, exact, 10, rng);
    CHECK(out == std::vector<size_t>{0, 0, 0, 0, 0, 1, 1, 1, 2, 2});
    // Weights 0.45, 0.35, 0.2 to 10: at least 4, 3 and 2 copies; the last one drawn.
    const std::vector<double> rest = {std::log(0.45), std::log(0.35), std::log(0.2)};
    for (int trial = 0; trial < 50; trial++)
    {
        const auto r = proportionalResampling(CParticleFilter::prResidual, rest, 10, rng);
        REQUIRE(r.size() == 10);
        CHECK(std::is_sorted(r.begin(), r.end()));
        CHECK(std::count(r.begin(), r.end(), 0u) >= 4);
        CHECK(std::count(r.begin(), r.end(), 1u) >= 3);
        CHECK(std::count(r.begin(), r.end(), 2u) == 2);  // its remainder is 0
    }
}

TEST_CASE("KLD-sampling count: Fox's bound, clamped, growing with the occupied bins",
          "[resampling]")
{
    CHECK(particleCountFromKld(1, 0.05, 2.326, 7, 500) == 7);  // one bin: the minimum
    // k = 2: (1 / 0.1) (1 - 2/9 + sqrt(2/9) 2.326)^3 = 65.9 -> 66.
    const double a = 2.0 / 9.0;
    CHECK(particleCountFromKld(2, 0.05, 2.326, 1, 500) ==
          static_cast<size_t>(std::ceil(10 * std::pow(1 - a + std::sqrt(a) * 2.326, 3))));
    CHECK(particleCountFromKld(2, 0.05, 2.326, 1, 500) == 66);
    size_t last = 0;
    for (size_t k = 2; k < 60; k++)
    {
        const size_t n = particleCountFromKld(k, 0.05, 2.326, 1, 100000);
        CHECK(n > last);
        last = n;
    }
    CHECK(particleCountFromKld(1000, 0.05, 2.326, 1, 300) == 300);  // the maximum
    CHECK(particleCountFromKld(3, 0.5, 2.326, 12, 300) == 12);      // a loose bound
    CHECK(particleCountFromKld(40, 0.05, 2.326, 1, 300) <= 300);
}

TEST_CASE("count_rule Kld: a spread set grows to its bound, a collapsed one shrinks to the minimum",
          "[resampling]")
{
    CParticleFilter::TParticleFilterOptions pfOpts;
    pfOpts.adaptiveSampleSize = true;
    pfOpts.resamplingMethod = CParticleFilter::prSystematic;
    FastSlamPdf pdf(20);
    pdf.options.algorithm = Algorithm::FastSLAM2;
    pdf.options.count_rule = CountRule::Kld;
    pdf.options.min_particles = 5;
    pdf.options.max_particles = 80;
    pdf.options.resampling_schedule = ResamplingSchedule::EveryStep;
    // Twenty particles in twenty bins (1 m apart, bins of 0.1 m): Fox's bound for k = 20.
    for (size_t i = 0; i < 20; i++) pdf.m_particles[i].d.pose = {1.0 * i, 0, 0};
    const size_t spread =
        particleCountFromKld(20, pdf.options.kld_epsilon, pdf.options.kld_z,
                             pdf.options.min_particles, pdf.options.max_particles);
    CHECK(pdf.occupiedBins() == 20);
    CHECK(pdf.nextParticleCount() == spread);
    pdf.resample(pfOpts);
    CHECK(pdf.particlesCount() == spread);
    // All in one bin: the minimum.
    for (auto& p : pdf.m_particles) p.d.pose = {0.5, 0.5, 0};
    CHECK(pdf.occupiedBins() == 1);
    pdf.resample(pfOpts);
    CHECK(pdf.particlesCount() == 5);
}

TEST_CASE("presets Adaptive and Kld set their keys, which the INI's keys override", "[resampling]")
{
    FastSlamPdf::TOptions o;
    o.loadFromConfigFile(mrpt::config::CConfigFileMemory("[FastSLAM]\npreset = Kld\n"), "FastSLAM");
    CHECK(o.count_rule == CountRule::Kld);
    CHECK(o.min_particles == 5);
    CHECK(o.max_particles == 50);
    CHECK(o.kld_epsilon == Approx(0.2));
    o.loadFromConfigFile(
        mrpt::config::CConfigFileMemory("[FastSLAM]\npreset = Adaptive\nmax_particles = 30\n"),
        "FastSLAM");
    CHECK(o.count_rule == CountRule::Ess);
    CHECK(o.min_particles == 10);
    CHECK(o.max_particles == 30);
    CHECK(o.resampling_schedule == ResamplingSchedule::WhenEssLow);
}

TEST_CASE("ACSLAM resampling, Paper preset: every step to the ESS rule's count by tournament",
          "[resampling]")
{
    CParticleFilter::TParticleFilterOptions pf;
    pf.adaptiveSampleSize = true;
    SECTION("equal weights shrink to min_particles")
    {
        FastSlamPdf pdf = makePdf(Algorithm::ACSLAM, std::vector<double>(16, -4.0));
        pdf.options.applyPreset(Preset::Paper);
        pdf.resample(pf);
        CHECK(pdf.particlesCount() == pdf.options.min_particles);
        for (const auto& p : pdf.m_particles) CHECK(p.log_w == 0);
    }
    SECTION("one heavy particle grows to max_particles, all copies of it")
    {
        std::vector<double> logW(12, -1e6);
        logW[5] = 0;
        FastSlamPdf pdf = makePdf(Algorithm::ACSLAM, logW);
        pdf.options.applyPreset(Preset::Paper);
        pdf.options.tournament_size = 12;
        pdf.resample(pf);
        CHECK(pdf.particlesCount() == pdf.options.max_particles);
        for (const auto& p : pdf.m_particles)
        {
            CHECK(p.log_w == 0);
            CHECK(p.d.pose.x == 5);
        }
        CHECK(effectiveSampleSize(pdf.logWeights()) == Approx(pdf.options.max_particles));
    }
}

TEST_CASE(
    "ACSLAM resampling by default: when ESS < BETA M, to the ESS rule's count, in "
    "proportion to the weights",
    "[resampling]")
{
    CParticleFilter::TParticleFilterOptions pf;
    pf.adaptiveSampleSize = true;
    pf.BETA = 0.5;
    pf.resamplingMethod = CParticleFilter::prSystematic;
    // Equal weights: ESS = M, nothing to resample on, the count stays.
    FastSlamPdf keep = makePdf(Algorithm::ACSLAM, std::vector<double>(16, -4.0));
    keep.resample(pf);
    CHECK(keep.particlesCount() == 16);
    CHECK(keep.m_particles[3].log_w == -4.0);
    // Weights 3:1 over 12 particles: cv^2 = 0.25, ESS = 9.6 >= 0.5 * 12: kept.
    std::vector<double> logW(12, 0.0);
    for (size_t i = 0; i < 6; i++) logW[i] = std::log(3.0);
    FastSlamPdf mild = makePdf(Algorithm::ACSLAM, logW);
    mild.resample(pf);
    CHECK(mild.particlesCount() == 12);
    // One heavy particle (ESS = 1): max_particles copies of it, systematic, weights reset.
    std::vector<double> heavy(12, -1e6);
    heavy[5] = 0;
    FastSlamPdf grow = makePdf(Algorithm::ACSLAM, heavy);
    grow.resample(pf);
    REQUIRE(grow.particlesCount() == grow.options.max_particles);
    for (const auto& p : grow.m_particles)
    {
        CHECK(p.log_w == 0);
        CHECK(p.d.pose.x == 5);
    }
    // Two equal heavy particles of 16 (ESS = 2): the rule gives 20 - 10 * 1/15 -> 19, split
    // between the two as systematic resampling does (floor or ceil of 19/2 each).
    std::vector<double> two(16, -1e6);
    two[2] = two[9] = 0;
    FastSlamPdf split = makePdf(Algorithm::ACSLAM, two);
    split.resample(pf);
    REQUIRE(split.particlesCount() == 19);
    size_t copies2 = 0;
    for (const auto& p : split.m_particles) copies2 += p.d.pose.x == 2;
    CHECK((copies2 == 9 || copies2 == 10));
}

TEST_CASE("fixed-count resampling: only when ESS < BETA M, weights reset", "[resampling]")
{
    CParticleFilter::TParticleFilterOptions pf;
    pf.adaptiveSampleSize = true;
    pf.BETA = 0.5;
    pf.resamplingMethod = CParticleFilter::prSystematic;
    for (Algorithm a : {Algorithm::FastSLAM1, Algorithm::FastSLAM2, Algorithm::CESLAM})
    {
        // ESS = 2 of 4: not below 0.5 * 4, no resampling.
        FastSlamPdf keep = makePdf(a, {0.0, 0.0, -1e9, -1e9});
        keep.resample(pf);
        CHECK(keep.particlesCount() == 4);
        CHECK(keep.m_particles[2].log_w == -1e9);
        // ESS = 1 of 4: resampled, four copies of particle 1.
        FastSlamPdf degenerate = makePdf(a, {-1e9, 0.0, -1e9, -1e9});
        degenerate.resample(pf);
        REQUIRE(degenerate.particlesCount() == 4);
        for (const auto& p : degenerate.m_particles)
        {
            CHECK(p.log_w == 0);
            CHECK(p.d.pose.x == 1);
        }
    }
}
