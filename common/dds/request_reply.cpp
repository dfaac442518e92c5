#include "dds/request_reply.hpp"

namespace gaitcast::dds {

void check_client_id(const std::string& client_id) {
  const bool length_ok = !client_id.empty() && client_id.size() <= 32;
  bool chars_ok = true;
  for (const char c : client_id) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '.' || c == '-';
    chars_ok = chars_ok && ok;
  }
  if (!length_ok || !chars_ok) {
    throw DdsError("client id '" + client_id +
                   "' must be 1..32 characters of A-Z a-z 0-9 _ . - (it is used in a content "
                   "filter and a topic name)");
  }
}

}  // namespace gaitcast::dds
