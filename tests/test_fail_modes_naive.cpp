// Where methods fail, many modes: the first N modes' mass-orthonormality for N up to 60 with the beam shapes
// rebuilt in the textbook cosh/sinh form (tests/support/naive_shapes) against the project's exponentially stable
// form. The naive form cancels ~ exp(beta L1) eps and breaks down entirely; the stable form stays at rounding.
#include "model/modes.hpp"
#include "model/params.hpp"
#include "support/naive_shapes.hpp"

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <limits>

namespace vs::test {
namespace {

constexpr int kModes = 60;

// The paper set solved for 60 modes per state, once.
const ModeSet& modes60() {
  static const ModeSet ms = [] {
    Params p = paper2007();
    p.modes = kModes;
    return solve_modes(p);
  }();
  return ms;
}

TEST(FailManyModes, NaiveShapesMatchStableOnesAtLowModes) {
  // Independent check of the naive implementation: where beta L1 is small its shapes equal the stable ones.
  const ModeSet& ms = modes60();
  for (int s = 0; s < 2; ++s)
    for (int m = 0; m < 4; ++m) {
      const ModeShape& sh = ms.state[s].shape[m];
      const double half = ms.params.body.Lm / 2;
      const NaiveBeamShape w1(ms.params.beam1, ms.state[s].omega[m], sh.Y - half * sh.Theta, sh.Theta);
      double peak = 0, diff = 0;
      for (int k = 0; k <= 50; ++k) {
        const double x = ms.params.beam1.L * k / 50;
        peak = std::max(peak, std::abs(sh.w1.value(x)));
        diff = std::max(diff, std::abs(w1.value(x) - sh.w1.value(x)));
      }
      EXPECT_LT(diff, 1e-12 * peak) << "state " << s << ", mode " << m + 1;
    }
}

TEST(FailManyModes, NaiveOrthonormalityDegradesLikeExpBetaLStableStaysAtRounding) {
  const ModeSet& ms = modes60();
  for (int s = 0; s < 2; ++s) {
    const Eigen::MatrixXd naive = naive_gram(ms, s, kModes), stable = stable_gram(ms, s, kModes);
    int broken = 0;
    for (int n = 1; n <= kModes; ++n) {
      SCOPED_TRACE(testing::Message() << "state " << s << ", N = " << n);
      const double bl = ms.state[s].shape[n - 1].w1.beta * ms.params.beam1.L;
      const double en = orthonormality_error(naive, n), es = orthonormality_error(stable, n);
      EXPECT_LT(es, 1e-13);
      const double predicted = std::exp(bl) * DBL_EPSILON;
      if (std::isinf(en)) { // the determinant cosh^2 - sinh^2 - ... has cancelled to zero
        ++broken;
        EXPECT_GT(predicted, 1) << "broke down before exp(beta L) eps reached 1";
      } else if (en > 1e-12) { // above rounding: the cancellation law
        EXPECT_GT(en, 0.3 * predicted);
        EXPECT_LT(en, 300 * predicted);
      }
      if (n % 10 == 0)
        std::printf("[modes] S%d N = %d, beta L1 = %.1f: naive %.2e (exp(beta L) eps %.1e), stable %.2e\n", s, n, bl,
                    en, predicted, es);
    }
    EXPECT_LT(orthonormality_error(naive, 6), 1e-10);
    EXPECT_GT(orthonormality_error(naive, 20), 1e-3);
    EXPECT_GT(broken, 30) << "state " << s;
  }
}

} // namespace
} // namespace vs::test
