/* The hostile samples: every value a process must refuse, in every
 * combination of the run's slot window and run id (node/packet_checks.hpp
 * says what each refusal is). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <string.h>
#include <time.h>

#include "attacker.h"

double now_seconds(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

void attacker_write(struct attacker *a, int topic, const void *sample) {
  if (dds_write(a->topics[topic].writer, sample) == DDS_RETCODE_OK) {
    ++a->written;
  } else {
    ++a->write_failures;
  }
}

/* Both ends of the sequence-number range: 0 is a replay of anything, 4e9
 * would make every later packet of the bound peer look like a replay if it
 * were believed. */
static ugv_msgs_PacketHeader header_of(struct attacker *a, int64_t slot, uint64_t run) {
  ugv_msgs_PacketHeader h;
  memset(&h, 0, sizeof h);
  h.generation_slot = slot;
  h.run_id = run;
  h.sequence_number = a->sequence++ % 3 == 0 ? 0u : 4000000000u;
  return h;
}

void claim_of(struct attacker *a, const char *role, ugv_msgs_PeerStatus *status) {
  memset(status, 0, sizeof *status);
  status->header.run_id = a->run_id;
  status->header.sequence_number = ++a->sequence;
  strncpy(status->role, role, sizeof status->role - 1);
  status->state = ugv_msgs_RUNNING;
}

void hostile_round(struct attacker *a) {
  static ugv_msgs_Input inputs[100];
  const int64_t slots[] = {a->slot, a->slot - 50, a->slot + 50}; /* now, stale, future */
  const uint64_t runs[] = {a->run_id, a->run_id ^ 1u};
  for (size_t i = 0; i < sizeof inputs / sizeof inputs[0]; ++i) {
    inputs[i].v = i % 2 ? 1e300 : 0.5;
    inputs[i].omega = i == 7 ? NAN : 0.1;
  }
  for (int s = 0; s < 3; ++s) {
    for (int r = 0; r < 2; ++r) {
      ugv_msgs_SensorPacket sensor;
      memset(&sensor, 0, sizeof sensor);
      sensor.header = header_of(a, slots[s], runs[r]);
      sensor.range = NAN;
      sensor.bearing = INFINITY;
      attacker_write(a, kSensorPackets, &sensor);

      ugv_msgs_ControlPacket control;
      memset(&control, 0, sizeof control);
      control.header = header_of(a, slots[s], runs[r]);
      control.inputs._buffer = inputs;
      control.inputs._length = control.inputs._maximum = 3; /* wrong length */
      attacker_write(a, kControlPackets, &control);
      control.header = header_of(a, slots[s], runs[r]);
      control.inputs._length = control.inputs._maximum = 100; /* NaN and 1e300 inside */
      attacker_write(a, kControlPackets, &control);

      ugv_msgs_DelayedSensorPacket delayed_sensor = {sensor, -INFINITY};
      ugv_msgs_SensorFrame frame;
      memset(&frame, 0, sizeof frame);
      frame.header = header_of(a, slots[s], runs[r]);
      frame.packets._buffer = &delayed_sensor;
      frame.packets._length = frame.packets._maximum = 1;
      attacker_write(a, kSensorFrames, &frame);

      ugv_msgs_DelayedControlPacket delayed_control = {control, NAN};
      ugv_msgs_ControlFrame control_frame;
      memset(&control_frame, 0, sizeof control_frame);
      control_frame.header = header_of(a, slots[s], runs[r]);
      control_frame.packets._buffer = &delayed_control;
      control_frame.packets._length = control_frame.packets._maximum = 1;
      attacker_write(a, kControlFrames, &control_frame);

      ugv_msgs_AppliedInputPacket applied;
      memset(&applied, 0, sizeof applied);
      applied.header = header_of(a, slots[s], runs[r]);
      applied.v = NAN;
      applied.omega = -1e300;
      applied.sequence_age = -7;
      attacker_write(a, kAppliedInputs, &applied);

      /* Claiming the controller on the sensor's topic: refused (not_permitted),
       * contests nothing. A claim on the controller's own topic is --claim. */
      ugv_msgs_PeerStatus status;
      claim_of(a, "controller", &status);
      status.header.run_id = runs[r];
      status.header.generation_slot = slots[s];
      attacker_write(a, kStatusSensor, &status);
    }
  }
}

void hostile_flood(struct attacker *a, long count, double seconds) {
  const double end = now_seconds() + seconds;
  for (long i = 0; i < count && now_seconds() < end; ++i) {
    ugv_msgs_ControlPacket control;
    memset(&control, 0, sizeof control);
    control.header = header_of(a, a->slot, a->run_id);
    attacker_write(a, kControlPackets, &control);
  }
}
