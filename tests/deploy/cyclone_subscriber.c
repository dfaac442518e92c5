/* gaitcast-cyclone-sub: subscribes to gaitcast's gait state and gait events with Eclipse
 * Cyclone DDS (C API), using the C types that Cyclone's idlc generates from the project's own
 * idl/gaitcast.idl. It is both the interop test's receiver and the example for users of other
 * DDS implementations (docs/deployment.md, "Subscribing from your own DDS application").
 *
 *   CYCLONEDDS_URI='<CycloneDDS><Domain id="any"><General><Interfaces>
 *       <NetworkInterface name="lo" multicast="true"/></Interfaces></General></Domain></CycloneDDS>' \
 *   gaitcast-cyclone-sub --domain 0 --state 20 --events 20 --timeout 30 [--print]
 *
 * What has to agree with the Fast DDS side (docs/topics.md): the topic names
 * (common/dds/topic_names.hpp), the type names "gaitcast::msg::GaitState" / "...GaitEvents"
 * (idlc derives them from the IDL modules, as fastddsgen does), every struct @final (plain
 * XCDR1), and the QoS: both topics are written reliable, volatile, keep last 8, so a reliable
 * or best-effort reader matches. The Fast DDS writers must not announce type information
 * (the project's participants never do): Cyclone 0.10 drops such endpoints.
 *
 * Exit: 0 when at least --state gait states and --events gait events arrived within
 * --timeout seconds; 1 otherwise; 2 on usage or DDS errors. Last line: "cyclone: ...". */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dds/dds.h"
#include "gaitcast.h"

#define MAX_SAMPLES 16

typedef struct {
  int domain;
  long want_state;
  long want_events;
  double timeout_s;
  int print;
} options_t;

static int parse(int argc, char** argv, options_t* o) {
  o->domain = 0;
  o->want_state = 1;
  o->want_events = 1;
  o->timeout_s = 30.0;
  o->print = 0;
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : NULL;
    if (strcmp(a, "--print") == 0) {
      o->print = 1;
    } else if (v != NULL && strcmp(a, "--domain") == 0) {
      o->domain = atoi(v), ++i;
    } else if (v != NULL && strcmp(a, "--state") == 0) {
      o->want_state = atol(v), ++i;
    } else if (v != NULL && strcmp(a, "--events") == 0) {
      o->want_events = atol(v), ++i;
    } else if (v != NULL && strcmp(a, "--timeout") == 0) {
      o->timeout_s = atof(v), ++i;
    } else {
      fprintf(stderr,
              "usage: %s [--domain D] [--state N] [--events N] [--timeout S] [--print]\n",
              argv[0]);
      return -1;
    }
  }
  return (o->domain < 0 || o->domain > 232 || o->timeout_s <= 0.0) ? -1 : 0;
}

/* Takes what is available from one reader; returns the number of valid samples. */
static long take_state(dds_entity_t reader, int print) {
  void* samples[MAX_SAMPLES] = {NULL};
  dds_sample_info_t infos[MAX_SAMPLES];
  long valid = 0;
  const dds_return_t n = dds_take(reader, samples, infos, MAX_SAMPLES, MAX_SAMPLES);
  for (dds_return_t i = 0; i < n; ++i) {
    if (!infos[i].valid_data) continue;
    const gaitcast_msg_GaitState* s = samples[i];
    ++valid;
    if (print) {
      printf("gait_state  subject=%s seq=%llu stamp_ns=%lld v=%.3f Hz s_l=%.3f locked=%d\n",
             s->subject_id, (unsigned long long)s->seq, (long long)s->stamp_ns, s->v_hz, s->s_l,
             (int)s->locked);
    }
  }
  if (n > 0) dds_return_loan(reader, samples, n);
  return valid;
}

static long take_events(dds_entity_t reader, int print) {
  static const char* names[4] = {"IC", "FF", "HO", "TO"};
  void* samples[MAX_SAMPLES] = {NULL};
  dds_sample_info_t infos[MAX_SAMPLES];
  long valid = 0;
  const dds_return_t n = dds_take(reader, samples, infos, MAX_SAMPLES, MAX_SAMPLES);
  for (dds_return_t i = 0; i < n; ++i) {
    if (!infos[i].valid_data) continue;
    const gaitcast_msg_GaitEvents* e = samples[i];
    ++valid;
    if (print) {
      printf("gait_events subject=%s seq=%llu locked=%d", e->subject_id,
             (unsigned long long)e->seq, (int)e->locked);
      for (int leg = 0; leg < 2; ++leg) {
        printf(" %s: phase %.2f", leg == 0 ? "L" : "R", e->legs[leg].phase);
        for (int k = 0; k < 4; ++k) {
          printf(" %s in %.3f s", names[k], e->legs[leg].events[k].time_to_next_s);
        }
      }
      printf("\n");
    }
  }
  if (n > 0) dds_return_loan(reader, samples, n);
  return valid;
}

int main(int argc, char** argv) {
  options_t o;
  if (parse(argc, argv, &o) != 0) return 2;

  const dds_entity_t participant = dds_create_participant((dds_domainid_t)o.domain, NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "cyclone: dds_create_participant: %s\n", dds_strretcode(-participant));
    return 2;
  }
  const dds_entity_t state_topic = dds_create_topic(participant, &gaitcast_msg_GaitState_desc,
                                                    "gaitcast/gait_state", NULL, NULL);
  const dds_entity_t events_topic = dds_create_topic(participant, &gaitcast_msg_GaitEvents_desc,
                                                     "gaitcast/gait_events", NULL, NULL);
  /* The project's "estimate" reader QoS (deploy/profiles/local.xml): reliable, volatile,
   * keep last 8 per subject. */
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 8);
  const dds_entity_t state_reader = dds_create_reader(participant, state_topic, qos, NULL);
  const dds_entity_t events_reader = dds_create_reader(participant, events_topic, qos, NULL);
  dds_delete_qos(qos);
  if (state_topic < 0 || events_topic < 0 || state_reader < 0 || events_reader < 0) {
    fprintf(stderr, "cyclone: cannot create topics/readers\n");
    dds_delete(participant);
    return 2;
  }

  /* Wake up when either reader has data. */
  const dds_entity_t waitset = dds_create_waitset(participant);
  dds_waitset_attach(waitset, dds_create_readcondition(state_reader, DDS_ANY_STATE), 1);
  dds_waitset_attach(waitset, dds_create_readcondition(events_reader, DDS_ANY_STATE), 2);

  long got_state = 0;
  long got_events = 0;
  const dds_time_t deadline = dds_time() + (dds_duration_t)(o.timeout_s * 1e9);
  while ((got_state < o.want_state || got_events < o.want_events) && dds_time() < deadline) {
    dds_attach_t triggered[2];
    dds_waitset_wait_until(waitset, triggered, 2, deadline);
    got_state += take_state(state_reader, o.print);
    got_events += take_events(events_reader, o.print);
  }
  dds_subscription_matched_status_t ms, me;
  dds_get_subscription_matched_status(state_reader, &ms);
  dds_get_subscription_matched_status(events_reader, &me);
  printf("cyclone: gait_state=%ld gait_events=%ld matched_writers=%u/%u\n", got_state, got_events,
         ms.current_count, me.current_count);
  fflush(stdout);
  dds_delete(participant); /* deletes every contained entity */
  return (got_state >= o.want_state && got_events >= o.want_events) ? 0 : 1;
}
