#include "actuator/actuator_logic.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace ugv {
namespace {

// Element i of the sequence generated at slot j is (j + i/10, -i): every
// element tells where it came from.
ControlSequence sequence(Slot j, int length) {
  ControlSequence s;
  s.generation_slot = j;
  for (int i = 0; i < length; ++i) s.inputs.push_back(Input{j + 0.1 * i, -1.0 * i});
  return s;
}

// Bounds far beyond those encoded elements, so that only the logic under
// test decides; the robot's own bounds are tested on their own below.
ActuatorOptions roomy(BufferExhaustedPolicy policy = BufferExhaustedPolicy::kSafeStop) {
  return ActuatorOptions{policy, InputLimits{100.0, 100.0}};
}

void expectInput(const Input& u, double v, double omega) {
  EXPECT_DOUBLE_EQ(u.v, v);
  EXPECT_DOUBLE_EQ(u.omega, omega);
}

TEST(ActuatorLogic, SafeStopBeforeAnySequence) {
  ActuatorLogic actuator(roomy());
  const ActuationResult r = actuator.actuate(0);
  expectInput(r.input, 0.0, 0.0);
  EXPECT_TRUE(r.buffer_exhausted);
  EXPECT_FALSE(r.sequence_age.has_value());
  EXPECT_EQ(actuator.safeStopSlots(), 1);
}

TEST(ActuatorLogic, AppliesElementKMinusJOfFreshest) {
  ActuatorLogic actuator(roomy());
  EXPECT_EQ(actuator.offer(sequence(10, 5), 10), ReceiveStatus::kAccepted);
  ActuationResult r = actuator.actuate(10);
  expectInput(r.input, 10.0, 0.0);
  EXPECT_EQ(r.sequence_age, 0);
  EXPECT_FALSE(r.buffer_exhausted);

  r = actuator.actuate(12);  // two slots later, no new packet: U*_10[2]
  expectInput(r.input, 10.2, -2.0);
  EXPECT_EQ(r.sequence_age, 2);
  EXPECT_EQ(actuator.safeStopSlots(), 0);
}

TEST(ActuatorLogic, OutOfOrderAndDuplicateSequencesIgnored) {
  ActuatorLogic actuator(roomy());
  EXPECT_EQ(actuator.offer(sequence(10, 5), 12), ReceiveStatus::kAccepted);
  EXPECT_EQ(actuator.offer(sequence(8, 5), 12), ReceiveStatus::kStale);  // overtaken
  EXPECT_EQ(actuator.offer(sequence(10, 5), 12), ReceiveStatus::kDuplicate);
  expectInput(actuator.actuate(12).input, 10.2, -2.0);

  EXPECT_EQ(actuator.offer(sequence(13, 5), 14), ReceiveStatus::kAccepted);
  const ActuationResult r = actuator.actuate(14);
  expectInput(r.input, 13.1, -1.0);
  EXPECT_EQ(r.sequence_age, 1);
  EXPECT_EQ(actuator.receiver().stale(), 1);
  EXPECT_EQ(actuator.receiver().duplicates(), 1);
}

TEST(ActuatorLogic, RejectsSequenceFromFuture) {
  ActuatorLogic actuator(roomy());
  EXPECT_EQ(actuator.offer(sequence(5, 3), 4), ReceiveStatus::kFromFuture);
  EXPECT_EQ(actuator.receiver().freshest(), nullptr);
  EXPECT_TRUE(actuator.actuate(4).buffer_exhausted);
}

TEST(ActuatorLogic, SafeStopWhenSequenceRunsOutAndCounts) {
  ActuatorLogic actuator(roomy());
  actuator.offer(sequence(0, 3), 0);
  expectInput(actuator.actuate(2).input, 0.2, -2.0);  // last element, k - j = 2 < 3
  EXPECT_EQ(actuator.safeStopSlots(), 0);

  ActuationResult r = actuator.actuate(3);  // k - j = length
  expectInput(r.input, 0.0, 0.0);
  EXPECT_TRUE(r.buffer_exhausted);
  EXPECT_EQ(r.sequence_age, 3);
  actuator.actuate(4);
  EXPECT_EQ(actuator.safeStopSlots(), 2);

  actuator.offer(sequence(5, 3), 5);  // a fresh sequence ends the stop
  r = actuator.actuate(5);
  expectInput(r.input, 5.0, 0.0);
  EXPECT_FALSE(r.buffer_exhausted);
  EXPECT_EQ(actuator.safeStopSlots(), 2);
}

TEST(ActuatorLogic, HoldLastRepeatsFinalElementAndCounts) {
  ActuatorLogic actuator(roomy(BufferExhaustedPolicy::kHoldLast));
  expectInput(actuator.actuate(0).input, 0.0, 0.0);  // nothing to hold yet
  actuator.offer(sequence(1, 3), 1);
  for (Slot k = 4; k < 7; ++k) {
    const ActuationResult r = actuator.actuate(k);
    expectInput(r.input, 1.2, -2.0);
    EXPECT_TRUE(r.buffer_exhausted);
  }
  EXPECT_EQ(actuator.safeStopSlots(), 4);
}

TEST(ActuatorLogic, InvalidSequencesRejectedCountedNeverApplied) {
  ActuatorLogic actuator(roomy());
  actuator.offer(sequence(0, 5), 0);

  EXPECT_EQ(actuator.offer(sequence(1, 0), 1), ReceiveStatus::kInvalid);  // empty
  ControlSequence nan_seq = sequence(2, 5);
  nan_seq.inputs[3].omega = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(actuator.offer(nan_seq, 2), ReceiveStatus::kInvalid);
  ControlSequence inf_seq = sequence(2, 5);
  inf_seq.inputs[0].v = std::numeric_limits<double>::infinity();
  EXPECT_EQ(actuator.offer(inf_seq, 2), ReceiveStatus::kInvalid);

  EXPECT_EQ(actuator.invalidSequences(), 3);
  EXPECT_EQ(actuator.receiver().accepted(), 1);
  EXPECT_EQ(actuator.receiver().freshest()->generation_slot, 0);
  expectInput(actuator.actuate(3).input, 0.3, -3.0);  // still the valid U*_0
}

TEST(ActuatorLogic, SequencesBeyondTheRobotsLimitsRejectedCountedNeverApplied) {
  ActuatorLogic actuator;  // the paper's robot: 1 m/s, 140 deg/s
  const InputLimits paper;
  EXPECT_EQ(actuator.offer(ControlSequence{0, {{1.0, -paper.max_yaw_rate}, {-1.0, paper.max_yaw_rate}}}, 0),
            ReceiveStatus::kAccepted);  // on the bounds is within them
  EXPECT_EQ(actuator.offer(ControlSequence{1, {{0.5, 0.0}, {1.0 + 1e-9, 0.0}}}, 1), ReceiveStatus::kInvalid);
  EXPECT_EQ(actuator.offer(ControlSequence{1, {{0.5, 0.0}, {0.5, -2.45}}}, 1), ReceiveStatus::kInvalid);
  EXPECT_EQ(actuator.invalidSequences(), 2);
  expectInput(actuator.actuate(1).input, -1.0, paper.max_yaw_rate);  // still U*_0
}

}  // namespace
}  // namespace ugv
