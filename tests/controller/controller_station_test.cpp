// ControllerStation: the smart receiver in front of a controller. What the
// controller is handed at each slot: the freshest reading if it is new, and
// every other valid reading of the slot's delivery that the receiver passed
// over (stale on arrival, or superseded within the delivery), oldest first.
#include "controller/controller_station.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

namespace ugv {
namespace {

struct Seen {
  std::vector<Slot> older;
  std::optional<Slot> fresh;
  bool deadline_set = false;  ///< the step's deadline, handed before it
};

/// Records what it is handed; decides nothing.
class RecordingController final : public Controller {
 public:
  explicit RecordingController(std::vector<Seen>* log) : log_(log) {}
  void observeOlder(Slot, const std::vector<SensorReading>& older) override {
    log_->emplace_back();
    for (const SensorReading& r : older) log_->back().older.push_back(r.generation_slot);
  }
  void setSlotDeadline(const Deadline& deadline) override { log_->back().deadline_set = deadline.isSet(); }
  ControlDecision step(Slot k, const SensorReading* fresh) override {
    if (fresh) log_->back().fresh = fresh->generation_slot;
    ControlDecision d;
    d.sequence = ControlSequence{k, {Input{}}};
    return d;
  }

 private:
  std::vector<Seen>* log_;
};

SensorReading reading(Slot j) { return SensorReading{j, RangeBearing{1.0 + 0.01 * static_cast<double>(j), 0.2}, {}}; }

TEST(ControllerStation, HandsTheControllerThePassedOverReadingsOldestFirst) {
  std::vector<Seen> log;
  ControllerStation station(std::make_unique<RecordingController>(&log));
  station.onSlot(10, {reading(4)});
  // 3 and 5 are older than the freshest (4, then 7): passed over; the second
  // 7 is a duplicate, and the non-finite reading is invalid: neither reaches
  // the controller.
  SensorReading broken = reading(6);
  broken.measurement.range = std::numeric_limits<double>::quiet_NaN();
  station.onSlot(11, {reading(3), reading(7), reading(5), reading(7), broken});
  // 9 supersedes 8 within the delivery: 8 is passed over too.
  station.onSlot(12, {reading(8), reading(9), reading(6)});
  station.onSlot(13, {});

  ASSERT_EQ(log.size(), 4u);
  EXPECT_TRUE(log[0].older.empty());
  EXPECT_EQ(log[0].fresh, 4);
  EXPECT_EQ(log[1].older, (std::vector<Slot>{3, 5}));
  EXPECT_EQ(log[1].fresh, 7);
  EXPECT_EQ(log[2].older, (std::vector<Slot>{6, 8}));
  EXPECT_EQ(log[2].fresh, 9);
  EXPECT_TRUE(log[3].older.empty());
  EXPECT_FALSE(log[3].fresh.has_value());
  EXPECT_EQ(station.invalidReadings(), 1);
  EXPECT_EQ(station.receiver().duplicates(), 1);
}

TEST(ControllerStation, HandsEachStepItsOwnDeadline) {
  // Real time hands every slot its deadline; a slot without one (lock-step)
  // must not inherit the last one's, which has passed.
  std::vector<Seen> log;
  ControllerStation station(std::make_unique<RecordingController>(&log));
  station.onSlot(0, {}, Deadline::within(5.0));
  station.onSlot(1, {});
  ASSERT_EQ(log.size(), 2u);
  EXPECT_TRUE(log[0].deadline_set);
  EXPECT_FALSE(log[1].deadline_set);
}

}  // namespace
}  // namespace ugv
