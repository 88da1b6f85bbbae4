/* The foreign-vendor attacker's shared state: one reader and one writer per
 * topic of a run (node/peers.hpp, common/dds/topics.hpp), all in one Eclipse
 * Cyclone DDS participant, and what it counted. attacker.c is the main loop
 * and the report; hostile.c makes the bad samples. */
#ifndef UGV_FOREIGN_ATTACKER_H
#define UGV_FOREIGN_ATTACKER_H

#include <stdbool.h>
#include <stdint.h>

#include <dds/dds.h>

#include "ugv_packets.h"

/* The run's topics, in the order of kTopics (attacker.c). */
enum {
  kSensorPackets, kSensorFrames, kControlPackets, kControlFrames, kAppliedInputs,
  kStatusSensor, kStatusChannel, kStatusController, kStatusActuator,
  kTopicCount,
  kDataTopicCount = kStatusSensor /* the data topics come first */
};

struct topic_entry {
  const char *name;
  const dds_topic_descriptor_t *type;
  dds_entity_t reader;
  dds_entity_t writer;
  long samples; /* received from others (own writes are ignored) */
};

struct attacker {
  uint64_t run_id;
  dds_entity_t participant;
  struct topic_entry topics[kTopicCount];
  int64_t slot;     /* highest generation slot seen in the run's packets */
  bool running;     /* a status of the run in state RUNNING was seen */
  uint32_t sequence;
  long written;
  long write_failures;
};

/* Writes `sample` on topic `topic`, counting the outcome. */
void attacker_write(struct attacker *a, int topic, const void *sample);

/* One round of hostile samples on every data topic, and claims to be the
 * controller on the sensor's status topic (refused as not_permitted). */
void hostile_round(struct attacker *a);

/* Up to `count` small control packets as fast as the writer takes them, for
 * at most `seconds`. */
void hostile_flood(struct attacker *a, long count, double seconds);

/* A RUNNING status claiming `role`, with the attacker's next sequence number. */
void claim_of(struct attacker *a, const char *role, ugv_msgs_PeerStatus *status);

double now_seconds(void);

#endif
