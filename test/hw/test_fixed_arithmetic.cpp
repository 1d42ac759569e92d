// The integer primitives against values worked out by hand.
#include <gtest/gtest.h>

#include "neuroshard/hw/fixed_arithmetic.hpp"

namespace fx = neuroshard::hw::fixed;

TEST(FixedArithmetic, DecayTruncatesTowardZero) {
  // 6400 * 3072 / 4096 = 4800 exactly; 2025 * 3072 / 4096 = 1518.75 -> 1518.
  EXPECT_EQ(fx::decay(6400, 1024), 4800);
  EXPECT_EQ(fx::decay(2025, 1024), 1518);
  // Negative values decay toward zero too: -1518.75 -> -1518 (an arithmetic shift would give -1519).
  EXPECT_EQ(fx::decay(-2025, 1024), -1518);
  // -1 * 4095 / 4096 = -0.9998 -> 0; -4097 * 4095 / 4096 = -4095.9998 -> -4095.
  EXPECT_EQ(fx::decay(-1, 1), 0);
  EXPECT_EQ(fx::decay(-4097, 1), -4095);
  EXPECT_EQ(fx::decay(4097, 1), 4095);
  // du = 0 keeps the value, du = 4095 keeps 1/4096 of it.
  EXPECT_EQ(fx::decay(-8388607, 0), -8388607);
  EXPECT_EQ(fx::decay(8388607, 4095), 2047);   // 8388607 / 4096 = 2047.9998
  EXPECT_EQ(fx::decay(-8388607, 4095), -2047);
}

TEST(FixedArithmetic, WrapsAt24Bits) {
  EXPECT_EQ(fx::wrap((1 << 23) - 1, 24), 8388607);
  EXPECT_EQ(fx::wrap(1 << 23, 24), -8388608);
  EXPECT_EQ(fx::wrap((1 << 23) + 6300, 24), -8388608 + 6300);
  EXPECT_EQ(fx::wrap(-(1 << 23) - 1, 24), 8388607);
  EXPECT_EQ(fx::wrap(1 << 24, 24), 0);
  EXPECT_EQ(fx::wrap(200, 8), -56);
  EXPECT_EQ(fx::wrap(-129, 8), 127);
  EXPECT_EQ(fx::wrap(std::int64_t{1} << 40, 32), 0);
}

TEST(FixedArithmetic, SaturatesSymmetrically) {
  EXPECT_EQ(fx::saturate(10'000'000, 24), 8388607);
  EXPECT_EQ(fx::saturate(-10'000'000, 24), -8388607);
  EXPECT_EQ(fx::saturate(-8388608, 24), -8388607);
  EXPECT_EQ(fx::saturate(8388607, 24), 8388607);
  EXPECT_EQ(fx::saturate(-5, 24), -5);
}

TEST(FixedArithmetic, WeightExponentShifts) {
  // mantissa * 2^(6 + exponent)
  EXPECT_EQ(fx::scaled_weight(100, 0), 6400);
  EXPECT_EQ(fx::scaled_weight(100, 3), 51200);
  EXPECT_EQ(fx::scaled_weight(255, 7), 2088960);
  EXPECT_EQ(fx::scaled_weight(-256, 7), -2097152);
  EXPECT_EQ(fx::scaled_weight(100, -6), 100);
  EXPECT_EQ(fx::scaled_weight(-3, -5), -6);
  // -7: one bit to the right per weight, toward zero.
  EXPECT_EQ(fx::scaled_weight(100, -7), 50);
  EXPECT_EQ(fx::scaled_weight(101, -7), 50);
  EXPECT_EQ(fx::scaled_weight(-101, -7), -50);
  EXPECT_EQ(fx::scaled_weight(1, -7), 0);
}

TEST(FixedArithmetic, BiasAndThresholdFields) {
  EXPECT_EQ(fx::bias_value(3, 4), 48);
  EXPECT_EQ(fx::bias_value(-4096, 7), -524288);
  EXPECT_EQ(fx::threshold_value(3), 192);
  EXPECT_EQ(fx::threshold_value(fx::kThresholdMantissaMax), 8388544);
  // The largest threshold stays below the saturated voltage, so a saturated neuron still fires.
  EXPECT_LT(fx::threshold_value(fx::kThresholdMantissaMax), fx::kStateMax);
}
