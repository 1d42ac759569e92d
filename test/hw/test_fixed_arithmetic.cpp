// The integer primitives against values worked out by hand.
#include <gtest/gtest.h>

#include <limits>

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
  // dv = 0 keeps the value, dv = 4095 keeps 1/4096 of it.
  EXPECT_EQ(fx::decay(-8388607, 0), -8388607);
  EXPECT_EQ(fx::decay(8388607, 4095), 2047);   // 8388607 / 4096 = 2047.9998
  EXPECT_EQ(fx::decay(-8388607, 4095), -2047);
}

TEST(FixedArithmetic, CurrentDecayFieldIsOffsetByOne) {
  // u keeps u (4096 - (du + 1)) / 4096: du = 1023 keeps 3/4, du = 0 still loses 1/4096, du = 4095 clears.
  EXPECT_EQ(fx::decay_current(6400, 1023), 4800);
  EXPECT_EQ(fx::decay_current(-2025, 1023), -1518);
  EXPECT_EQ(fx::decay_current(8388607, 0), 8386559);   // 8388607 * 4095 / 4096 = 8386559.02
  EXPECT_EQ(fx::decay_current(-8388607, 0), -8386559);
  EXPECT_EQ(fx::decay_current(4096, 0), 4095);
  EXPECT_EQ(fx::decay_current(4095, 0), 4094);          // 4094.0002
  EXPECT_EQ(fx::decay_current(8388607, 4095), 0);
  EXPECT_EQ(fx::decay_current(8388607, 4094), 2047);   // keeps 1/4096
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

TEST(FixedArithmetic, ExponentShiftsTheSumThenSix) {
  // (sum << e) << 6 for e >= 0.
  EXPECT_EQ(fx::synaptic_input(100, 0), 6400);
  EXPECT_EQ(fx::synaptic_input(100, 3), 51200);
  EXPECT_EQ(fx::synaptic_input(255, 7), 2088960);
  EXPECT_EQ(fx::synaptic_input(-256, 7), -2097152);
  // (sum >> -e) << 6 for e < 0: the sum is floored to whole activation units.
  EXPECT_EQ(fx::synaptic_input(100, -6), 64);     // 100 / 64 = 1.56 -> 1
  EXPECT_EQ(fx::synaptic_input(128, -6), 128);
  EXPECT_EQ(fx::synaptic_input(-3, -5), -64);     // -0.09 -> -1 (floor, not toward zero)
  EXPECT_EQ(fx::synaptic_input(1, -1), 0);
  EXPECT_EQ(fx::synaptic_input(-1, -1), -64);
  EXPECT_EQ(fx::synaptic_input(101, -7), 0);
  EXPECT_EQ(fx::synaptic_input(-101, -7), -64);
  // Beyond 32 bits it wraps like the register: 2^25 activation units << 6 = 2^31.
  EXPECT_EQ(fx::synaptic_input(1 << 18, 7), std::numeric_limits<std::int32_t>::min());
}

TEST(FixedArithmetic, WeightValueIsExactInsideASum) {
  EXPECT_EQ(fx::weight_value(100, 0), 6400.0);
  EXPECT_EQ(fx::weight_value(100, -6), 100.0);
  EXPECT_EQ(fx::weight_value(-3, -7), -1.5);
}

TEST(FixedArithmetic, BiasAndThresholdFields) {
  EXPECT_EQ(fx::bias_value(3, 4), 48);
  EXPECT_EQ(fx::bias_value(-4096, 7), -524288);
  EXPECT_EQ(fx::threshold_value(3), 192);
  EXPECT_EQ(fx::threshold_value(fx::kThresholdMantissaMax), 8388544);
  // The largest threshold stays below the saturated voltage, so a saturated neuron still fires.
  EXPECT_LT(fx::threshold_value(fx::kThresholdMantissaMax), fx::kStateMax);
}
