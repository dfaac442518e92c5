/* Compiled from the C that Cyclone DDS's idlc generates for idl/gaitcast.idl: proves the
 * same IDL serves Cyclone DDS applications, with the type names and keys Fast DDS uses
 * (Fast DDS registers "gaitcast::msg::<Type>"; type names must match for the two to talk). */
#include <stdio.h>
#include <string.h>

#include "gaitcast.h"

static int check(const dds_topic_descriptor_t* d, const char* name, unsigned keys) {
  if (strcmp(d->m_typename, name) != 0 || d->m_nkeys != keys) {
    fprintf(stderr, "%s: got type name %s with %u keys, expected %u\n", name, d->m_typename,
            d->m_nkeys, keys);
    return 1;
  }
  printf("%-30s keys=%u size=%u\n", d->m_typename, d->m_nkeys, d->m_size);
  return 0;
}

int main(void) {
  int failures = 0;
  failures += check(&gaitcast_msg_JointState_desc, "gaitcast::msg::JointState", 1);
  failures += check(&gaitcast_msg_GaitState_desc, "gaitcast::msg::GaitState", 1);
  failures += check(&gaitcast_msg_GaitEvents_desc, "gaitcast::msg::GaitEvents", 1);
  failures += check(&gaitcast_msg_HorizonRequest_desc, "gaitcast::msg::HorizonRequest", 0);
  failures += check(&gaitcast_msg_HorizonReply_desc, "gaitcast::msg::HorizonReply", 0);
  failures += check(&gaitcast_msg_ServiceStatus_desc, "gaitcast::msg::ServiceStatus", 2);
  /* Bounded strings are fixed char arrays in C: 32 characters plus the terminator. */
  gaitcast_msg_JointState js;
  if (sizeof js.subject_id != 33) ++failures;
  return failures == 0 ? 0 : 1;
}
