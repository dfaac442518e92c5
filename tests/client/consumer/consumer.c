/* The same in C: consumer_c SUBJECT DOMAIN */
#include <gaitcast/client.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

int main(int argc, char** argv) {
  gaitcast_client_options options;
  gaitcast_client* client = NULL;
  gaitcast_events events;
  static gaitcast_horizon horizon;
  const double ahead = 0.1;
  gaitcast_client_options_init(&options, argv[1]);
  options.domain = atoi(argv[2]);
  if (argc < 3 || gaitcast_client_create(&options, &client) != GAITCAST_OK) return 2;
  gaitcast_client_wait_for_service(client, 10000);
  while (gaitcast_client_latest_events(client, &events) != GAITCAST_OK) usleep(10000);
  gaitcast_status s = gaitcast_client_horizon(client, &ahead, 1, GAITCAST_SIGNAL_ANGLE, -1, &horizon);
  printf("c: next right TO in %.3f s; knee_l in 0.1 s %.3f rad: %s\n",
         events.legs[1].events[GAITCAST_TO].time_to_next_s, horizon.points[0].angle_rad[1], gaitcast_status_name(s));
  gaitcast_client_destroy(client);
  return s == GAITCAST_OK ? 0 : 1;
}
