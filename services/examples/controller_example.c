/* gaitcast-controller-example-c: the example controller in C, on <gaitcast/client.h>.
 * Polls the newest gait events of one subject and asks for the knee angles 0.1 s ahead, until
 * it has seen --events ok events and one ok reply (exit 0) or the time is up (exit 1).
 *
 *   gaitcast-controller-example-c SUBJECT [EVENTS] [SECONDS]
 * Domain and profile: GAITCAST_DDS_DOMAIN, GAITCAST_DDS_PROFILE (none: loopback only). */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include <gaitcast/client.h>

static void sleep_ms(long ms) {
  struct timespec ts = {ms / 1000, (ms % 1000) * 1000000L};
  nanosleep(&ts, NULL);
}

int main(int argc, char** argv) {
  const char* subject = argc > 1 ? argv[1] : "synth01";
  const int need_events = argc > 2 ? atoi(argv[2]) : 20;
  const int seconds = argc > 3 ? atoi(argv[3]) : 20;
  gaitcast_client_options options;
  gaitcast_client* client = NULL;
  if (gaitcast_client_options_init(&options, subject) != GAITCAST_OK ||
      gaitcast_client_create(&options, &client) != GAITCAST_OK) {
    fprintf(stderr, "gaitcast-controller-example-c: %s\n", gaitcast_client_last_error());
    return 2;
  }
  if (gaitcast_client_wait_for_service(client, 10000) != GAITCAST_OK) fprintf(stderr, "no prediction service yet\n");

  static gaitcast_horizon horizon; /* 25 kB: not on the stack of a small controller thread */
  const double ahead[1] = {0.1};
  int ok_events = 0, ok_replies = 0;
  uint64_t last_seq = 0;
  for (int tick = 0; tick < seconds * 100 && (ok_events < need_events || ok_replies < 1); ++tick) {
    gaitcast_events ev;
    const gaitcast_status s = gaitcast_client_latest_events(client, &ev);
    if (s == GAITCAST_OK && ev.seq != last_seq) {
      last_seq = ev.seq;
      if (++ok_events % 50 == 1) {
        printf("events %s: left phase %.2f, next left IC in %.3f s (+-%.3f)\n", subject, ev.legs[0].phase,
               ev.legs[0].events[GAITCAST_IC].time_to_next_s, ev.legs[0].events[GAITCAST_IC].time_to_next_std_s);
      }
    }
    if (tick % 50 == 0) {  /* every 0.5 s */
      const gaitcast_status h = gaitcast_client_horizon(client, ahead, 1, GAITCAST_SIGNAL_ANGLE, -1, &horizon);
      if (h == GAITCAST_OK && horizon.count == 1) {
        ++ok_replies;
        printf("horizon %.3f s: knee_l %.3f rad (+-%.3f)\n", horizon.points[0].horizon_s,
               horizon.points[0].angle_rad[1], horizon.points[0].angle_std_rad[1]);
      } else {
        printf("horizon: %s %s\n", gaitcast_status_name(h), horizon.detail);
      }
    }
    fflush(stdout);
    sleep_ms(10);
  }
  gaitcast_client_destroy(client);
  printf("controller-c: ok events %d, ok replies %d -> %s\n", ok_events, ok_replies,
         ok_events >= need_events && ok_replies >= 1 ? "ok" : "NOT MET");
  return ok_events >= need_events && ok_replies >= 1 ? 0 : 1;
}
