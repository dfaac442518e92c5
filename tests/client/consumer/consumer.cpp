// Gait events and a horizon reply of one subject in a few lines: consumer_cpp SUBJECT DOMAIN
#include <gaitcast/client.hpp>
#include <cstdio>
#include <string>
#include <thread>

int main(int, char** argv) {
  gaitcast::client::Options options;
  options.subject = argv[1];
  options.domain = std::stoi(argv[2]);
  gaitcast::client::Client client(options);
  client.wait_for_service(std::chrono::seconds(10));
  while (!client.latest_events().ok()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const auto events = client.latest_events().value;
  const auto horizon = client.horizon({0.1});
  std::printf("cpp: next right TO in %.3f s; knee_l in 0.1 s %.3f rad: %s\n",
              events.legs[1].events[gaitcast::client::kTO].time_to_next_s,
              horizon.value.points.empty() ? 0.0 : horizon.value.points[0].angle_rad[1], to_string(horizon.status));
  return horizon.ok() ? 0 : 1;
}
