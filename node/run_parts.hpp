// The per-slot parts of a distributed run (see csv_part.hpp): one file per
// process duty, each row one role's record of a slot (common/slot_record.hpp),
// the same structs ugv_sim puts side by side in a TrajectoryRow:
//
//   sensor.csv        SensorRecord: truth and reference at the start of slot k
//   controller.csv    ControllerRecord: estimate, accepted measurement, S->C
//                     age, solver facts, compute time (timing.csv)
//   channel_s2c.csv   LinkRecord: fate of the sensor packet sent at k
//   channel_c2a.csv   LinkRecord: fate of the control packet sent at k
//   actuator.csv      ActuatorRecord: applied input, C->A age, buffer exhausted
//
// Every value is written exactly (common/csv_value.hpp), so ugv_merge
// rebuilds rows identical to ugv_sim's.
#pragma once

#include "common/slot_record.hpp"

namespace ugv {

/// A record as the part file `File`: the record's fields are its columns.
template <typename Record, const char* File>
struct Part : Record {
  static constexpr const char* kFile = File;
};

inline constexpr char kSensorPartFile[] = "sensor.csv";
inline constexpr char kControllerPartFile[] = "controller.csv";
inline constexpr char kS2cPartFile[] = "channel_s2c.csv";
inline constexpr char kC2aPartFile[] = "channel_c2a.csv";
inline constexpr char kActuatorPartFile[] = "actuator.csv";
using SensorPart = Part<SensorRecord, kSensorPartFile>;
using ControllerPart = Part<ControllerRecord, kControllerPartFile>;
using S2cPart = Part<LinkRecord, kS2cPartFile>;
using C2aPart = Part<LinkRecord, kC2aPartFile>;
using ActuatorPart = Part<ActuatorRecord, kActuatorPartFile>;

}  // namespace ugv
